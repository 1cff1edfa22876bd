// The latest valid Jackal sensor values of a robot link, whichever middleware delivers
// them (ROS 1 jackal_link, ROS 2 jackal_dds_link): each message is checked
// (sensor_checks.hpp), then kept or rejected and counted, under a lock, from the
// middleware's threads; the block reads a consistent copy at each hit. C++17 and no
// engine header: the ROS 1 side (built as C++17) includes it.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "plant/sensor_checks.hpp"

namespace aidrive::robot_io {

/// The sensors at one instant (copied without allocation).
struct SensorSample {
  double wheels[kSides] = {0.0, 0.0};      ///< [w_L, w_R] rad/s
  double imu[kImuSize] = {0.0, 0.0, 0.0};  ///< [gyro z, acc x, acc y]
  Clock::time_point joint_states_at{}, imu_at{};
  double joint_states_stamp = 0.0;  ///< header.stamp of the latest wheel-speed message, s
};

struct SensorBounds {
  std::vector<std::string> left_joints, right_joints;  ///< each side: the average of these
  double wheel_speed_bound, gyro_bound, acc_bound;     ///< plausibility (sensor_checks.hpp)
  /// Called (from the middleware's thread) after each accepted wheel-speed message.
  std::function<void()> on_joint_states;
};

class SensorLatch {
 public:
  explicit SensorLatch(const SensorBounds& b);

  /// A joint-states message (one thread at a time): each side the average of its
  /// joints, or rejected naming why (WheelJoints::check).
  template <class NameAt>
  void joint_states(std::size_t names, NameAt name, std::size_t velocities,
                    const double* velocity, double stamp);
  /// Wheel speeds from another message (motors/feedback); `why` non-empty rejects it,
  /// counted under `field`.
  void wheel_speeds(const double wheels[kSides], double stamp, const std::string& field,
                    std::string why);
  /// An IMU reading [gyro z, acc x, acc y], checked against the bounds.
  void imu(const double values[kImuSize]);

  void sample(SensorSample& s) const;
  StreamStats joint_states_stats() const;
  StreamStats imu_stats() const;
  /// Whether both sensors have delivered a valid message.
  bool both_arrived() const;
  /// Waits at most `d` for the next accepted message or notify().
  void wait_for(std::chrono::milliseconds d) const;
  void notify() const { changed_.notify_all(); }

 private:
  void accept_wheels(const double sides[kSides], double stamp, Clock::time_point now);

  SensorBounds bounds_;
  WheelJoints joints_;  // the configured joints (its scratch: the joint-states thread's)
  mutable std::mutex m_;
  mutable std::condition_variable changed_;
  double wheels_[kSides] = {0.0, 0.0}, imu_[kImuSize] = {0.0, 0.0, 0.0};
  double joint_states_stamp_ = 0.0;
  Stream joint_states_, imu_data_;
};

template <class NameAt>
void SensorLatch::joint_states(std::size_t names, NameAt name, std::size_t velocities,
                               const double* velocity, double stamp) {
  const auto now = Clock::now();
  double sides[kSides] = {0.0, 0.0};
  std::string field;
  std::string why = joints_.check(names, name, velocities, velocity, sides, field);
  if (!why.empty()) {
    std::lock_guard<std::mutex> lock(m_);
    joint_states_.rejected(field, std::move(why));
    return;
  }
  accept_wheels(sides, stamp, now);
}

}  // namespace aidrive::robot_io
