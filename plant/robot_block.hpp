// What the robot blocks (ROS 1 jackal_ros, ROS 2 jackal_ros2) share beyond their links
// and the command limits (drive_limits.hpp): the parameters both read the same way, the
// stop messages, and jackal_sim's parameters in their docs (one plant entry serves all
// three types). No middleware here.
#pragma once

#include <string>

#include "engine/params.hpp"
#include "engine/registry.hpp"
#include "plant/sensor_checks.hpp"

namespace aidrive::robot_io {

/// `trigger`: none (hits at their wall time) or joint_states (each accepted wheel-speed
/// message releases the next hit at once).
bool joint_states_trigger(const Params& p);

/// Appends to `d` every parameter of `sim` (jackal_sim's doc; none if null) that `d` does
/// not have, marked as ignored by block type `type`.
void add_ignored_sim_params(BlockDoc& d, const BlockDoc* sim, const std::string& type);

/// The stop reason for a sensor on `topic` silent for `age` s (limit `timeout`), saying
/// why when messages arrived but were rejected.
std::string silence(const std::string& topic, double age, double timeout, const StreamStats& s);

/// Why an abnormal stop happened, for the block's last line on stderr: its own reason,
/// else an interrupt, else another block's error.
std::string stop_cause(const std::string& reason, bool interrupted);

}  // namespace aidrive::robot_io
