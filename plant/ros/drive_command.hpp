// What may be sent to the Jackal's motors (jackal_msgs/Drive): the mode, and the
// limits every command passes through before it is published. No ROS here, so
// that the rules are testable on their own.
#pragma once

#include <string>

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "plant/ros/drive_mode.hpp"

namespace aidrive::ros_io {

/// Reads `mode` (velocity | pwm). The twist mode of jackal_sim is the stock
/// diff-drive controller on /cmd_vel, not a Drive mode: it is refused with a hint.
DriveMode parse_drive_mode(const Params& p, const std::string& name = "mode");
const char* mode_name(DriveMode m);

/// The envelope of a command: PWM duty within [-1, 1] (Drive.msg), wheel speeds
/// within [-velocity_limit, velocity_limit] rad/s.
struct CommandLimits {
  DriveMode mode = DriveMode::velocity;
  double velocity_limit = 0.0;

  double bound() const { return mode == DriveMode::pwm ? 1.0 : velocity_limit; }
};

/// Fails (InputError naming the parameter) unless the parameter `name`'s value
/// `value` is a valid ROS name; `allow_empty` for namespaces.
void require_ros_name(const Params& p, const std::string& name, const std::string& value,
                      bool allow_empty = false);

/// Outcome of limiting one command.
enum class Limited { ok, clamped, not_finite };

/// Writes the command that may be sent into `out` (size 2): clamped to the
/// limits, or zero when any element is NaN or infinite (never sent as is).
Limited limit_command(const CommandLimits& limits, const Vector& command, Vector& out);

}  // namespace aidrive::ros_io
