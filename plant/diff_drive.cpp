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

void diff_drive_wheel_speeds(double v, double omega, double radius, double separation,
                             double wheels[2]) {
  wheels[0] = (v - omega * separation / 2) / radius;
  wheels[1] = (v + omega * separation / 2) / radius;
}

void DiffDrive::output(const Context& c, std::span<Vector> y) {
  double w[2];
  diff_drive_wheel_speeds(c.u(0)[0], c.u(0)[1], radius_, separation_, w);
  y[0] << w[0], w[1];
}

}  // namespace aidrive
