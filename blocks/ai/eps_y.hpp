// eps_y~ = y~ - g_y~(mu_x~) (eq. 2.2, 4.8) as a block: (I ⊗ G_y) mu_x~, or a nonlinear
// g_y(mu) written as expressions, local-linear on the higher orders.
#pragma once

#include "blocks/ai/layer_model.hpp"
#include "engine/block.hpp"

namespace aidrive {

class EpsY : public Block {
 public:
  explicit EpsY(const Params& p);
  void output(const Context& c, std::span<Vector> y) override;

 private:
  LayerModel m_;  ///< n_x, order, n_y with G_y or g_y
  LayerWork w_;
};

BlockDoc eps_y_doc();

}  // namespace aidrive
