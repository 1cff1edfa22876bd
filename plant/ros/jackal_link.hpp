// The ROS side of jackal_ros: subscribers to /joint_states and /imu/data, the
// /cmd_drive publisher and a thread that watches the master. ROS 1 message headers
// do not compile as C++20, so this is built as C++17 (target aidrive_ros_link) and
// its interface uses only the standard library.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "plant/ros/drive_mode.hpp"
#include "plant/ros/ros_node.hpp"
#include "plant/sensor_latch.hpp"

namespace aidrive::ros_io {

struct JackalTopics {
  std::string ns;  ///< namespace of the names below ("" = the node's)
  std::string joint_states = "joint_states", imu = "imu/data", cmd = "cmd_drive";
  std::vector<std::string> left_joints, right_joints;  ///< each side: the average of these
  double master_period = 0.25;                         ///< s between two questions to the master
  double master_timeout = 1.0;  ///< s a question to the master may take before it is given up
  /// Plausibility bounds: a message with a larger magnitude is rejected like NaN.
  double wheel_speed_bound = std::numeric_limits<double>::infinity();  ///< rad/s, each joint
  double gyro_bound = std::numeric_limits<double>::infinity();         ///< rad/s, |gyro z|
  double acc_bound = std::numeric_limits<double>::infinity();          ///< m/s^2, |acc x|, |acc y|
  /// Called (from roscpp's thread) after each accepted /joint_states; must not block.
  std::function<void()> on_joint_states;
};

/// What the link knows at one instant (copied without allocation): the sensors (their
/// joint_states_stamp in ROS time), and
struct JackalSample : robot_io::SensorSample {
  Clock::time_point master_ok{};
  bool intruder = false;            ///< another node publishes the command topic
};

using robot_io::StreamStats;

/// The refusal for a second publisher `node` on the command topic: how to find and
/// stop it, and why exclusive: false is no way out when it is another controller.
std::string intruder_message(const std::string& topic, const std::string& node);

class JackalLink {
 public:
  /// Starts the node if needed (throws RuntimeError without a master), subscribes,
  /// advertises and starts its threads.
  explicit JackalLink(const JackalTopics& topics);
  ~JackalLink();
  JackalLink(const JackalLink&) = delete;
  JackalLink& operator=(const JackalLink&) = delete;

  /// Waits up to `timeout` s for both sensors, a command subscriber and an answer of
  /// the master (and, if `exclusive`, no other command publisher), and returns at once
  /// when `interrupted()` turns true. Returns "" when connected, otherwise what is
  /// missing (or that it was interrupted).
  std::string wait_connected(double timeout, bool exclusive,
                             const std::function<bool()>& interrupted = {});
  void sample(JackalSample& s) const;
  /// The other node publishing the command topic ("" if none).
  std::string intruder() const;
  bool ros_ok() const;
  /// Whether send() still reaches the wire (not stopped, roscpp not shut down).
  bool can_send() const;
  /// Publishes one jackal_msgs/Drive.
  void send(DriveMode mode, double left, double right);
  /// Stops the threads (no callback runs afterwards) and releases the topics within
  /// `deadline` s (roscpp unregisters them with the master, which may not answer).
  /// Returns false if the release did not finish in time: it is then left to a thread
  /// of its own, and the program should end without static teardown. Idempotent.
  bool stop(double deadline = 1.0);

  StreamStats joint_states_stats() const;
  StreamStats imu_stats() const;
  long sent() const;
  std::string joint_states_topic() const;  ///< resolved names, for messages
  std::string imu_topic() const;
  std::string cmd_topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aidrive::ros_io
