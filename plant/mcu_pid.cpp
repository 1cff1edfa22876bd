#include "plant/mcu_pid.hpp"

#include <algorithm>

#include "plant/sizes.hpp"

namespace aidrive {

namespace {
enum In { kSetpoint, kMeasured };
enum Out { kPwm };
}  // namespace

BlockDoc McuPid::doc() {
  return {"mcu_pid",
          "discrete wheel-speed PID of the MCU with output saturation and anti-windup",
          {{"rate", "", "Hz (the Jackal MCU: 1000)"},
           {"kp", "", "proportional gain, PWM per rad/s"},
           {"ki", "", "integral gain, PWM per rad"},
           {"kd", "0", "derivative gain (on the measurement), PWM s^2/rad"},
           {"limit", "1", "output saturation, PWM in (0, 1]"}},
          {{"setpoint", "n", "wheel speed command, rad/s"},
           {"measured", "n", "wheel speed (full-rate encoder), rad/s"}},
          {{"pwm", "n", "PWM duty in [-limit, limit], held between samples"}}};
}

McuPid::McuPid(const Params& p)
    : name_(p.block()),
      rate_(p.number("rate")),
      kp_(p.number("kp")),
      ki_(p.number("ki")),
      kd_(p.number("kd", 0.0)),
      limit_(p.number("limit", 1.0)) {
  p.require(rate_ > 0, "rate", "must be positive");
  p.require(kp_ >= 0, "kp", "must not be negative");
  p.require(ki_ >= 0, "ki", "must not be negative");
  p.require(kd_ >= 0, "kd", "must not be negative");
  p.require(limit_ > 0 && limit_ <= 1, "limit", "must be a PWM duty in (0, 1]");
  set_sample_time(SampleTime::discrete(rate_));
  add_input("setpoint");
  add_input("measured");
  add_output("pwm");
}

void McuPid::infer_sizes(std::vector<int>& in, std::vector<int>& out) const {
  unify_sizes(in, out, {kSetpoint, kMeasured}, {kPwm});
}

void McuPid::configure(const std::vector<int>& in, const std::vector<int>& out) {
  n_ = in[kSetpoint];
  check_port_size(name_, "mcu_pid", "measured", in[kMeasured], n_);
  check_port_size(name_, "mcu_pid", "pwm", out[kPwm], n_);
}

double McuPid::unsaturated(const Context& c, int j) const {
  const double y = c.u(kMeasured)[j];
  const double e = c.u(kSetpoint)[j] - y;
  const bool started = c.xd[2 * n_] > 0;
  const double dy = started ? (y - c.xd[n_ + j]) * rate_ : 0.0;
  return kp_ * e + ki_ * c.xd[j] - kd_ * dy;
}

void McuPid::output(const Context& c, std::span<Vector> y) {
  for (int j = 0; j < n_; ++j) y[kPwm][j] = std::clamp(unsaturated(c, j), -limit_, limit_);
}

void McuPid::update(const Context& c, VecMap xd_next) {
  for (int j = 0; j < n_; ++j) {
    const double e = c.u(kSetpoint)[j] - c.u(kMeasured)[j];
    const double u = unsaturated(c, j);
    const bool winding_up = (u > limit_ && e > 0) || (u < -limit_ && e < 0);
    if (!winding_up) xd_next[j] = c.xd[j] + e / rate_;  // conditional integration (anti-windup)
    xd_next[n_ + j] = c.u(kMeasured)[j];
  }
  xd_next[2 * n_] = 1.0;
}

}  // namespace aidrive
