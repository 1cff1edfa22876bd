#include "plant/ros/jackal_link.hpp"

#include <fmt/format.h>
#include <jackal_msgs/Drive.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "plant/ros/queue_node.hpp"
#include "plant/sensor_latch.hpp"

namespace aidrive::ros_io {

static_assert(static_cast<int>(DriveMode::velocity) == jackal_msgs::Drive::MODE_VELOCITY);
static_assert(static_cast<int>(DriveMode::pwm) == jackal_msgs::Drive::MODE_PWM);
static_assert(static_cast<int>(DriveMode::none) == jackal_msgs::Drive::MODE_NONE);

namespace {

using robot_io::kImuSize;
// s to wait, once the robot is connected, for the command topic's other listed subscribers.
constexpr double kSubscriberGrace = 1.0;

/// What roscpp holds for the link: released on a thread with a deadline (roscpp
/// unregisters each topic with the master, which may not answer).
struct Handles {
  explicit Handles(const std::string& ns) : node(ns) {}
  QueueNode node;
  ros::Subscriber joint_states_sub, imu_sub;
  ros::Publisher cmd;
};

std::string intruder_refusal(const std::string& topic, const std::string& node) {
  if (node.rfind("/aidrive", 0) == 0)
    return fmt::format(
        "{0} is also published by {1}, another aidrive controller: two controllers would "
        "interleave their commands on the robot (exclusive: false would allow exactly that); "
        "find and stop it first (rosnode list; rosnode info {1}; rosnode kill {1})",
        topic, node);
  return fmt::format(
      "{0} is also published by {1}: stop that publisher first (rosnode info {1} shows it, "
      "rosnode kill {1} stops it; docs/hardware.md, \"Stop jackal_node's own /cmd_drive\"), "
      "or set exclusive: false if it is not a command source",
      topic, node);
}

}  // namespace

std::string intruder_message(const std::string& topic, const std::string& node) {
  return intruder_refusal(topic, node);
}

struct JackalLink::Impl {
  JackalTopics topics;
  robot_io::SensorLatch sensors;  // the latest valid messages
  std::shared_ptr<Handles> ros;
  jackal_msgs::Drive msg;  // publishing thread only
  long sent = 0;
  std::thread monitor;
  std::atomic<bool> running{true};
  bool stopped = false, released = true;
  std::string cmd_topic, joint_states_topic, imu_topic;

  mutable std::mutex m;  // guards the fields below
  std::condition_variable wake;
  Clock::time_point master_ok = Clock::now();
  bool master_checked = false;
  int listed_subscribers = 0;  // of the command topic, as the master lists them
  std::string intruder;

  explicit Impl(const JackalTopics& t)
      : topics(t),
        sensors({t.left_joints, t.right_joints, t.wheel_speed_bound, t.gyro_bound, t.acc_bound,
                 t.on_joint_states}),
        ros(std::make_shared<Handles>(t.ns)) {}

  // Each side: the average of its named joints (the front and rear wheels are linked).
  void on_joint_states(const sensor_msgs::JointState::ConstPtr& js) {
    sensors.joint_states(
        js->name.size(), [&](std::size_t i) -> std::string_view { return js->name[i]; },
        js->velocity.size(), js->velocity.data(), js->header.stamp.toSec());
  }

  void on_imu(const sensor_msgs::Imu::ConstPtr& in) {
    const double values[kImuSize] = {in->angular_velocity.z, in->linear_acceleration.x,
                                     in->linear_acceleration.y};
    sensors.imu(values);
  }

