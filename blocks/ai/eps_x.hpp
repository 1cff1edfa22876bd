// eps_x~ = D mu_x~ - f~(mu_x~, eta) with f = (eta - mu_x)/tau (eq. 4.9) as a block.
#pragma once

#include "blocks/ai/layer_model.hpp"
#include "engine/block.hpp"

namespace aidrive {

class EpsX : public Block {
 public:
  explicit EpsX(const Params& p);
  void output(const Context& c, std::span<Vector> y) override;

 private:
  int n_x_;
  double tau_;
};

BlockDoc eps_x_doc();

}  // namespace aidrive
