// Publishers of the Jackal's sensor messages (jackal_sim_node's outputs, and the
// test and benchmark probes): sensor_msgs/JointState and sensor_msgs/Imu. Built as
// C++17 (aidrive_ros_link); standard-library interface. ensure_node() first.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace aidrive::ros_io {

/// /joint_states as the Jackal publishes it: the joints in the robot's order
/// (front left, front right, rear left, rear right for the default names), each
/// with its side's angle and speed, effort 0.
class JointStatesPublisher {
 public:
  JointStatesPublisher(const std::string& ns, const std::string& topic,
                       const std::vector<std::string>& left, const std::vector<std::string>& right);
  ~JointStatesPublisher();
  void publish(const double speed[2], const double angle[2]);
  /// Any joints and velocities (tests: other orders, missing joints, bad values).
  void publish_raw(const std::vector<std::string>& names, const std::vector<double>& velocity);
  int subscribers() const;
  long published() const;
  std::string topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// /imu/data: angular_velocity.z, linear_acceleration.x/y, z = `gravity`; no
/// orientation estimate (orientation_covariance[0] = -1, as sensor_msgs/Imu defines).
class ImuPublisher {
 public:
  ImuPublisher(const std::string& ns, const std::string& topic, const std::string& frame_id,
               double gravity);
  ~ImuPublisher();
  void publish(double gyro_z, double acc_x, double acc_y);
  int subscribers() const;
  long published() const;
  std::string topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aidrive::ros_io
