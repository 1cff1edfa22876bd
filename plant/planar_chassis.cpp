#include "plant/planar_chassis.hpp"

#include <cmath>

namespace aidrive {

namespace {
enum In { kWrench };
enum Out { kTwist, kPose, kEnergy };
// State layout: pose then twist.
enum State { kX, kY, kPsi, kVx, kVy, kOmega };
}  // namespace

BlockDoc PlanarChassis::doc() {
  return {"planar_chassis",
          "planar rigid body driven by a body-frame wrench: pose in the world, twist in the body",
          {{"mass", "", "m, kg"}, {"yaw_inertia", "", "I, kg m^2 about the vertical axis"}},
          {{"wrench", "3", "[F_x, F_y, M_z] on the body, body frame, N, N m"}},
          {{"twist", "3", "[v_x, v_y, omega] body frame, m/s, rad/s"},
           {"pose", "3", "[x, y, heading] world frame, m, rad"},
           {"energy", "1", "kinetic energy m |v|^2 / 2 + I omega^2 / 2, J"}}};
}

PlanarChassis::PlanarChassis(const Params& p)
    : mass_(p.number("mass")), yaw_inertia_(p.number("yaw_inertia")) {
  p.require(mass_ > 0, "mass", "must be positive");
  p.require(yaw_inertia_ > 0, "yaw_inertia", "must be positive");
  add_input("wrench", 3);
  add_output("twist", 3);
  add_output("pose", 3);
  add_output("energy", 1);
}

void PlanarChassis::output(const Context& c, std::span<Vector> y) {
  y[kTwist] = c.xc.segment<3>(kVx);
  y[kPose] = c.xc.segment<3>(kX);
  y[kEnergy][0] = 0.5 * mass_ * c.xc.segment<2>(kVx).squaredNorm() +
                  0.5 * yaw_inertia_ * c.xc[kOmega] * c.xc[kOmega];
}

void PlanarChassis::derivatives(const Context& c, VecMap dxc) {
  const Vector& f = c.u(kWrench);
  const double psi = c.xc[kPsi], vx = c.xc[kVx], vy = c.xc[kVy], omega = c.xc[kOmega];
  dxc[kX] = vx * std::cos(psi) - vy * std::sin(psi);
  dxc[kY] = vx * std::sin(psi) + vy * std::cos(psi);
  dxc[kPsi] = omega;
  dxc[kVx] = f[0] / mass_ + omega * vy;  // rotating body frame
  dxc[kVy] = f[1] / mass_ - omega * vx;
  dxc[kOmega] = f[2] / yaw_inertia_;
}

}  // namespace aidrive
