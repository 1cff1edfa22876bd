#include "plant/drivetrain.hpp"

#include <cmath>

#include "plant/sizes.hpp"

namespace aidrive {

namespace {
enum In { kTorque, kLoad };
enum Out { kMotorSpeed, kMotorAngle, kSpeed, kAngle, kEnergy };
}  // namespace

BlockDoc Drivetrain::doc() {
  return {
      "drivetrain",
      "per side: gearbox-side inertia, compliant transmission and linked wheels, with "
      "viscous and Coulomb gearbox friction with a Stribeck breakaway peak (speeds at the "
      "wheel axle)",
      {{"motor_inertia", "", "J_1, kg m^2: rotor through the gearbox, N^2 J_rotor"},
       {"wheel_inertia", "", "J_2, kg m^2: the side's linked wheels"},
       {"stiffness", "", "k_s, N m/rad: transmission torsional stiffness"},
       {"damping", "", "c_s, N m s/rad: transmission torsional damping"},
       {"viscous", "", "b, N m s/rad: gearbox viscous friction"},
       {"coulomb", "", "tau_c, N m: gearbox Coulomb friction"},
       {"coulomb_speed", "", "w_c, rad/s: smoothing speed of the Coulomb term (tanh)"},
       {"stribeck_peak", "0",
        "tau_b - tau_c, N m: breakaway torque at rest above the Coulomb level (0: no peak)"},
       {"stribeck_speed", "1",
        "w_s, rad/s: speed over which the breakaway torque falls to the Coulomb level"}},
      {{"torque", "n", "motor torque at the gearbox output, N m"},
       {"load", "n", "torque of the ground against the wheels of each side, N m"}},
      {{"motor_speed", "n", "gearbox output speed w_1 (drives the back-EMF), rad/s"},
       {"speed", "n", "wheel speed w_2, rad/s"},
       {"angle", "n", "wheel angle theta, rad"},
       {"energy", "1", "kinetic and elastic energy (J_1 w_1^2 + J_2 w_2^2 + k_s phi^2) / 2, J"}}};
}

Drivetrain::Drivetrain(const Params& p)
    : name_(p.block()),
      motor_inertia_(p.number("motor_inertia")),
      wheel_inertia_(p.number("wheel_inertia")),
      stiffness_(p.number("stiffness")),
      damping_(p.number("damping")),
      viscous_(p.number("viscous")),
      coulomb_(p.number("coulomb")),
      coulomb_speed_(p.number("coulomb_speed")),
      peak_(p.number("stribeck_peak", 0.0)),
      stribeck_speed_(p.number("stribeck_speed", 1.0)) {
  p.require(motor_inertia_ > 0, "motor_inertia", "must be positive");
  p.require(wheel_inertia_ > 0, "wheel_inertia", "must be positive");
  p.require(stiffness_ > 0, "stiffness", "must be positive");
  p.require(damping_ >= 0, "damping", "must not be negative");
  p.require(viscous_ >= 0, "viscous", "must not be negative");
  p.require(coulomb_ >= 0, "coulomb", "must not be negative");
  p.require(coulomb_speed_ > 0, "coulomb_speed", "must be positive");
  p.require(peak_ >= 0, "stribeck_peak",
            "must not be negative (the torque to break away is at least the sliding friction)");
  p.require(stribeck_speed_ > 0, "stribeck_speed", "must be positive");
  add_input("torque");
  add_input("load");
  add_output("motor_speed");
  add_output("motor_angle");
  add_output("speed");
  add_output("angle");
  add_output("energy", 1);
}

void Drivetrain::infer_sizes(std::vector<int>& in, std::vector<int>& out) const {
  unify_sizes(in, out, {kTorque, kLoad}, {kMotorSpeed, kMotorAngle, kSpeed, kAngle});
}

void Drivetrain::configure(const std::vector<int>& in, const std::vector<int>& out) {
  n_ = in[kTorque];
  check_port_size(name_, "drivetrain", "load", in[kLoad], n_);
  check_port_size(name_, "drivetrain", "motor_speed", out[kMotorSpeed], n_);
  check_port_size(name_, "drivetrain", "motor_angle", out[kMotorAngle], n_);
  check_port_size(name_, "drivetrain", "speed", out[kSpeed], n_);
  check_port_size(name_, "drivetrain", "angle", out[kAngle], n_);
}

// tau_f(w) = tau_c + (tau_b - tau_c) exp(-(w / w_s)^2); exactly tau_c without a peak.
double Drivetrain::friction_level(double w) const {
  if (peak_ == 0.0) return coulomb_;
  const double u = w / stribeck_speed_;
  return coulomb_ + peak_ * std::exp(-u * u);
}

// d tau_f / dw = -2 (tau_b - tau_c) w / w_s^2 exp(-(w / w_s)^2).
double Drivetrain::friction_level_slope(double w) const {
  if (peak_ == 0.0) return 0.0;
  const double u = w / stribeck_speed_;
  return -2.0 * peak_ * u / stribeck_speed_ * std::exp(-u * u);
}

// State layout: [w_1 (n), w_2 (n), phi (n), theta (n)].
// Element by element: n is the number of sides (2 on the Jackal), too few for Eigen's
// dynamic-size assignments to pay for their set-up (this runs in every RHS evaluation).
void Drivetrain::output(const Context& c, std::span<Vector> y) {
  double *motor_speed = y[kMotorSpeed].data(), *motor_angle = y[kMotorAngle].data();
  double *speed = y[kSpeed].data(), *angle = y[kAngle].data();
  for (int j = 0; j < n_; ++j) {
    const double theta = c.xc[3 * n_ + j];
    motor_speed[j] = c.xc[j];                   // w_1
    motor_angle[j] = theta + c.xc[2 * n_ + j];  // theta + phi
    speed[j] = c.xc[n_ + j];                    // w_2
    angle[j] = theta;
  }
  y[kEnergy][0] = 0.5 * (motor_inertia_ * c.xc.segment(0, n_).squaredNorm() +
                         wheel_inertia_ * c.xc.segment(n_, n_).squaredNorm() +
                         stiffness_ * c.xc.segment(2 * n_, n_).squaredNorm());
}

void Drivetrain::derivatives(const Context& c, VecMap dxc) {
  const Vector& tau = c.u(kTorque);
  const Vector& load = c.u(kLoad);
  for (int j = 0; j < n_; ++j) {
    const double w1 = c.xc[j], w2 = c.xc[n_ + j], phi = c.xc[2 * n_ + j];
    const double friction = viscous_ * w1 + friction_level(w1) * std::tanh(w1 / coulomb_speed_);
    const double shaft = stiffness_ * phi + damping_ * (w1 - w2);  // tau_s
    dxc[j] = (tau[j] - friction - shaft) / motor_inertia_;
    dxc[n_ + j] = (shaft - load[j]) / wheel_inertia_;
    dxc[2 * n_ + j] = w1 - w2;
    dxc[3 * n_ + j] = w2;
  }
}

// The partial derivatives of the equations above, per side j (state layout
// [w_1, w_2, phi, theta]); d tanh(w/w_c)/dw = (1 - tanh^2) / w_c, and the Stribeck
// level's slope times tanh.
void Drivetrain::jacobian(const Context& c, BlockJacobian& J) {
  const int w1 = 0, w2 = n_, phi = 2 * n_, theta = 3 * n_;
  for (int j = 0; j < n_; ++j) {
    const double th = std::tanh(c.xc[j] / coulomb_speed_);
    const double dfriction = viscous_ + friction_level(c.xc[j]) * (1.0 - th * th) / coulomb_speed_ +
                             friction_level_slope(c.xc[j]) * th;
    auto& A = J.dx_dx;
    A(w1 + j, w1 + j) = -(dfriction + damping_) / motor_inertia_;
    A(w1 + j, w2 + j) = damping_ / motor_inertia_;
    A(w1 + j, phi + j) = -stiffness_ / motor_inertia_;
    A(w2 + j, w1 + j) = damping_ / wheel_inertia_;
    A(w2 + j, w2 + j) = -damping_ / wheel_inertia_;
    A(w2 + j, phi + j) = stiffness_ / wheel_inertia_;
    A(phi + j, w1 + j) = 1.0;
    A(phi + j, w2 + j) = -1.0;
    A(theta + j, w2 + j) = 1.0;
    J.dx_du[kTorque](w1 + j, j) = 1.0 / motor_inertia_;
    J.dx_du[kLoad](w2 + j, j) = -1.0 / wheel_inertia_;
    J.dy_dx[kMotorSpeed](j, w1 + j) = 1.0;
    J.dy_dx[kMotorAngle](j, theta + j) = 1.0;
    J.dy_dx[kMotorAngle](j, phi + j) = 1.0;
    J.dy_dx[kSpeed](j, w2 + j) = 1.0;
    J.dy_dx[kAngle](j, theta + j) = 1.0;
    J.dy_dx[kEnergy](0, w1 + j) = motor_inertia_ * c.xc[w1 + j];
    J.dy_dx[kEnergy](0, w2 + j) = wheel_inertia_ * c.xc[w2 + j];
    J.dy_dx[kEnergy](0, phi + j) = stiffness_ * c.xc[phi + j];
  }
}

}  // namespace aidrive
