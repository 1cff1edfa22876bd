// jackal_ros2: a ROS 2 Jackal (J100, Humble or Jazzy; or jackal_sim_node2) as a block,
// over plain Cyclone DDS (no ROS 2 installation), with the ports of jackal_sim: input
// `command` -> <namespace>/platform/motors/cmd_drive (clearpath_platform_msgs/Drive,
// best effort), outputs `encoders` <- platform/joint_states and `imu` <-
// sensors/imu_0/data. With `route: cmd_vel` (and mode twist) the command is a body
// velocity [v, omega] -> <namespace>/cmd_vel (geometry_msgs/Twist on Humble,
// TwistStamped on Jazzy: cmd_vel_type; reliable), twist_mux's external input, which the
// platform's diff-drive controller turns into wheel speeds: the platform keeps running.
// It runs at `rate` against the wall clock; the DDS topic and type
// names are ROS 2's ("rt/..."; "<pkg>::msg::dds_::<Msg>_"), so ROS 2 nodes see it.
//
// At each hit: output() gives the latest samples (each side the average of its named
// joints), after the watchdog checks; update() limits the command (PWM to [-1, 1],
// speed to velocity_limit; a non-finite command is never sent and stops the run) and
// writes it. Safety as jackal_ros: no valid joint states or IMU for `timeout` (NaN,
// implausible, a joint missing or named twice are rejected and named), another DDS
// writer on cmd_drive (found through discovery; unless exclusive: false), or an
// endpoint that cannot match because of its QoS stop the run (RuntimeError); on every
// stop finish() sends the zero command for `stop_hold` and then MODE_NONE (cmd_vel: one
// more zero Twist), then deletes the participant. start() waits up to `connect_timeout` for both sensors and a matched
// cmd_drive reader, and returns at once on a stop request (Ctrl-C). With `timing_log`,
// a CSV row per hit records when the newest joint states arrived, when the hit ran and
// when its command was written (steady clock, s), as jackal_ros's (plant/hit_timing.hpp).
// Discrete state: the command last sent [left, right] (what the motors hold).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"
#include "plant/drive_limits.hpp"
#include "plant/ros2/jackal_dds_link.hpp"

namespace aidrive {

using robot_io::DriveMode;

class JackalRos2 : public Block {
 public:
  explicit JackalRos2(const Params& p);
  ~JackalRos2() override;
  /// Its own parameters, plus those of `sim` (jackal_sim's doc, when registered)
  /// marked as ignored, so that one plant entry serves both types.
  static BlockDoc doc(const BlockDoc* sim = nullptr);

  int discrete_state_size() const override { return 2; }
  bool feedthrough(int, int) const override { return false; }
  bool needs_wall_clock() const override { return true; }
  void start() override;
  void output(const Context& c, std::span<Vector> y) override;
  void update(const Context& c, VecMap xd_next) override;
  void finish(bool normal) override;
  std::vector<std::string> report() const override;

 private:
  struct Run;  // the link and what the block counts during a run

  [[noreturn]] void stop(const std::string& why);
  void read_command_route(const Params& p);
  /// Writes the limited command: a Drive on cmd_drive, a Twist on cmd_vel.
  void send(DriveMode mode, double a, double b);

  std::string name_;
  robot_io::CommandLimits limits_;
  double twist_limits_[2] = {0, 0};  ///< route cmd_vel: |v| m/s, |omega| rad/s
  double rate_, timeout_, connect_timeout_, stop_hold_;
  bool exclusive_, trigger_joint_states_;
  std::string timing_log_;
  dds_io::JackalDdsTopics topics_;
  std::unique_ptr<Run> run_;
  Vector sent_ = Vector::Zero(2);
};

}  // namespace aidrive
