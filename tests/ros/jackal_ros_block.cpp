// jackal_ros and ros_drive_source as blocks, called directly in this process
// against a real roscore: fake sensor publishers feed them, a recorder watches
// /cmd_drive. (The end-to-end runs with jackal_sim_node are in hil.cpp.)
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

#include "engine/errors.hpp"
#include "plant/ros/drive_recorder.hpp"
#include "plant/ros/jackal_link.hpp"
#include "plant/ros/jackal_ros.hpp"
#include "plant/ros/ros_drive_source.hpp"
#include "plant/ros/sensor_publishers.hpp"
#include "tests/ros/ros_fixture.hpp"

using namespace aidrive;
using namespace std::chrono_literals;
using Catch::Matchers::Contains;

namespace {

const std::vector<std::string> kLeft = {"front_left_wheel", "rear_left_wheel"};
const std::vector<std::string> kRight = {"front_right_wheel", "rear_right_wheel"};

/// Publishes /joint_states and /imu/data at 200 Hz from a thread, with the joint
/// names and velocities the test sets (the robot's side of jackal_ros).
class FakeSensors {
 public:
  explicit FakeSensors(const std::string& ns = "")
      : js_(ns, "joint_states", kLeft, kRight), imu_(ns, "imu/data", "imu_link", 9.81) {
    set({"front_left_wheel", "front_right_wheel", "rear_left_wheel", "rear_right_wheel"},
        {1.0, 2.0, 1.0, 2.0});
    thread_ = std::thread([this] {
      while (running_.load()) {
        if (!paused_.load()) {
          std::lock_guard<std::mutex> lock(m_);
          js_.publish_raw(names_, velocity_);
          imu_.publish(0.25, 0.5, -0.75);
        }
        std::this_thread::sleep_for(5ms);
      }
    });
  }
  ~FakeSensors() {
    running_.store(false);
    thread_.join();
  }
  void set(std::vector<std::string> names, std::vector<double> velocity) {
    std::lock_guard<std::mutex> lock(m_);
    names_ = std::move(names);
    velocity_ = std::move(velocity);
  }
  void pause() { paused_.store(true); }

 private:
  ros_io::JointStatesPublisher js_;
  ros_io::ImuPublisher imu_;
  std::mutex m_;
  std::vector<std::string> names_;
  std::vector<double> velocity_;
  std::atomic<bool> running_{true}, paused_{false};
  std::thread thread_;
};

Params jackal_ros_params(const std::string& mode) {
  Params p("plant", "jackal_ros");
  p.set("mode", Value::string(mode));
  p.set("connect_timeout", Value::number(5.0));
  p.set("stop_hold", Value::number(0.01));
  return p;
}

/// Calls a block's output() and update() by hand at time t with `command`.
struct Hit {
  Vector command = Vector::Zero(2), xd = Vector::Zero(2), xd_next = Vector::Zero(2);
  std::vector<Vector> y{Vector::Zero(2), Vector::Zero(3)};
  const Vector* inputs[1] = {&command};

  Context context(double t) const {
    return Context{t, std::span<const Vector* const>(inputs, 1), ConstVecMap(nullptr, 0),
                   ConstVecMap(xd.data(), xd.size())};
  }
  void output(Block& b, double t) { b.output(context(t), y); }
  void update(Block& b, double t) { b.update(context(t), VecMap(xd_next.data(), 2)); }
};

/// Waits until the recorder has seen `n` more messages than `before`.
bool recorded(const ros_io::DriveRecorder& r, std::size_t n) {
  return test::wait_until([&] { return r.count() >= n; }, 2s);
}

}  // namespace

