// jackal_ros: the real Jackal (or jackal_sim_node) as a block, with the ports of
// jackal_sim: input `command` -> /cmd_drive (jackal_msgs/Drive), outputs `encoders`
// <- /joint_states and `imu` <- /imu/data. It runs at `rate` against the wall clock.
//
// At each hit: output() gives the latest messages (each side the average of its
// named joints), after the watchdog checks; the diagram computes the command;
// update() limits it (PWM to [-1, 1], speed to velocity_limit; a non-finite
// command is never sent and stops the run) and publishes it.
// Safety, as the robot's own stack does: no valid /joint_states or /imu/data for
// `timeout` (non-finite or implausible values, a joint missing or named twice are
// rejected), a silent master, a second /cmd_drive publisher or the master's request
// to shut the node down (rosnode kill) stop the run (RuntimeError); on every stop
// finish() sends the zero command for `stop_hold` and then MODE_NONE, then releases
// the topics with a deadline (a hung master cannot hold the process: it then asks
// the program to end without static teardown, engine/process_exit.hpp). start()
// waits up to `connect_timeout` for the first messages and for a /cmd_drive
// subscriber, and returns at once on a stop request (Ctrl-C).
// With `timing_log`, a CSV row per hit records when the newest /joint_states
// arrived, when the hit ran and when its command was sent (steady clock, s).
// With `trigger: joint_states`, each accepted /joint_states releases the next hit at
// once (engine HitTrigger) instead of waiting for its wall time.
// Discrete state: the command last sent [left, right] (what the motors hold).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"
#include "plant/ros/drive_command.hpp"
#include "plant/ros/jackal_link.hpp"

namespace aidrive {

class JackalRos : public Block {
 public:
  explicit JackalRos(const Params& p);
  ~JackalRos() override;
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
  struct Link;  // the ROS side (subscribers, publisher, threads)

  [[noreturn]] void stop(const std::string& why);
  void publish(ros_io::DriveMode mode, double left, double right);

  std::string name_;
  ros_io::CommandLimits limits_;
  double rate_, timeout_, connect_timeout_, master_timeout_, stop_hold_;
  double wheel_speed_bound_ = 0, gyro_bound_ = 0, acc_bound_ = 0;
  bool exclusive_, trigger_joint_states_;
  std::string ns_, joint_states_topic_, imu_topic_, cmd_topic_, timing_log_;
  std::vector<std::string> left_joints_, right_joints_;
  std::unique_ptr<Link> link_;
  Vector sent_ = Vector::Zero(2);
};

}  // namespace aidrive
