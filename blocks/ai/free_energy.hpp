// F = 1/2 sum_i [eps_y^T Pi_y eps_y + eps_x^T Pi_x eps_x + eps_v^T Pi_v eps_v] (eq. 5.1) as a
// block.
#pragma once

#include "blocks/ai/layer_model.hpp"
#include "engine/block.hpp"

namespace aidrive {

class FreeEnergy : public Block {
 public:
  explicit FreeEnergy(const Params& p);
  void output(const Context& c, std::span<Vector> y) override;

 private:
  LayerModel m_;
  int in_y_ = -1, in_v_ = -1;
};

BlockDoc free_energy_doc();

}  // namespace aidrive