TEST_CASE(
    "jackal_ros averages each side's named joints in any order and refuses incomplete "
    "joint states",
    "[ros]") {
  test::process_master();
  ros_io::ensure_node();
  FakeSensors sensors;
  ros_io::DriveRecorder recorder;
  // The joints in another order than the robot's; each side's two wheels differ.
  sensors.set({"rear_right_wheel", "front_left_wheel", "rear_left_wheel", "front_right_wheel"},
              {4.0, 1.0, 3.0, 2.0});
  JackalRos block(jackal_ros_params("velocity"));
  block.start();
  Hit hit;
  REQUIRE(test::wait_until(
      [&] {
        hit.output(block, 0.0);
        return hit.y[0][0] == 2.0;
      },
      2s));
  CHECK(hit.y[0][0] == 2.0);  // (1 + 3) / 2
  CHECK(hit.y[0][1] == 3.0);  // (4 + 2) / 2
  CHECK(hit.y[1][0] == 0.25);
  CHECK(hit.y[1][1] == 0.5);
  CHECK(hit.y[1][2] == -0.75);

  // Without rear_left_wheel the message is refused: the outputs keep the last good one.
  sensors.set({"front_left_wheel", "front_right_wheel", "rear_right_wheel"}, {9.0, 9.0, 9.0});
  std::this_thread::sleep_for(100ms);
  hit.output(block, 0.1);
  CHECK(hit.y[0][0] == 2.0);
  CHECK(hit.y[0][1] == 3.0);
  block.finish(true);
  const auto report = block.report();
  REQUIRE(report.size() >= 1);
  CHECK_THAT(report[0], !Contains(" 0 rejected;"));
}

TEST_CASE("jackal_ros clamps commands and never sends a non-finite one", "[ros]") {
  test::process_master();
  ros_io::ensure_node();
  FakeSensors sensors;
  ros_io::DriveRecorder recorder;

  SECTION("pwm: the duty is clamped to [-1, 1]") {
    JackalRos block(jackal_ros_params("pwm"));
    block.start();
    Hit hit;
    hit.command << 2.0, -3.0;
    hit.output(block, 0.0);
    hit.update(block, 0.0);
    REQUIRE(recorded(recorder, 1));
    auto r = recorder.records().back();
    CHECK(r.mode == 1);
    CHECK(r.left == 1.0f);
    CHECK(r.right == -1.0f);
    CHECK(hit.xd_next == Eigen::Vector2d(1.0, -1.0));
    block.finish(true);
  }
  SECTION("velocity: wheel speeds within velocity_limit; NaN stops the run unsent") {
    Params p = jackal_ros_params("velocity");
    p.set("velocity_limit", Value::number(10.0));
    JackalRos block(p);
    block.start();
    Hit hit;
    hit.command << 25.0, -4.0;
    hit.output(block, 0.0);
    hit.update(block, 0.0);
    REQUIRE(recorded(recorder, 1));
    auto r = recorder.records().back();
    CHECK(r.mode == 0);
    CHECK(r.left == 10.0f);
    CHECK(r.right == -4.0f);

    hit.command << std::numeric_limits<double>::quiet_NaN(), 1.0;
    hit.output(block, 0.002);
    CHECK_THROWS_AS(hit.update(block, 0.002), RuntimeError);
    block.finish(false);  // as the engine does after the error
    REQUIRE(test::wait_until([&] { return recorder.records().back().mode == -1; }, 2s));
    const auto all = recorder.records();
    for (const auto& x : all) {
      CHECK(std::isfinite(x.left));
      CHECK(std::isfinite(x.right));
    }
    // After the good command: zero commands in velocity mode, then MODE_NONE.
    REQUIRE(all.size() >= 3);
    CHECK(all[all.size() - 2].mode == 0);
    CHECK(all[all.size() - 2].left == 0.0f);
    CHECK(all[all.size() - 2].right == 0.0f);
    CHECK(all.back().left == 0.0f);
  }
}

TEST_CASE("jackal_ros stops the run when a sensor falls silent for `timeout`", "[ros]") {
  test::process_master();
  ros_io::ensure_node();
  FakeSensors sensors;
  ros_io::DriveRecorder recorder;
  JackalRos block(jackal_ros_params("velocity"));
  block.start();
  Hit hit;
  hit.output(block, 0.0);
  sensors.pause();
  std::this_thread::sleep_for(100ms);
  CHECK_NOTHROW(hit.output(block, 0.1));  // 0.1 s < timeout = 0.2 s
  std::this_thread::sleep_for(150ms);
  try {
    hit.output(block, 0.25);
    FAIL("no watchdog stop");
  } catch (const RuntimeError& e) {
    CHECK_THAT(e.what(), Contains("no /joint_states for") && Contains("timeout 0.2 s"));
  }
  block.finish(false);
}

