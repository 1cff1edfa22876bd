// Diff-drive inverse kinematics of the stock Jackal controller (control mode 1):
// a body twist [v, omega] to wheel speeds with the controller's wheel
// separation B (1.5 x track on the Jackal):
//   w_L = (v - omega B / 2) / r,   w_R = (v + omega B / 2) / r      (pseudo-inverse of eq. 3.1)
#pragma once

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace aidrive {

class DiffDrive : public Block {
 public:
  explicit DiffDrive(const Params& p);
  static BlockDoc doc();

  void output(const Context& c, std::span<Vector> y) override;

 private:
  double radius_, separation_;
};

}  // namespace aidrive
