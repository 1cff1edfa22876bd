#include "plant/sensor_latch.hpp"

#include <algorithm>

namespace aidrive::robot_io {

SensorLatch::SensorLatch(const SensorBounds& b)
    : bounds_(b), joints_(b.left_joints, b.right_joints, b.wheel_speed_bound) {}

void SensorLatch::accept_wheels(const double sides[kSides], double stamp, Clock::time_point now) {
  {
    std::lock_guard<std::mutex> lock(m_);
    std::copy(sides, sides + kSides, wheels_);
    joint_states_stamp_ = stamp;
    joint_states_.arrived(now);
  }
  changed_.notify_all();
  if (bounds_.on_joint_states) bounds_.on_joint_states();
}

void SensorLatch::wheel_speeds(const double wheels[kSides], double stamp,
                               const std::string& field, std::string why) {
  const auto now = Clock::now();
  if (!why.empty()) {
    std::lock_guard<std::mutex> lock(m_);
    joint_states_.rejected(field, std::move(why));
    return;
  }
  accept_wheels(wheels, stamp, now);
}

void SensorLatch::imu(const double values[kImuSize]) {
  const auto now = Clock::now();
  std::string field;
  std::string why = check_imu(values, bounds_.gyro_bound, bounds_.acc_bound, field);
  {
    std::lock_guard<std::mutex> lock(m_);
    if (!why.empty()) {
      imu_data_.rejected(field, std::move(why));
      return;
    }
    std::copy(values, values + kImuSize, imu_);
    imu_data_.arrived(now);
  }
  changed_.notify_all();
}

void SensorLatch::sample(SensorSample& s) const {
  std::lock_guard<std::mutex> lock(m_);
  std::copy(wheels_, wheels_ + kSides, s.wheels);
  std::copy(imu_, imu_ + kImuSize, s.imu);
  s.joint_states_at = joint_states_.last;
  s.joint_states_stamp = joint_states_stamp_;
  s.imu_at = imu_data_.last;
}

StreamStats SensorLatch::joint_states_stats() const {
  std::lock_guard<std::mutex> lock(m_);
  return joint_states_.stats;
}

StreamStats SensorLatch::imu_stats() const {
  std::lock_guard<std::mutex> lock(m_);
  return imu_data_.stats;
}

bool SensorLatch::both_arrived() const {
  std::lock_guard<std::mutex> lock(m_);
  return joint_states_.stats.count > 0 && imu_data_.stats.count > 0;
}

void SensorLatch::wait_for(std::chrono::milliseconds d) const {
  std::unique_lock<std::mutex> lock(m_);
  changed_.wait_for(lock, d);
}

}  // namespace aidrive::robot_io
