// eps_v~ = mu_v~ - g_v~(mu_x~) (eq. 5.2) as a block: (I ⊗ G_v) mu_x~, or a nonlinear
// g_v(mu) written as expressions, local-linear on the higher orders.
#pragma once

#include "blocks/ai/layer_model.hpp"
#include "engine/block.hpp"

namespace aidrive {

class EpsV : public Block {
 public:
  explicit EpsV(const Params& p);
  void output(const Context& c, std::span<Vector> y) override;

 private:
  LayerModel m_;  ///< n_x, order, n_v with G_v or g_v
  LayerWork w_;
};

BlockDoc eps_v_doc();

}  // namespace aidrive
