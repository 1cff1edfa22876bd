// eps_x~ = D mu_x~ - f~(mu_x~, eta) (eq. 4.9) as a block: f = (eta - mu_x)/tau, or a
// nonlinear f(mu, eta) written as expressions, local-linear on the higher orders.
#pragma once

#include "blocks/ai/layer_model.hpp"
#include "engine/block.hpp"

namespace aidrive {

class EpsX : public Block {
 public:
  explicit EpsX(const Params& p);
  void output(const Context& c, std::span<Vector> y) override;

 private:
  LayerModel m_;  ///< n_x, order, tau or f
  LayerWork w_;
};

BlockDoc eps_x_doc();

}  // namespace aidrive
