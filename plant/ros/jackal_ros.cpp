#include "plant/ros/jackal_ros.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "engine/errors.hpp"
#include "engine/process_exit.hpp"
#include "engine/hit_trigger.hpp"
#include "plant/jackal_ports.hpp"
#include "plant/hit_timing.hpp"
#include "plant/robot_block.hpp"
#include "plant/ros/jackal_link.hpp"

namespace aidrive {

using ros_io::Clock;
using ros_io::DriveMode;
using ros_io::seconds;

namespace {

enum Out { kEncoders, kImu };
constexpr int kSides = 2;  // [left, right], as Drive.msg's LEFT = 0, RIGHT = 1
constexpr int kImuSize = 3;
// After the last stop message: time for roscpp's I/O thread to write it out
// before the publisher closes.
constexpr double kLinger = 0.05;
// s to release the topics after the stop messages (roscpp asks the master, which may
// not answer): with stop_hold and kLinger the process ends within 2 s of the stop.
constexpr double kReleaseDeadline = 1.0;
// Plausibility bounds of /imu/data: the widest full-scale range of the MEMS IMUs
// that robots like the Jackal carry (+-2000 deg/s, +-16 g); a larger reading cannot
// come from the sensor.
constexpr double kGyroBound = 34.9, kAccBound = 156.9;

std::string ms(double s) {
  return fmt::format("{:.3f} ms", s * 1e3);
}

using robot_io::rejections;

}  // namespace

// The block's side of a run: the link and what the block measures.
struct JackalRos::Link {
  std::unique_ptr<ros_io::JackalLink> ros;
  ros_io::JackalSample sample;
  bool finished = false;
  std::string stop_reason;
  long clamped = 0, not_finite = 0;
  robot_io::HitTiming timing;  // lateness, sensor ages, hit to publish, timing_log
  explicit Link(double rate) : timing(rate) {}
};

BlockDoc JackalRos::doc(const BlockDoc* sim) {
  BlockDoc d{
      "jackal_ros",
      "The Jackal over ROS 1 (the robot or jackal_sim_node), with jackal_sim's ports: "
      "/joint_states, /imu/data in, jackal_msgs/Drive on /cmd_drive out, at `rate` on the wall "
      "clock; stops the robot on every stop",
      {{"mode", "", "velocity (wheel speeds, rad/s) | pwm (duty in [-1, 1]): the Drive mode sent"},
       {"rate", "500", "Hz: hits (latest sensors out, command published); the thesis' loop"},
       {"namespace", "\"\"", "ROS namespace of the topics (empty: the node's, normally /)"},
       {"joint_states_topic", "joint_states", "sensor_msgs/JointState, velocity in rad/s"},
       {"imu_topic", "imu/data", "sensor_msgs/Imu: angular_velocity.z, linear_acceleration.x/y"},
       {"cmd_topic", "cmd_drive", "jackal_msgs/Drive, published at `rate`"},
       {"left_joints", "front_left_wheel rear_left_wheel", "joints averaged into w_L"},
       {"right_joints", "front_right_wheel rear_right_wheel", "joints averaged into w_R"},
       {"timeout", "0.2", "s without /joint_states or /imu/data that stops the run"},
       {"connect_timeout", "5", "s to wait before t = 0 for both sensors and a command subscriber"},
       {"master_timeout", "1", "s without an answer from the ROS master that stops the run"},
       {"velocity_limit", "20.4", "rad/s, velocity mode: 2 m/s top speed / 0.098 m wheel radius"},
       {"wheel_speed_bound", "2 x velocity_limit",
        "rad/s: a /joint_states velocity beyond it is implausible; the message is rejected"},
       {"gyro_bound", "34.9",
        "rad/s: |angular_velocity.z| beyond it (an IMU's +-2000 deg/s range) is rejected"},
       {"acc_bound", "156.9",
        "m/s^2: |linear_acceleration.x/y| beyond it (an IMU's +-16 g range) is rejected"},
       {"stop_hold", "0.1", "s of zero command (at `rate`) on every stop, then MODE_NONE"},
       {"exclusive", "true", "refuse to run while another node publishes the command topic"},
       {"trigger", "none",
        "none | joint_states: each accepted /joint_states releases the next hit at once (on its "
        "grid time, at most time.trigger_lead early: default one period) instead of at its wall "
        "time"},
       {"timing_log", "\"\"",
        "CSV file: per hit, sensor arrival, hit and send times (steady clock, s); \"\" = none"}},
      {{"command", "2",
        "[left, right]: wheel speeds in rad/s (mode velocity) or PWM duty (mode pwm)"}},
      {jackal_ports::encoders("the latest /joint_states"),
       jackal_ports::imu("the latest /imu/data")}};
  robot_io::add_ignored_sim_params(d, sim, "jackal_ros");
  return d;
}

JackalRos::JackalRos(const Params& p)
    : name_(p.block()),
      rate_(p.number("rate", 500.0)),
      timeout_(p.number("timeout", 0.2)),
      connect_timeout_(p.number("connect_timeout", 5.0)),
      master_timeout_(p.number("master_timeout", 1.0)),
      stop_hold_(p.number("stop_hold", 0.1)),
      exclusive_(p.boolean("exclusive", true)),
      trigger_joint_states_(robot_io::joint_states_trigger(p)),
      ns_(p.string("namespace", "")),
      joint_states_topic_(p.string("joint_states_topic", "joint_states")),
      imu_topic_(p.string("imu_topic", "imu/data")),
      cmd_topic_(p.string("cmd_topic", "cmd_drive")),
      timing_log_(p.string("timing_log", "")),
      left_joints_(
          ros_io::split_names(p.string("left_joints", "front_left_wheel rear_left_wheel"))),
      right_joints_(
          ros_io::split_names(p.string("right_joints", "front_right_wheel rear_right_wheel"))) {
  limits_.mode = ros_io::parse_drive_mode(p);
  limits_.velocity_limit = p.number("velocity_limit", 20.4);
  wheel_speed_bound_ = p.number("wheel_speed_bound", 2 * limits_.velocity_limit);
  gyro_bound_ = p.number("gyro_bound", kGyroBound);
  acc_bound_ = p.number("acc_bound", kAccBound);
  auto positive = [&](double v, const char* n) {
    p.require(std::isfinite(v) && v > 0, n, "must be positive and finite");
  };
  positive(rate_, "rate");
  positive(timeout_, "timeout");
  positive(connect_timeout_, "connect_timeout");
  positive(master_timeout_, "master_timeout");
  positive(limits_.velocity_limit, "velocity_limit");
  positive(wheel_speed_bound_, "wheel_speed_bound");
  positive(gyro_bound_, "gyro_bound");
  positive(acc_bound_, "acc_bound");
  p.require(std::isfinite(stop_hold_) && stop_hold_ >= 0, "stop_hold", "must not be negative");
  p.require(timeout_ * rate_ >= 1, "timeout", "must be at least one period (1 / rate)");
  p.require(!left_joints_.empty(), "left_joints", "must name at least one joint");
  p.require(!right_joints_.empty(), "right_joints", "must name at least one joint");
  for (const auto& n : left_joints_)
    p.require(std::find(right_joints_.begin(), right_joints_.end(), n) == right_joints_.end(),
              "right_joints", "joint '" + n + "' is also in left_joints");
  ros_io::require_ros_name(p, "namespace", ns_, true);
  ros_io::require_ros_name(p, "joint_states_topic", joint_states_topic_);
  ros_io::require_ros_name(p, "imu_topic", imu_topic_);
  ros_io::require_ros_name(p, "cmd_topic", cmd_topic_);
  set_sample_time(SampleTime::discrete(rate_));
  add_input("command", kSides);
  add_output("encoders", kSides);
  add_output("imu", kImuSize);
}

JackalRos::~JackalRos() {
  if (link_ && !link_->finished) finish(false);
}

void JackalRos::start() {
  link_ = std::make_unique<Link>(rate_);
  ros_io::JackalTopics topics;
  topics.ns = ns_;
  topics.joint_states = joint_states_topic_;
  topics.imu = imu_topic_;
  topics.cmd = cmd_topic_;
  topics.left_joints = left_joints_;
  topics.right_joints = right_joints_;
  topics.master_period = master_timeout_ / 4;
  topics.master_timeout = master_timeout_;
  topics.wheel_speed_bound = wheel_speed_bound_;
  topics.gyro_bound = gyro_bound_;
  topics.acc_bound = acc_bound_;
  if (HitTrigger* trigger = hit_trigger(); trigger && trigger_joint_states_)
    topics.on_joint_states = [trigger] { trigger->notify(); };
  if (!timing_log_.empty())
    link_->timing.open_log(timing_log_, fmt::format("jackal_ros '{}'", name_));
  link_->ros = std::make_unique<ros_io::JackalLink>(topics);
  // Before t = 0: both sensors, a command subscriber, and no other command publisher.
  // A stop request (Ctrl-C) ends the wait at once: the engine then ends the run.
  const std::string missing =
      link_->ros->wait_connected(connect_timeout_, exclusive_, [this] { return stop_requested(); });
  if (stop_requested()) {
    link_->stop_reason = "interrupted while waiting to connect";
    return;
  }
  if (!missing.empty()) stop(missing);
}

void JackalRos::stop(const std::string& why) {
  if (link_) link_->stop_reason = why;
  throw RuntimeError(fmt::format("jackal_ros '{}': {}; stopping the robot", name_, why));
}

void JackalRos::output(const Context& c, std::span<Vector> y) {
  Link& L = *link_;
  L.timing.hit(c.t);
  const auto now = Clock::now();
  ros_io::JackalLink& ros = *L.ros;
  ros_io::JackalSample& s = L.sample;
  ros.sample(s);
  if (ros_io::shutdown_requested()) {
    std::string reason;
    ros_io::shutdown_requested(&reason);
    stop(fmt::format("the node {} was asked to shut down by the master (rosnode kill, or another "
                     "node took its name): {}",
                     ros_io::node_name(), reason.empty() ? "no reason given" : reason));
  }
  if (!ros.ros_ok()) stop("the ROS node was shut down (ros::shutdown) during the run");
  if (exclusive_ && s.intruder) stop(ros_io::intruder_message(ros.cmd_topic(), ros.intruder()));
  const double master_silent = seconds(s.master_ok, now);
  if (master_silent > master_timeout_)
    stop(fmt::format("the ROS master at {} has not answered for {:.3f} s", ros_io::master_uri(),
                     master_silent));
  const double js_age = seconds(s.joint_states_at, now), imu_age = seconds(s.imu_at, now);
  if (js_age > timeout_)
    stop(robot_io::silence(ros.joint_states_topic(), js_age, timeout_, ros.joint_states_stats()));
  if (imu_age > timeout_)
    stop(robot_io::silence(ros.imu_topic(), imu_age, timeout_, ros.imu_stats()));
  y[kEncoders] << s.wheels[0], s.wheels[1];
  y[kImu] << s.imu[0], s.imu[1], s.imu[2];
  L.timing.sensor_age(js_age);
}

void JackalRos::publish(DriveMode mode, double left, double right) {
  link_->ros->send(mode, left, right);
}

void JackalRos::update(const Context& c, VecMap xd_next) {
  Link& L = *link_;
  switch (ros_io::limit_command(limits_, c.u(0), sent_)) {
    case ros_io::Limited::not_finite:
      ++L.not_finite;
      xd_next.setZero();
      stop(fmt::format("the command at t = {} s is not finite (NaN or Inf); it was not sent", c.t));
    case ros_io::Limited::clamped:
      ++L.clamped;
      break;
    case ros_io::Limited::ok:
      break;
  }
  publish(limits_.mode, sent_[0], sent_[1]);
  xd_next = sent_;
  L.timing.sent(c.t, L.sample);
}

void JackalRos::finish(bool normal) {
  if (!link_ || link_->finished) return;
  Link& L = *link_;
  L.finished = true;
  const bool can_send = L.ros && L.ros->can_send();
  if (can_send) {
    // The zero command for stop_hold at `rate`, then MODE_NONE.
    robot_io::send_stop_sequence([this](DriveMode m, double l, double r) { publish(m, l, r); },
                                 limits_.mode, rate_, stop_hold_);
    std::this_thread::sleep_for(std::chrono::duration<double>(kLinger));
  }
  sent_.setZero();
  // Releasing the topics asks the master; one that stopped answering must not hold the
  // process: past the deadline the program ends without roscpp's static teardown.
  if (L.ros && !L.ros->stop(kReleaseDeadline))
    request_exit_without_teardown(fmt::format(
        "jackal_ros '{}': the ROS master did not answer within {} s while the topics were "
        "released",
        name_, kReleaseDeadline));
  L.timing.close_log();
  if (!normal) {
    const std::string why = robot_io::stop_cause(L.stop_reason, stop_requested());
    std::fprintf(stderr, "jackal_ros '%s': stopped (%s); %s\n", name_.c_str(), why.c_str(),
                 can_send ? "sent the zero command and MODE_NONE"
                 : L.ros  ? "could NOT send the zero command: the ROS node was already shut down"
                          : "nothing sent (not connected)");
  }
}

std::vector<std::string> JackalRos::report() const {
  if (!link_ || !link_->ros) return {};
  const Link& L = *link_;
  const ros_io::JackalLink& ros = *L.ros;
  const auto js = ros.joint_states_stats(), imu = ros.imu_stats();
  std::vector<std::string> out = {
      fmt::format("{}: {} messages, max gap {}, {}; {}: {} messages, max gap {}, {}",
                  ros.joint_states_topic(), js.count, ms(js.max_gap), rejections(js),
                  ros.imu_topic(), imu.count, ms(imu.max_gap), rejections(imu)),
      fmt::format("{}: {} messages sent, mode {} ({} commands clamped, {} not finite and not "
                  "sent)",
                  ros.cmd_topic(), ros.sent(), ros_io::mode_name(limits_.mode), L.clamped,
                  L.not_finite)};
  for (auto& line : L.timing.report(ros.joint_states_topic(), "publish")) out.push_back(line);
  return out;
}

}  // namespace aidrive
