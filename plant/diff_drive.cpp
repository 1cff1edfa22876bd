#include "plant/diff_drive.hpp"

namespace aidrive {

BlockDoc DiffDrive::doc() {
  return {
      "diff_drive",
      "diff-drive inverse kinematics: twist [v, omega] to wheel speeds [w_L, w_R]",
      {{"wheel_radius", "", "r, m"}, {"separation", "", "B, m: the controller's wheel separation"}},
      {{"twist", "2", "[v, omega], m/s, rad/s"}},
      {{"wheel_speed", "2", "[w_L, w_R], rad/s"}}};
}

DiffDrive::DiffDrive(const Params& p)
    : radius_(p.number("wheel_radius")), separation_(p.number("separation")) {
  p.require(radius_ > 0, "wheel_radius", "must be positive");
  p.require(separation_ > 0, "separation", "must be positive");
  add_input("twist", 2);
  add_output("wheel_speed", 2);
}

void DiffDrive::output(const Context& c, std::span<Vector> y) {
  const double v = c.u(0)[0], omega = c.u(0)[1];
  y[0][0] = (v - omega * separation_ / 2) / radius_;
  y[0][1] = (v + omega * separation_ / 2) / radius_;
}

}  // namespace aidrive