  // Asks the master who publishes the command topic: its answer proves it alive,
  // and a second publisher (the stock jackal_node) is a second command source.
  // Each question is given up after master_timeout, or at once when the link stops.
  void watch_master(const std::string& topic, const std::string& self) {
    std::vector<std::string> nodes;
    std::unique_lock<std::mutex> lock(m);
    while (running.load()) {
      lock.unlock();
      int subscribers = 0;
      const bool answered =
          publishers_of(topic, nodes, topics.master_timeout, &running, &subscribers);
      const auto now = Clock::now();
      lock.lock();
      if (answered) {
        master_ok = now;
        master_checked = true;
        listed_subscribers = subscribers;
        intruder.clear();
        for (const auto& n : nodes)
          if (n != self) intruder = n;
      }
      sensors.notify();
      wake.wait_for(lock, std::chrono::duration<double>(topics.master_period),
                    [&] { return !running.load(); });
    }
  }
};

JackalLink::JackalLink(const JackalTopics& topics) {
  ensure_node();
  impl_ = std::make_unique<Impl>(topics);
  Impl& I = *impl_;
  Handles& h = *I.ros;
  ros::NodeHandle& nh = h.node.handle();
  const auto hints = ros::TransportHints().tcpNoDelay();
  I.released = false;
  h.joint_states_sub = nh.subscribe(topics.joint_states, 5, &Impl::on_joint_states, &I, hints);
  h.imu_sub = nh.subscribe(topics.imu, 5, &Impl::on_imu, &I, hints);
  h.cmd = nh.advertise<jackal_msgs::Drive>(topics.cmd, 10);
  I.cmd_topic = h.cmd.getTopic();
  I.joint_states_topic = h.joint_states_sub.getTopic();
  I.imu_topic = h.imu_sub.getTopic();
  h.node.spin();
  I.monitor = std::thread(
      [&I, topic = I.cmd_topic, self = ros::this_node::getName()] { I.watch_master(topic, self); });
}

JackalLink::~JackalLink() {
  stop();
}

std::string JackalLink::wait_connected(double timeout, bool exclusive,
                                       const std::function<bool()>& interrupted) {
  Impl& I = *impl_;
  Handles& h = *I.ros;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout));
  std::optional<Clock::time_point> ready_since;
  for (;;) {
    if (interrupted && interrupted()) return "interrupted while waiting to connect";
    const int connected = static_cast<int>(h.cmd.getNumSubscribers());
    const bool subscribed = connected > 0;
    std::unique_lock<std::mutex> lock(I.m);
    if (exclusive && !I.intruder.empty()) return intruder_refusal(I.cmd_topic, I.intruder);
    if (I.sensors.both_arrived() && subscribed && I.master_checked) {
      // Also every other subscriber the master lists (e.g. `rosbag record` beside the
      // robot) before the first command, so that none misses the run's start; a
      // registered subscriber that never connects (a dead node's stale entry) is given
      // up after kSubscriberGrace.
      const auto now = Clock::now();
      if (!ready_since) ready_since = now;
      if (connected >= I.listed_subscribers || seconds(*ready_since, now) >= kSubscriberGrace)
        return {};
    }
    if (Clock::now() >= deadline) {
      std::vector<std::string> missing;
      auto sensor = [&](const ros::Subscriber& sub, const StreamStats& s) {
        if (s.count > 0) return;
        std::string line = fmt::format("no {} message ({} publishers, {} messages rejected",
                                       sub.getTopic(), sub.getNumPublishers(), s.rejected);
        if (!s.first_rejection.empty()) line += ": " + s.first_rejection;
        missing.push_back(line + ")");
      };
      sensor(h.joint_states_sub, I.sensors.joint_states_stats());
      sensor(h.imu_sub, I.sensors.imu_stats());
      if (!subscribed)
        missing.push_back(fmt::format(
            "no subscriber on {} (is jackal_node or jackal_sim_node running?)", I.cmd_topic));
      if (!I.master_checked) missing.push_back("no answer from the master");
      return fmt::format("not connected after connect_timeout = {} s (master {}): {}", timeout,
                         master_uri(), fmt::join(missing, "; "));
    }
    lock.unlock();
    I.sensors.wait_for(std::chrono::milliseconds(10));
  }
}

void JackalLink::sample(JackalSample& s) const {
  const Impl& I = *impl_;
  I.sensors.sample(s);
  std::lock_guard<std::mutex> lock(I.m);
  s.master_ok = I.master_ok;
  s.intruder = !I.intruder.empty();
}

std::string JackalLink::intruder() const {
  std::lock_guard<std::mutex> lock(impl_->m);
  return impl_->intruder;
}

bool JackalLink::ros_ok() const {
  return node_ok();
}

bool JackalLink::can_send() const {
  // After a shutdown requested by the master roscpp still runs (ros_node.hpp).
  return !impl_->released && ros::ok() && impl_->ros->cmd;
}

void JackalLink::send(DriveMode mode, double left, double right) {
  Impl& I = *impl_;
  if (I.released) return;
  I.msg.mode = static_cast<std::int8_t>(mode);
  I.msg.drivers[jackal_msgs::Drive::LEFT] = static_cast<float>(left);
  I.msg.drivers[jackal_msgs::Drive::RIGHT] = static_cast<float>(right);
  I.ros->cmd.publish(I.msg);
  ++I.sent;
}

bool JackalLink::stop(double deadline) {
  Impl& I = *impl_;
  if (I.stopped) return true;
  I.stopped = true;
  {
    std::lock_guard<std::mutex> lock(I.m);
    I.running.store(false);
  }
  I.wake.notify_all();
  I.ros->node.stop();
  if (I.monitor.joinable()) I.monitor.join();  // its question to the master gives up at once
  // Unsubscribing and unadvertising ask the master; so does a shutdown that it requested.
  I.released = true;
  return run_with_deadline(
      [h = std::move(I.ros)]() mutable {
        h->joint_states_sub.shutdown();
        h->imu_sub.shutdown();
        h->cmd.shutdown();
        h.reset();
        finish_requested_shutdown();
      },
      deadline);
}

StreamStats JackalLink::joint_states_stats() const {
  return impl_->sensors.joint_states_stats();
}

StreamStats JackalLink::imu_stats() const {
  return impl_->sensors.imu_stats();
}

long JackalLink::sent() const {
  return impl_->sent;
}

std::string JackalLink::joint_states_topic() const {
  return impl_->joint_states_topic;
}
std::string JackalLink::imu_topic() const {
  return impl_->imu_topic;
}
std::string JackalLink::cmd_topic() const {
  return impl_->cmd_topic;
}

}  // namespace aidrive::ros_io
