#include "plant/drive_limits.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

namespace aidrive::robot_io {

DriveMode parse_drive_mode(const Params& p, const std::string& name) {
  const std::string m = p.string(name);
  if (m == "velocity") return DriveMode::velocity;
  if (m == "pwm") return DriveMode::pwm;
  if (m == "twist")
    p.fail(name,
           "twist is not a Drive mode: on the robot it is the stock diff-drive controller on "
           "cmd_vel; use velocity (wheel speeds, rad/s) or pwm (duty in [-1, 1])");
  p.fail(name, "expected velocity or pwm, got '" + m + "'");
}

const char* mode_name(DriveMode m) {
  switch (m) {
    case DriveMode::velocity:
      return "velocity";
    case DriveMode::pwm:
      return "pwm";
    case DriveMode::none:
      break;
  }
  return "none";
}

Limited limit_command(const CommandLimits& limits, const Vector& command, Vector& out) {
  const double b[2] = {limits.bound(), limits.bound()};
  return limit_each(b, command, out);
}

Limited limit_each(const double bounds[2], const Vector& command, Vector& out) {
  if (!command.allFinite()) {
    out.setZero();
    return Limited::not_finite;
  }
  bool clamped = false;
  for (int i = 0; i < 2; ++i) {
    out[i] = std::clamp(command[i], -bounds[i], bounds[i]);
    clamped = clamped || out[i] != command[i];
  }
  return clamped ? Limited::clamped : Limited::ok;
}

void send_stop_sequence(const std::function<void(DriveMode, double, double)>& send, DriveMode mode,
                        double rate, double stop_hold) {
  const auto period = std::chrono::duration<double>(1.0 / rate);
  const long n = std::max(1L, std::lround(stop_hold * rate));
  for (long i = 0; i < n; ++i) {
    send(mode, 0.0, 0.0);
    if (i + 1 < n) std::this_thread::sleep_for(period);
  }
  send(DriveMode::none, 0.0, 0.0);
}

}  // namespace aidrive::robot_io
