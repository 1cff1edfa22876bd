// eps_v~ = mu_v~ - (I ⊗ G_v) mu_x~ (eq. 5.2) as a block.
#pragma once

#include "blocks/ai/layer_model.hpp"
#include "engine/block.hpp"

namespace aidrive {

class EpsV : public Block {
 public:
  explicit EpsV(const Params& p);
  void output(const Context& c, std::span<Vector> y) override;

 private:
  Eigen::MatrixXd G_v_;
};

BlockDoc eps_v_doc();

}  // namespace aidrive
