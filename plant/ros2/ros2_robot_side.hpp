// ros2_robot_side: the J100's side of jackal_ros2's DDS topics, for jackal_sim_node2
// (the simulated Jackal served as the robot would): reads
// <namespace>/platform/motors/cmd_drive (clearpath_platform_msgs/Drive, best effort,
// keep last 5, as the MCU's reader) and gives the command [mode, left, right] for
// jackal_sim's mode mcu, each sample in its own mode ([-1, 0, 0] on MODE_NONE, an
// unknown mode or no sample for `timeout`; PWM clamped to [-1, 1], a non-finite sample
// gives zero); writes inputs `encoders` as platform/joint_states (four wheel joints,
// each with its side's speed, positions integrated; reliable, depth 1) at
// `joint_states_rate`, with platform/motors/feedback (each side's measured velocity and
// travel; best effort) at the same rate, and `imu` as sensors/imu_0/data (reliable,
// depth 5) at `imu_rate`. It also reads <namespace>/cmd_vel (geometry_msgs Twist or
// TwistStamped: cmd_vel_type; reliable, keep last 1, as twist_mux reads it) and does what
// twist_mux and the platform's diff-drive controller do: the body velocity becomes wheel
// speeds in velocity mode, w = (v -+ omega B / 2) / r (plant/diff_drive.hpp), dropped
// after `timeout` as twist_mux's 0.5 s. The newer of the two commands wins.
#pragma once

#include <memory>
#include <string>

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"
#include "plant/ros2/dds_common.hpp"

namespace aidrive {

class Ros2RobotSide : public Block {
 public:
  explicit Ros2RobotSide(const Params& p);
  ~Ros2RobotSide() override;
  static BlockDoc doc();

  bool feedthrough(int, int) const override { return false; }
  bool needs_wall_clock() const override { return true; }
  void start() override;
  void output(const Context& c, std::span<Vector> y) override;
  void update(const Context& c, VecMap xd_next) override;
  void finish(bool normal) override;
  std::vector<std::string> report() const override;

 private:
  struct Link;
  int domain_;
  double rate_, joint_states_rate_, imu_rate_, timeout_;
  double wheel_radius_, wheel_separation_;
  dds_io::Reliability imu_qos_;
  dds_io::TwistType twist_type_;
  std::string cmd_topic_, cmd_vel_topic_, joint_states_topic_, imu_topic_, feedback_topic_;
  std::unique_ptr<Link> link_;
};

}  // namespace aidrive
