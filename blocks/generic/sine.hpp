// sine: bias + amplitude sin(2 pi frequency t + phase), element-wise.
#pragma once

#include "engine/registry.hpp"

namespace aidrive {

class Sine : public Block {
 public:
  explicit Sine(const Params& p);
  static BlockDoc doc();
  void output(const Context& c, std::span<Vector> y) override;

 private:
  Eigen::ArrayXd amplitude_, omega_, phase_, bias_;  // all of the output size
};

}  // namespace aidrive
