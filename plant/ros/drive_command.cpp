#include "plant/ros/drive_command.hpp"

#include <cmath>

#include "plant/ros/ros_node.hpp"

namespace aidrive::ros_io {

DriveMode parse_drive_mode(const Params& p, const std::string& name) {
  const std::string m = p.string(name);
  if (m == "velocity") return DriveMode::velocity;
  if (m == "pwm") return DriveMode::pwm;
  if (m == "twist")
    p.fail(name,
           "twist is not a Drive mode: on the robot it is the stock diff-drive controller on "
           "/cmd_vel; use velocity (wheel speeds, rad/s) or pwm (duty in [-1, 1])");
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

void require_ros_name(const Params& p, const std::string& name, const std::string& value,
                      bool allow_empty) {
  if (value.empty()) {
    p.require(allow_empty, name, "must not be empty");
    return;
  }
  const std::string why = name_error(value);
  p.require(why.empty(), name, "'" + value + "' is not a ROS name: " + why);
}

Limited limit_command(const CommandLimits& limits, const Vector& command, Vector& out) {
  if (!command.allFinite()) {
    out.setZero();
    return Limited::not_finite;
  }
  const double b = limits.bound();
  out = command.cwiseMax(-b).cwiseMin(b);
  return (out.array() != command.array()).any() ? Limited::clamped : Limited::ok;
}

}  // namespace aidrive::ros_io
