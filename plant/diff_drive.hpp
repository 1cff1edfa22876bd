// Diff-drive inverse kinematics of the stock Jackal controller (control mode 1):
// a body twist [v, omega] to wheel speeds with the controller's wheel
// separation B (1.5 x track on the Jackal):
//   w_L = (v - omega B / 2) / r,   w_R = (v + omega B / 2) / r      (pseudo-inverse of eq. 3.1)
#pragma once

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace aidrive {

/// The wheel speeds [w_L, w_R] (rad/s) of body velocity v (m/s), omega (rad/s) for wheel
/// radius r and separation B (the formula above), also for the ROS 2 robot side's cmd_vel.
void diff_drive_wheel_speeds(double v, double omega, double radius, double separation,
                             double wheels[2]);

class DiffDrive : public Block {
 public:
  explicit DiffDrive(const Params& p);
  static BlockDoc doc();

  void output(const Context& c, std::span<Vector> y) override;

 private:
  double radius_, separation_;
};

}  // namespace aidrive
