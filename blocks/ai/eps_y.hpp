// eps_y~ = y~ - (I ⊗ G_y) mu_x~ (eq. 2.2, 4.8) as a block.
#pragma once

#include "blocks/ai/layer_model.hpp"
#include "engine/block.hpp"

namespace aidrive {

class EpsY : public Block {
 public:
  explicit EpsY(const Params& p);
  void output(const Context& c, std::span<Vector> y) override;

 private:
  Eigen::MatrixXd G_y_;
};

BlockDoc eps_y_doc();

}  // namespace aidrive
