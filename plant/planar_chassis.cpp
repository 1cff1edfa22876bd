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

// The partial derivatives of the equations above.
void PlanarChassis::jacobian(const Context& c, BlockJacobian& J) {
  const double psi = c.xc[kPsi], vx = c.xc[kVx], vy = c.xc[kVy], omega = c.xc[kOmega];
  const double cs = std::cos(psi), sn = std::sin(psi);
  auto& A = J.dx_dx;
  A(kX, kPsi) = -vx * sn - vy * cs;
  A(kX, kVx) = cs;
  A(kX, kVy) = -sn;
  A(kY, kPsi) = vx * cs - vy * sn;
  A(kY, kVx) = sn;
  A(kY, kVy) = cs;
  A(kPsi, kOmega) = 1.0;
  A(kVx, kVy) = omega;
  A(kVx, kOmega) = vy;
  A(kVy, kVx) = -omega;
  A(kVy, kOmega) = -vx;
  auto& B = J.dx_du[kWrench];
  B(kVx, 0) = 1.0 / mass_;
  B(kVy, 1) = 1.0 / mass_;
  B(kOmega, 2) = 1.0 / yaw_inertia_;
  for (int i = 0; i < 3; ++i) {
    J.dy_dx[kTwist](i, kVx + i) = 1.0;
    J.dy_dx[kPose](i, kX + i) = 1.0;
  }
  J.dy_dx[kEnergy](0, kVx) = mass_ * vx;
  J.dy_dx[kEnergy](0, kVy) = mass_ * vy;
  J.dy_dx[kEnergy](0, kOmega) = yaw_inertia_ * omega;
}

}  // namespace aidrive
