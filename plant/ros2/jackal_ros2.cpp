#include "plant/ros2/jackal_ros2.hpp"

#include "plant/jackal_ports.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>

#include "engine/errors.hpp"
#include "engine/hit_trigger.hpp"
#include "plant/hit_timing.hpp"
#include "plant/robot_block.hpp"

namespace aidrive {

using dds_io::Clock;
using robot_io::DriveMode;

namespace {

enum Out { kEncoders, kImu };
// After the last stop sample: time for Cyclone to put it on the wire before the
// participant goes.
constexpr double kLinger = 0.05;
// Plausibility bounds of the IMU (as jackal_ros): the widest full-scale range of the
// MEMS IMUs robots like the Jackal carry (+-2000 deg/s, +-16 g).
constexpr double kGyroBound = 34.9, kAccBound = 156.9;
constexpr const char* kLeftJoints = "front_left_wheel_joint rear_left_wheel_joint";
constexpr const char* kRightJoints = "front_right_wheel_joint rear_right_wheel_joint";

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::vector<std::string> split_names(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// The DDS topic of parameter `param` (default `fallback`) in the block's namespace.
std::string topic(const Params& p, const std::string& ns, const std::string& param,
                  const std::string& fallback) {
  const std::string name = p.string(param, fallback);
  dds_io::require_ros2_name(p, param, name);
  return dds_io::ros2_topic(ns, name);
}

}  // namespace

struct JackalRos2::Run {
  std::unique_ptr<dds_io::JackalDdsLink> dds;
  dds_io::JackalDdsSample sample;
  bool finished = false;
  std::string stop_reason;
  long clamped = 0, not_finite = 0;
  robot_io::HitTiming timing;  // lateness, sensor ages, hit to write, timing_log
  explicit Run(double rate) : timing(rate) {}
};

BlockDoc JackalRos2::doc(const BlockDoc* sim) {
  BlockDoc d{
      "jackal_ros2",
      "The Jackal over ROS 2 (a J100 on Humble or Jazzy, or jackal_sim_node2) through plain "
      "Cyclone DDS, with jackal_sim's ports: platform/joint_states, sensors/imu_0/data in, "
      "clearpath_platform_msgs/Drive on platform/motors/cmd_drive out (best effort) or, route "
      "cmd_vel, a body velocity to twist_mux, at `rate` on the wall clock; stops the robot on "
      "every stop",
      {{"mode", "",
        "velocity (wheel speeds, rad/s) | pwm (duty in [-1, 1]): the Drive mode sent; twist "
        "([v, omega] in m/s, rad/s) with route: cmd_vel"},
       {"route", "cmd_drive",
        "cmd_drive (Drive to the MCU; the platform's own writer stopped) | cmd_vel (body "
        "velocity to twist_mux's external input, the platform running; mode twist)"},
       {"cmd_vel_topic", "cmd_vel", "route cmd_vel: twist_mux's external input (0.5 s timeout)"},
       {"cmd_vel_type", "twist_stamped",
        "route cmd_vel: twist (geometry_msgs/Twist, Humble) | twist_stamped (TwistStamped, "
        "Jazzy)"},
       {"linear_limit", "2", "m/s, route cmd_vel: |v| (the J100's top speed)"},
       {"angular_limit", "4", "rad/s, route cmd_vel: |omega| (the J100 controller's limit)"},
       {"rate", "500", "Hz: hits (latest sensors out, command written)"},
       {"namespace", "j100_0000", "the robot's ROS 2 namespace (robot.yaml system.ros2.namespace)"},
       {"domain", "ROS_DOMAIN_ID or 0", "DDS domain id (robot.yaml's ROS_DOMAIN_ID)"},
       {"joint_states_topic", "platform/joint_states", "sensor_msgs/JointState, velocity rad/s"},
       {"imu_topic", "sensors/imu_0/data",
        "sensor_msgs/Imu: angular_velocity.z, linear_acceleration.x/y (data_raw without the "
        "platform service; then imu_qos: best_effort)"},
       {"cmd_topic", "platform/motors/cmd_drive",
        "route cmd_drive: clearpath_platform_msgs/Drive, written at `rate`"},
       {"wheel_source", "joint_states",
        "joint_states | feedback: w_L, w_R from the MCU's motors/feedback (measured_velocity; "
        "what is left when the platform service is stopped) instead of joint states"},
       {"feedback_topic", "platform/motors/feedback",
        "clearpath_platform_msgs/Feedback (best effort), read with wheel_source: feedback"},
       {"joint_states_qos", "reliable", "reliable | best_effort: the joint-states reader"},
       {"imu_qos", "reliable", "reliable | best_effort: the IMU reader (data_raw is best effort)"},
       {"left_joints", kLeftJoints, "joints averaged into w_L"},
       {"right_joints", kRightJoints, "joints averaged into w_R"},
       {"timeout", "0.2", "s without valid joint states or IMU that stops the run"},
       {"connect_timeout", "5", "s to wait before t = 0 for both sensors and a cmd_drive reader"},
       {"velocity_limit", "20.4", "rad/s, velocity mode: 2 m/s top speed / 0.098 m wheel radius"},
       {"wheel_speed_bound", "2 x velocity_limit",
        "rad/s: a joint-states velocity beyond it is implausible; the sample is rejected"},
       {"gyro_bound", "34.9", "rad/s: |angular_velocity.z| beyond it is rejected"},
       {"acc_bound", "156.9", "m/s^2: |linear_acceleration.x/y| beyond it is rejected"},
       {"stop_hold", "0.1", "s of zero command (at `rate`) on every stop, then MODE_NONE"},
       {"exclusive", "true",
        "refuse to run while another DDS writer (Clearpath's platform) writes cmd_drive"},
       {"trigger", "none",
        "none | joint_states: each accepted joint-states sample releases the next hit at once"},
       {"timing_log", "\"\"",
        "CSV file: per hit, sensor arrival, hit and send times (steady clock, s); \"\" = none"}},
      {{"command", "2",
        "[left, right]: wheel speeds in rad/s (mode velocity) or PWM duty (mode pwm); [v, "
        "omega] in m/s, rad/s (mode twist, route cmd_vel)"}},
      {jackal_ports::encoders("the latest platform/joint_states"),
       jackal_ports::imu("the latest IMU sample")}};
  robot_io::add_ignored_sim_params(d, sim, "jackal_ros2");
  return d;
}

JackalRos2::JackalRos2(const Params& p)
    : name_(p.block()),
      rate_(p.number("rate", 500.0)),
      timeout_(p.number("timeout", 0.2)),
      connect_timeout_(p.number("connect_timeout", 5.0)),
      stop_hold_(p.number("stop_hold", 0.1)),
      exclusive_(p.boolean("exclusive", true)),
      trigger_joint_states_(robot_io::joint_states_trigger(p)),
      timing_log_(p.string("timing_log", "")) {
  read_command_route(p);
  limits_.velocity_limit = p.number("velocity_limit", 20.4);
  const std::string ns = p.string("namespace", "j100_0000");
  dds_io::require_ros2_name(p, "namespace", ns, true);
  topics_.domain = dds_io::domain_id(p);
  topics_.joint_states = topic(p, ns, "joint_states_topic", "platform/joint_states");
  topics_.imu = topic(p, ns, "imu_topic", "sensors/imu_0/data");
  topics_.cmd = topics_.route == dds_io::Route::cmd_vel
                    ? topic(p, ns, "cmd_vel_topic", "cmd_vel")
                    : topic(p, ns, "cmd_topic", "platform/motors/cmd_drive");
  topics_.feedback = topic(p, ns, "feedback_topic", "platform/motors/feedback");
  const std::string source = p.string("wheel_source", "joint_states");
  if (source != "joint_states" && source != "feedback")
    p.fail("wheel_source", "expected joint_states or feedback, got '" + source + "'");
  topics_.wheels_from_feedback = source == "feedback";
  topics_.joint_states_qos =
      dds_io::parse_reliability(p, "joint_states_qos", dds_io::Reliability::reliable);
  topics_.imu_qos = dds_io::parse_reliability(p, "imu_qos", dds_io::Reliability::reliable);
  topics_.left_joints = split_names(p.string("left_joints", kLeftJoints));
  topics_.right_joints = split_names(p.string("right_joints", kRightJoints));
  topics_.wheel_speed_bound = p.number("wheel_speed_bound", 2 * limits_.velocity_limit);
  topics_.gyro_bound = p.number("gyro_bound", kGyroBound);
  topics_.acc_bound = p.number("acc_bound", kAccBound);
  auto positive = [&](double v, const char* n) {
    p.require(std::isfinite(v) && v > 0, n, "must be positive and finite");
  };
  positive(rate_, "rate");
  positive(timeout_, "timeout");
  positive(connect_timeout_, "connect_timeout");
  positive(limits_.velocity_limit, "velocity_limit");
  positive(topics_.wheel_speed_bound, "wheel_speed_bound");
  positive(topics_.gyro_bound, "gyro_bound");
  positive(topics_.acc_bound, "acc_bound");
  p.require(std::isfinite(stop_hold_) && stop_hold_ >= 0, "stop_hold", "must not be negative");
  p.require(timeout_ * rate_ >= 1, "timeout", "must be at least one period (1 / rate)");
  p.require(!topics_.left_joints.empty(), "left_joints", "must name at least one joint");
  p.require(!topics_.right_joints.empty(), "right_joints", "must name at least one joint");
  for (const auto& n : topics_.left_joints)
    p.require(std::find(topics_.right_joints.begin(), topics_.right_joints.end(), n) ==
                  topics_.right_joints.end(),
              "right_joints", "joint '" + n + "' is also in left_joints");
  set_sample_time(SampleTime::discrete(rate_));
  add_input("command", 2);
  add_output("encoders", 2);
  add_output("imu", 3);
}

// route cmd_drive: mode velocity | pwm; route cmd_vel: mode twist and its message type.
void JackalRos2::read_command_route(const Params& p) {
  topics_.route = dds_io::parse_route(p);
  const std::string mode = p.string("mode");
  if (topics_.route == dds_io::Route::cmd_drive) {
    if (mode == "twist")
      p.fail("mode",
             "twist ([v, omega]) is a body velocity: it goes through cmd_vel and twist_mux; set "
             "route: cmd_vel");
    limits_.mode = robot_io::parse_drive_mode(p);
    return;
  }
  p.require(mode == "twist", "mode",
            "route: cmd_vel sends a body velocity: expected twist ([v, omega]), got '" + mode + "'");
  topics_.twist_type = dds_io::parse_twist_type(p);
  twist_limits_[0] = p.number("linear_limit", 2.0);
  twist_limits_[1] = p.number("angular_limit", 4.0);
  for (auto [v, n] : {std::pair{twist_limits_[0], "linear_limit"}, {twist_limits_[1], "angular_limit"}})
    p.require(std::isfinite(v) && v > 0, n, "must be positive and finite");
}

void JackalRos2::send(DriveMode mode, double a, double b) {
  if (topics_.route == dds_io::Route::cmd_vel)
    run_->dds->send_twist(a, b);  // the stop sequence's MODE_NONE: one more zero Twist
  else
    run_->dds->send(mode, a, b);
}

JackalRos2::~JackalRos2() {
  if (run_ && !run_->finished) finish(false);
}

void JackalRos2::start() {
  run_ = std::make_unique<Run>(rate_);
  if (!timing_log_.empty())
    run_->timing.open_log(timing_log_, fmt::format("jackal_ros2 '{}'", name_));
  dds_io::JackalDdsTopics t = topics_;
  if (HitTrigger* trigger = hit_trigger(); trigger && trigger_joint_states_)
    t.on_joint_states = [trigger] { trigger->notify(); };
  run_->dds = std::make_unique<dds_io::JackalDdsLink>(t, "jackal_ros2 '" + name_ + "'");
  // Before t = 0: both sensors, a matched cmd_drive reader, no other cmd_drive writer.
  const std::string missing =
      run_->dds->wait_connected(connect_timeout_, exclusive_, [this] { return stop_requested(); });
  if (stop_requested()) {
    run_->stop_reason = "interrupted while waiting to connect";
    return;
  }
  if (!missing.empty()) stop(missing);
}

void JackalRos2::stop(const std::string& why) {
  if (run_) run_->stop_reason = why;
  throw RuntimeError(fmt::format("jackal_ros2 '{}': {}; stopping the robot", name_, why));
}

void JackalRos2::output(const Context& c, std::span<Vector> y) {
  Run& R = *run_;
  R.timing.hit(c.t);
  const auto now = Clock::now();

  dds_io::JackalDdsLink& dds = *R.dds;
  dds_io::JackalDdsSample& s = R.sample;
  dds.sample(s);
  if (s.qos_problem) stop(dds.qos_problem());
  if (exclusive_ && s.intruder)
    stop(dds_io::intruder_refusal(topics_.route, dds.cmd_topic(), dds.intruder()));
  const double js_age = seconds(s.joint_states_at, now), imu_age = seconds(s.imu_at, now);
  if (js_age > timeout_)
    stop(robot_io::silence(dds.joint_states_topic(), js_age, timeout_, dds.joint_states_stats()));
  if (imu_age > timeout_)
    stop(robot_io::silence(dds.imu_topic(), imu_age, timeout_, dds.imu_stats()));
  y[kEncoders] << s.wheels[0], s.wheels[1];
  y[kImu] << s.imu[0], s.imu[1], s.imu[2];
  R.timing.sensor_age(js_age);
}

void JackalRos2::update(const Context& c, VecMap xd_next) {
  Run& R = *run_;
  const bool twist = topics_.route == dds_io::Route::cmd_vel;
  const robot_io::Limited limited = twist ? robot_io::limit_each(twist_limits_, c.u(0), sent_)
                                          : robot_io::limit_command(limits_, c.u(0), sent_);
  switch (limited) {
    case robot_io::Limited::not_finite:
      ++R.not_finite;
      xd_next.setZero();
      stop(fmt::format("the command at t = {} s is not finite (NaN or Inf); it was not sent", c.t));
    case robot_io::Limited::clamped:
      ++R.clamped;
      break;
    case robot_io::Limited::ok:
      break;
  }
  send(limits_.mode, sent_[0], sent_[1]);
  xd_next = sent_;
  R.timing.sent(c.t, R.sample);
}

void JackalRos2::finish(bool normal) {
  if (!run_ || run_->finished) return;
  Run& R = *run_;
  R.finished = true;
  const bool can_send = R.dds && R.dds->open();
  if (can_send) {
    robot_io::send_stop_sequence([this](DriveMode m, double a, double b) { send(m, a, b); },
                                 limits_.mode, rate_, stop_hold_);
    std::this_thread::sleep_for(std::chrono::duration<double>(kLinger));
    R.dds->close();
  }
  sent_.setZero();
  R.timing.close_log();
  if (!normal) {
    const std::string why = robot_io::stop_cause(R.stop_reason, stop_requested());
    const char* sent = topics_.route == dds_io::Route::cmd_vel
                           ? "sent the zero body velocity (zero Twist) on cmd_vel"
                           : "sent the zero command and MODE_NONE";
    std::fprintf(stderr, "jackal_ros2 '%s': stopped (%s); %s\n", name_.c_str(), why.c_str(),
                 can_send ? sent : "nothing sent (not connected)");
  }
}

std::vector<std::string> JackalRos2::report() const {
  if (!run_ || !run_->dds) return {};
  const Run& R = *run_;
  const dds_io::JackalDdsLink& dds = *R.dds;
  const auto js = dds.joint_states_stats(), imu = dds.imu_stats();
  std::vector<std::string> out = {
      fmt::format("DDS domain {}: {}: {} samples, max gap {:.3f} ms, {}; {}: {} samples, max gap "
                  "{:.3f} ms, {}",
                  topics_.domain, dds.joint_states_topic(), js.count, js.max_gap * 1e3,
                  robot_io::rejections(js), dds.imu_topic(), imu.count, imu.max_gap * 1e3,
                  robot_io::rejections(imu)),
      fmt::format("{}: {} samples written, {} ({} commands clamped, {} not finite and not sent)",
                  dds.cmd_topic(), dds.sent(),
                  topics_.route == dds_io::Route::cmd_vel
                      ? std::string(dds_io::twist_message(topics_.twist_type))
                      : "mode " + std::string(robot_io::mode_name(limits_.mode)),
                  R.clamped, R.not_finite)};
  for (auto& line : R.timing.report(dds.joint_states_topic(), "write")) out.push_back(line);
  return out;
}

}  // namespace aidrive
