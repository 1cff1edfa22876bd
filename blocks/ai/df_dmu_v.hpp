// dF_h/dmu_v~ + c dF_{h-1}/d eta_{h-1} (eq. 5.4, 5.18, 6.1) as a block.
#pragma once

#include "blocks/ai/layer_model.hpp"
#include "engine/block.hpp"

namespace aidrive {

class DfDmuV : public Block {
 public:
  explicit DfDmuV(const Params& p);
  void output(const Context& c, std::span<Vector> y) override;

 private:
  LayerModel m_;
  LayerWork w_;
  int in_y_ = -1;
};

BlockDoc df_dmu_v_doc();

}  // namespace aidrive
