// The DDS side of jackal_ros2: readers of the Jackal's joint states and IMU, the
// cmd_drive writer, and a thread that watches discovery (another writer on cmd_drive)
// and the QoS statuses (a reader or writer that cannot match because of its QoS).
// Cyclone DDS's C API; samples are taken in Cyclone's listener threads, checked and kept
// by plant/sensor_latch.hpp (as jackal_ros's are).
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "plant/drive_mode.hpp"
#include "plant/ros2/dds_common.hpp"
#include "plant/sensor_latch.hpp"

namespace aidrive::dds_io {

using robot_io::Clock;
using robot_io::DriveMode;
using robot_io::StreamStats;

struct JackalDdsTopics {
  int domain = 0;
  /// DDS topic names (ros2_topic()); `cmd` is cmd_drive's or cmd_vel's, as `route` says.
  std::string joint_states, imu, cmd;
  Route route = Route::cmd_drive;
  TwistType twist_type = TwistType::twist_stamped;  ///< cmd_vel's message (route cmd_vel)
  /// The wheel speeds from the MCU's motors/feedback (measured_velocity of each driver,
  /// best effort) instead of joint states; `feedback` is its topic.
  bool wheels_from_feedback = false;
  std::string feedback;
  Reliability joint_states_qos = Reliability::reliable, imu_qos = Reliability::reliable;
  std::vector<std::string> left_joints, right_joints;  ///< each side: the average of these
  /// Plausibility bounds: a message with a larger magnitude is rejected like NaN.
  double wheel_speed_bound = std::numeric_limits<double>::infinity();
  double gyro_bound = std::numeric_limits<double>::infinity();
  double acc_bound = std::numeric_limits<double>::infinity();
  /// Called (from Cyclone's thread) after each accepted joint-states sample; must not block.
  std::function<void()> on_joint_states;
};

/// What the link knows at one instant (copied without allocation): the sensors, and
struct JackalDdsSample : robot_io::SensorSample {
  bool intruder = false;            ///< another writer on the command topic
  bool qos_problem = false;         ///< an endpoint cannot match because of QoS
};

class JackalDdsLink {
 public:
  /// Creates the participant, readers and writer (throws RuntimeError naming `who`).
  JackalDdsLink(const JackalDdsTopics& topics, const std::string& who);
  ~JackalDdsLink();
  JackalDdsLink(const JackalDdsLink&) = delete;
  JackalDdsLink& operator=(const JackalDdsLink&) = delete;

  /// Waits up to `timeout` s for both sensors and a matched command reader (and, if
  /// `exclusive`, no other command writer), and returns at once when `interrupted()`
  /// turns true. Returns "" when connected, otherwise what is missing or wrong.
  std::string wait_connected(double timeout, bool exclusive,
                             const std::function<bool()>& interrupted = {});
  void sample(JackalDdsSample& s) const;
  /// The other writer on the command topic, described ("" if none).
  std::string intruder() const;
  /// The QoS incompatibility found ("" if none), naming the topic and the policy.
  std::string qos_problem() const;
  /// Writes one clearpath_platform_msgs/Drive (route cmd_drive; no allocation).
  void send(DriveMode mode, double left, double right);
  /// Writes one body velocity on cmd_vel (route cmd_vel): linear.x = v m/s, angular.z =
  /// omega rad/s, the rest zero; TwistStamped's stamp is the wall clock, frame base_link.
  void send_twist(double v, double omega);
  /// Stops the watch thread and deletes the participant (idempotent).
  void close();
  bool open() const;

  StreamStats joint_states_stats() const;
  StreamStats imu_stats() const;
  long sent() const;
  int matched_readers() const;                    ///< of the command writer
  const std::string& joint_states_topic() const;  ///< the wheel-speed topic (or feedback)
  const std::string& imu_topic() const;
  const std::string& cmd_topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The refusal for another writer on the command topic of `route`.
std::string intruder_refusal(Route route, const std::string& topic, const std::string& writer);

}  // namespace aidrive::dds_io
