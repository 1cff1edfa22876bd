// dF/dmu_x~ = (D + I/tau)^T Pi_x eps_x~ - (I⊗G_y)^T Pi_y eps_y~ - (I⊗G_v)^T Pi_v eps_v~
// (eq. 4.14, 5.5) as a block.
#pragma once

#include "blocks/ai/layer_model.hpp"
#include "engine/block.hpp"

namespace aidrive {

class DfDmuX : public Block {
 public:
  explicit DfDmuX(const Params& p);
  void output(const Context& c, std::span<Vector> y) override;

 private:
  LayerModel m_;
  LayerWork w_;
  int in_y_ = -1, in_v_ = -1, in_mu_x_ = -1, in_prior_ = -1;
};

BlockDoc df_dmu_x_doc();

}  // namespace aidrive
