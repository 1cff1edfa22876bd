// The process's ROS node. roscpp allows one node per process, initialised once;
// every ROS block of a process shares it. A block calls ensure_node() in start()
// (never in its constructor, so `aidrive check` and `aidrive blocks` need no ROS).
// roscpp's own SIGINT handler is never installed: the engine's handler requests the
// stop, so that every block's finish() still runs (zero command, flushed log).
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace aidrive::ros_io {

using Clock = std::chrono::steady_clock;

/// Initialise roscpp from a program's command line under a fixed node name
/// (jackal_sim_node); removes ROS arguments (`__name:=`, `a:=b`) from argv.
void init_node(int& argc, char** argv, const std::string& name);

/// Initialise roscpp if no program did (anonymous node "aidrive_<pid>_<time>"),
/// then check the master and start the node. Throws RuntimeError naming
/// ROS_MASTER_URI when no master answers.
void ensure_node();

/// The master's URI, for messages ("http://127.0.0.1:11311").
std::string master_uri();

/// False once roscpp was shut down (rosnode kill, a second node with the same
/// name, ros::shutdown); true before the node started.
bool node_ok();

/// One call to the master (getSystemState). Returns false when it does not
/// answer; otherwise fills the nodes publishing `topic` (a resolved name).
bool publishers_of(const std::string& topic, std::vector<std::string>& nodes);

/// Why `name` is not a valid ROS graph resource name ("" when it is valid).
std::string name_error(const std::string& name);

/// Splits a space-separated list of names ("front_left_wheel rear_left_wheel").
std::vector<std::string> split_names(const std::string& text);

/// Seconds from `a` to `b`.
inline double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace aidrive::ros_io
