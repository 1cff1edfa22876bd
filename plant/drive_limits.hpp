// What may be sent to the Jackal's motors, whichever way it reaches them (ROS 1
// jackal_ros, ROS 2 jackal_ros2): the Drive mode, and the limits every command passes
// through before it is sent. No middleware here, so that the rules are shared and
// testable on their own.
#pragma once

#include <functional>
#include <string>

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "plant/drive_mode.hpp"

namespace aidrive::robot_io {

/// Reads `mode` (velocity | pwm). The twist mode of jackal_sim is the stock
/// diff-drive controller on cmd_vel, not a Drive mode: it is refused with a hint.
DriveMode parse_drive_mode(const Params& p, const std::string& name = "mode");
const char* mode_name(DriveMode m);

/// The envelope of a command: PWM duty within [-1, 1] (Drive.msg), wheel speeds
/// within [-velocity_limit, velocity_limit] rad/s.
struct CommandLimits {
  DriveMode mode = DriveMode::velocity;
  double velocity_limit = 0.0;

  double bound() const { return mode == DriveMode::pwm ? 1.0 : velocity_limit; }
};

/// Outcome of limiting one command.
enum class Limited { ok, clamped, not_finite };

/// Writes the command that may be sent into `out` (size 2): clamped to the
/// limits, or zero when any element is NaN or infinite (never sent as is).
Limited limit_command(const CommandLimits& limits, const Vector& command, Vector& out);

/// The same with a bound per element: `out[i]` within [-bounds[i], bounds[i]] (a body
/// velocity [v, omega] has one for each).
Limited limit_each(const double bounds[2], const Vector& command, Vector& out);

/// The stop sequence every stop path of a robot block ends with: the zero command in
/// `mode` for `stop_hold` s at `rate` (at least once), then MODE_NONE (motors off), each
/// through `send`. Returns when the last one is handed to `send`.
void send_stop_sequence(const std::function<void(DriveMode, double, double)>& send, DriveMode mode,
                        double rate, double stop_hold);

}  // namespace aidrive::robot_io
