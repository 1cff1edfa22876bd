// dF_h/d eta_h = -(1/tau) Pi_x^(0) eps_x^(0) (eq. 5.4): the message to the layer above, as a block.
#pragma once

#include "blocks/ai/layer_model.hpp"
#include "engine/block.hpp"

namespace aidrive {

class DfDeta : public Block {
 public:
  explicit DfDeta(const Params& p);
  void output(const Context& c, std::span<Vector> y) override;

 private:
  LayerModel m_;
  LayerWork w_;
};

BlockDoc df_deta_doc();

}  // namespace aidrive