TEST_CASE("jackal_ros waits at most connect_timeout for the robot and says what is missing",
          "[ros]") {
  test::process_master();
  ros_io::ensure_node();
  Params p = jackal_ros_params("velocity");
  p.set("namespace", Value::string("nobody"));
  p.set("connect_timeout", Value::number(0.5));
  JackalRos block(p);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    block.start();
    FAIL("started without a robot");
  } catch (const RuntimeError& e) {
    CHECK_THAT(e.what(), Contains("no /nobody/joint_states message") &&
                             Contains("no /nobody/imu/data message") &&
                             Contains("no subscriber on /nobody/cmd_drive"));
  }
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(waited >= 0.5);
  CHECK(waited < 1.5);
  block.finish(false);
}

TEST_CASE("jackal_ros refuses to run while another node publishes /cmd_drive", "[ros]") {
  const auto& master = test::process_master();
  ros_io::ensure_node();
  FakeSensors sensors;
  ros_io::DriveRecorder recorder;
  // A second command source, as the stock jackal_node is (here: rostopic pub).
  test::TempDir dir("aidrive_intruder");
  test::ChildProcess pub({"rostopic", "pub", "-r", "20", "/cmd_drive", "jackal_msgs/Drive",
                          "{mode: 0, drivers: [0.0, 0.0]}"},
                         dir.path() + "/pub", master.env());
  REQUIRE(test::wait_until([&] { return recorder.publishers() > 0; }, 10s));
  JackalRos block(jackal_ros_params("velocity"));
  try {
    block.start();
    FAIL("started beside another /cmd_drive publisher");
  } catch (const RuntimeError& e) {
    CHECK_THAT(e.what(), Contains("/cmd_drive is also published by /rostopic"));
  }
  block.finish(false);
}

TEST_CASE("ros_drive_source passes Drive messages of its own mode only, zero otherwise", "[ros]") {
  test::process_master();
  ros_io::ensure_node();
  ros_io::JackalTopics topics;
  topics.ns = "mcu_test";
  topics.left_joints = kLeft;
  topics.right_joints = kRight;
  ros_io::JackalLink commander(topics);  // publishes /mcu_test/cmd_drive

  Params p("drive", "ros_drive_source");
  p.set("mode", Value::string("velocity"));
  p.set("namespace", Value::string("mcu_test"));
  p.set("timeout", Value::number(0.3));
  RosDriveSource source(p);
  source.start();
  std::vector<Vector> y{Vector::Zero(2)};
  Context c{};
  auto settle = [&](ros_io::DriveMode mode, double l, double r) {
    commander.send(mode, l, r);
    std::this_thread::sleep_for(100ms);
    commander.send(mode, l, r);
    std::this_thread::sleep_for(50ms);
    source.output(c, y);
    return Eigen::Vector2d(y[0]);
  };
  REQUIRE(
      test::wait_until([&] { return settle(ros_io::DriveMode::velocity, 1.5, -2.5)[0] != 0; }, 5s));
  CHECK(settle(ros_io::DriveMode::velocity, 1.5, -2.5) == Eigen::Vector2d(1.5, -2.5));
  CHECK(settle(ros_io::DriveMode::pwm, 0.5, 0.5) == Eigen::Vector2d::Zero());  // refused
  CHECK(settle(ros_io::DriveMode::none, 3.0, 3.0) == Eigen::Vector2d::Zero());
  settle(ros_io::DriveMode::velocity, 1.0, 1.0);
  std::this_thread::sleep_for(400ms);  // > timeout without a message
  source.output(c, y);
  CHECK(y[0] == Eigen::Vector2d::Zero());
  source.finish(true);
  const auto report = source.report();
  REQUIRE(report.size() == 2);
  CHECK_THAT(report[1], Contains("REFUSED") && Contains("--mode pwm"));
  CHECK_THAT(report[0], Contains("1 timeouts"));
}
