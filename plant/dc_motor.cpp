#include "plant/dc_motor.hpp"

#include <algorithm>
#include <cmath>

#include "plant/sizes.hpp"

namespace aidrive {

namespace {
enum In { kPwm, kSpeed };
enum Out { kTorque, kCurrent, kEnergy };
}  // namespace

BlockDoc DcMotor::doc() {
  return {"dc_motor",
          "brushed DC motors with gearbox driven by PWM: L i' = d V_bat - R i - k N w, tau = k N i",
          {{"battery_voltage", "", "V_bat, V: voltage at PWM duty 1"},
           {"resistance", "", "R, ohm: armature resistance"},
           {"inductance", "", "L, H: armature inductance"},
           {"torque_constant", "", "k, N m/A (= back-EMF constant, V s/rad)"},
           {"gear_ratio", "", "N: motor turns per wheel turn"}},
          {{"pwm", "n", "duty cycle per motor, clamped to [-1, 1]"},
           {"speed", "n", "gearbox output (wheel) speed, rad/s"}},
          {{"torque", "n", "torque at the gearbox output, N m"},
           {"current", "n", "armature current i, A"},
           {"energy", "1", "magnetic energy sum L i^2 / 2, J"}}};
}

DcMotor::DcMotor(const Params& p)
    : name_(p.block()),
      v_battery_(p.number("battery_voltage")),
      resistance_(p.number("resistance")),
      inductance_(p.number("inductance")),
      k_(p.number("torque_constant")),
      gear_ratio_(p.number("gear_ratio")) {
  p.require(v_battery_ > 0, "battery_voltage", "must be positive");
  p.require(resistance_ > 0, "resistance", "must be positive");
  p.require(inductance_ > 0, "inductance", "must be positive");
  p.require(k_ > 0, "torque_constant", "must be positive");
  p.require(gear_ratio_ > 0, "gear_ratio", "must be positive");
  add_input("pwm");
  add_input("speed");
  add_output("torque");
  add_output("current");
  add_output("energy", 1);
}

void DcMotor::infer_sizes(std::vector<int>& in, std::vector<int>& out) const {
  unify_sizes(in, out, {kPwm, kSpeed}, {kTorque, kCurrent});
}

void DcMotor::configure(const std::vector<int>& in, const std::vector<int>& out) {
  n_ = in[kPwm];
  check_port_size(name_, "dc_motor", "speed", in[kSpeed], n_);
  check_port_size(name_, "dc_motor", "torque", out[kTorque], n_);
  check_port_size(name_, "dc_motor", "current", out[kCurrent], n_);
}

void DcMotor::output(const Context& c, std::span<Vector> y) {
  double *torque = y[kTorque].data(), *current = y[kCurrent].data();
  for (int j = 0; j < n_; ++j) {  // element by element: n (2) is too small for Eigen's set-up
    torque[j] = (k_ * gear_ratio_) * c.xc[j];  // tau = k N i
    current[j] = c.xc[j];
  }
  y[kEnergy][0] = 0.5 * inductance_ * c.xc.squaredNorm();
}

void DcMotor::derivatives(const Context& c, VecMap dxc) {
  const Vector& pwm = c.u(kPwm);
  const Vector& w = c.u(kSpeed);
  for (int j = 0; j < n_; ++j) {
    const double v = std::clamp(pwm[j], -1.0, 1.0) * v_battery_;
    dxc[j] = (v - resistance_ * c.xc[j] - k_ * gear_ratio_ * w[j]) /
             inductance_;  // L i' = V - R i - k N w
  }
}

// d i'/d i = -R/L, d i'/d d = V_bat/L inside the clamp (0 beyond), d i'/d w = -k N/L;
// d tau/d i = k N, d energy/d i = L i.
void DcMotor::jacobian(const Context& c, BlockJacobian& J) {
  const Vector& pwm = c.u(kPwm);
  for (int j = 0; j < n_; ++j) {
    J.dx_dx(j, j) = -resistance_ / inductance_;
    J.dx_du[kPwm](j, j) = std::abs(pwm[j]) < 1.0 ? v_battery_ / inductance_ : 0.0;
    J.dx_du[kSpeed](j, j) = -k_ * gear_ratio_ / inductance_;
    J.dy_dx[kTorque](j, j) = k_ * gear_ratio_;
    J.dy_dx[kCurrent](j, j) = 1.0;
    J.dy_dx[kEnergy](0, j) = inductance_ * c.xc[j];
  }
}

}  // namespace aidrive
