// dF/da = (dy/da)^T Pi_y^(0) eps_y^(0) (eq. 2.14, 4.15) as a block.
#pragma once

#include "blocks/ai/layer_model.hpp"
#include "engine/block.hpp"

namespace aidrive {

class DfDa : public Block {
 public:
  explicit DfDa(const Params& p);
  void output(const Context& c, std::span<Vector> y) override;

 private:
  LayerModel m_;
  LayerWork w_;
};

BlockDoc df_da_doc();

}  // namespace aidrive
