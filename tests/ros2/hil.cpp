// jackal_ros2 over DDS on loopback: a HIL run against jackal_sim_node2, and every stop
// path ending with the zero command then MODE_NONE seen by an independent cmd_drive
// reader in this process (Ctrl-C, the robot vanishing); the refusals before t = 0
// (another cmd_drive writer, a QoS that cannot match) and the rejection of implausible
// joint states, each naming what is wrong.
#include <signal.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tests/ros2/dds_fixture.hpp"

using namespace aidrive;
using namespace std::chrono_literals;
using Catch::Matchers::Contains;

namespace {

/// The mean of column `name` of a CSV log over t >= t0.
double mean_from(const std::string& path, const std::string& name, double t0) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::istringstream header(line);
  int col = -1, i = 0;
  for (std::string cell; std::getline(header, cell, ','); ++i)
    if (cell == name) col = i;
  REQUIRE(col >= 0);
  double sum = 0;
  int n = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::vector<double> v;
    for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::stod(cell));
    if (v.size() > static_cast<std::size_t>(col) && v[0] >= t0) {
      sum += v[col];
      ++n;
    }
  }
  REQUIRE(n > 0);
  return sum / n;
}

/// A thesis diagram over DDS against jackal_sim_node2 and simulated alone: the wheel
/// speeds of its circle over the last second must agree. The loop is the same; what
/// differs is the timing (wall-clock hits, sensor samples aged up to one 20 Hz encoder
/// period, the DDS hop): measured here it moves the mean wheel speeds by <= 0.04 rad/s;
/// 0.15 rad/s (5 % of the outer wheel's 3.2 rad/s) leaves room for a loaded machine
/// while a controller that lost the circle (or a swapped side) is far outside it.
void tracks_the_circle(const std::string& diagram) {
  const auto& env = test::dds_env();
  test::TempDir dir("aidrive_ros2_circle");
  test::ChildProcess node({test::jackal_sim_node2()}, dir.path() + "/node", env);
  auto hil = test::run_program(test::aidrive_run(dir.path() + "/hil", {}, diagram), 60s, env);
  INFO(hil.out << hil.err);
  REQUIRE(hil.code == 0);
  auto sim = test::run_program({test::aidrive_cli(), "run", test::source_file(diagram), "--out",
                                dir.path() + "/sim", "--no-plot", "-q"},
                               60s, env);
  INFO(sim.out << sim.err);
  REQUIRE(sim.code == 0);
  for (const char* wheel : {"plant.encoders[0]", "plant.encoders[1]"}) {
    INFO(wheel);
    const double over_dds = mean_from(dir.path() + "/hil/log.csv", wheel, 5.0);
    const double simulated = mean_from(dir.path() + "/sim/log.csv", wheel, 5.0);
    CHECK(std::abs(simulated) > 0.5);  // the circle: both wheels turn
    CHECK(over_dds == Approx(simulated).margin(0.15));
  }
}

}  // namespace

TEST_CASE(
    "the hierarchical thesis controller (PWM) drives its circle over DDS as it does simulated",
    "[ros2]") {
  tracks_the_circle("diagrams/hierarchical.yaml");
}

TEST_CASE(
    "the non-hierarchical thesis controller (wheel speeds) drives its circle over DDS as it does "
    "simulated",
    "[ros2]") {
  tracks_the_circle("diagrams/nonhierarchical.yaml");
}

TEST_CASE(
    "jackal_ros2 tracks a wheel-speed step on jackal_sim_node2 over DDS and ends with the zero "
    "command then MODE_NONE",
    "[ros2]") {
  const auto& env = test::dds_env();
  test::TempDir dir("aidrive_ros2_hil");
  test::DriveRecorder recorder;
  test::ChildProcess node({test::jackal_sim_node2()}, dir.path() + "/node", env);
  const std::string timing = dir.path() + "/timing.csv";
  auto run = test::run_program(
      test::aidrive_run(dir.path() + "/run",
                        {"--set", "time.duration=3", "--set", "plant.timing_log=" + timing}),
      30s, env);
  INFO(run.out << run.err);
  REQUIRE(run.code == 0);
  CHECK_THAT(run.out, Contains("rt/j100_0000/platform/motors/cmd_drive"));
  // The timing log: a row per hit (3 s at 500 Hz), each hit after the joint states it
  // used arrived and before its command was written; the wheels it read.
  std::ifstream log(timing);
  std::string line;
  std::getline(log, line);
  CHECK(line == "t,hit,joint_states_arrival,joint_states_stamp,sent,w_L,w_R");
  int rows = 0, ordered = 0;
  for (; std::getline(log, line); ++rows) {
    std::vector<double> v;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::stod(cell));
    ordered += v.size() == 7 && v[2] <= v[1] && v[1] <= v[4] && v[3] > 0;
  }
  CHECK(rows >= 1500);
  CHECK(ordered == rows);
  CHECK_THAT(run.out, Contains("age of rt/j100_0000/platform/joint_states at the hits"));
  // The step [2, 3] rad/s from t = 1 s: the MCU's PID holds it within 0.3 rad/s after 2 s
  // (the plant's velocity loop settles in about 0.5 s; 0.3 rad/s is 10 % of the step).
  const auto row = test::last_row(dir.path() + "/run/log.csv");
  REQUIRE(row.size() == 8);  // t, cmd [2], encoders [2], imu [3]
  CHECK(row[3] == Approx(2.0).margin(0.3));
  CHECK(row[4] == Approx(3.0).margin(0.3));
  const auto r = recorder.records();
  REQUIRE(test::ends_with_zero_then_none(r));
  CHECK(node.running());
}

TEST_CASE(
    "with the platform service stopped jackal_ros2 drives on what the MCU leaves: wheel speeds "
    "from motors/feedback and the best-effort imu_0/data_raw",
    "[ros2]") {
  const auto& env = test::dds_env();
  test::TempDir dir("aidrive_ros2_feedback");
  test::DriveRecorder recorder;
  test::ChildProcess node(
      {test::jackal_sim_node2(), "--set", "robot.imu_topic=sensors/imu_0/data_raw", "--set",
       "robot.imu_qos=best_effort", "--set",
       "robot.joint_states_topic=platform/unused_joint_states"},
      dir.path() + "/node", env);
  auto run = test::run_program(
      test::aidrive_run(
          dir.path() + "/run",
          {"--set", "time.duration=3", "--set", "plant.wheel_source=feedback", "--set",
           "plant.imu_topic=sensors/imu_0/data_raw", "--set", "plant.imu_qos=best_effort"}),
      30s, env);
  INFO(run.out << run.err);
  REQUIRE(run.code == 0);
  CHECK_THAT(run.out, Contains("rt/j100_0000/platform/motors/feedback: "));
  const auto row = test::last_row(dir.path() + "/run/log.csv");
  REQUIRE(row.size() == 8);
  CHECK(row[3] == Approx(2.0).margin(0.3));  // as the joint-states run above
  CHECK(row[4] == Approx(3.0).margin(0.3));
  REQUIRE(test::ends_with_zero_then_none(recorder.records()));
}

TEST_CASE("on Ctrl-C jackal_ros2 sends the zero command then MODE_NONE and exits 130", "[ros2]") {
  const auto& env = test::dds_env();
  test::TempDir dir("aidrive_ros2_sigint");
  test::DriveRecorder recorder;
  test::ChildProcess node({test::jackal_sim_node2()}, dir.path() + "/node", env);
  test::ChildProcess run(test::aidrive_run(dir.path() + "/run"), dir.path() + "/aidrive", env);
  REQUIRE(test::driving(recorder, 200));
  run.signal(SIGINT);
  auto code = run.wait(10s);
  INFO(run.out() << run.err());
  REQUIRE(code == 130);
  CHECK_THAT(run.err(), Contains("sent the zero command and MODE_NONE"));
  REQUIRE(test::wait_until([&] { return test::ends_with_zero_then_none(recorder.records()); }, 2s));
}

TEST_CASE(
    "when the robot vanishes (jackal_sim_node2 killed) jackal_ros2 stops on the sensor "
    "timeout with the zero command then MODE_NONE and exits 1 naming the silent topic",
    "[ros2]") {
  const auto& env = test::dds_env();
  test::TempDir dir("aidrive_ros2_loss");
  test::DriveRecorder recorder;
  test::ChildProcess node({test::jackal_sim_node2()}, dir.path() + "/node", env);
  test::ChildProcess run(test::aidrive_run(dir.path() + "/run"), dir.path() + "/aidrive", env);
  REQUIRE(test::driving(recorder, 200));
  node.signal(SIGKILL);
  auto code = run.wait(10s);
  INFO(run.out() << run.err());
  REQUIRE(code == 1);
  // Both sensors fall silent: the one whose last sample is older times out first (the
  // IMU's, at 70 Hz, when the node died between a joint-states sample and the next IMU one).
  CHECK_THAT(run.err(), Contains("no rt/j100_0000/platform/joint_states for") ||
                            Contains("no rt/j100_0000/sensors/imu_0/data for"));
  CHECK_THAT(run.err(), Contains("sent the zero command and MODE_NONE"));
  REQUIRE(test::wait_until([&] { return test::ends_with_zero_then_none(recorder.records()); }, 2s));
  CHECK(std::filesystem::exists(dir.path() + "/run/log.csv"));
}

TEST_CASE(
    "jackal_ros2 refuses to run while another DDS writer writes cmd_drive, naming it, and runs "
    "with exclusive: false",
    "[ros2]") {
  const auto& env = test::dds_env();
  test::TempDir dir("aidrive_ros2_other");
  test::DriveRecorder recorder;
  test::ChildProcess node({test::jackal_sim_node2()}, dir.path() + "/node", env);
  test::OtherDriveWriter other;
  SECTION("refused") {
    auto run = test::run_program(
        test::aidrive_run(dir.path() + "/run", {"--set", "time.duration=0.5"}), 30s, env);
    INFO(run.out << run.err);
    REQUIRE(run.code == 1);
    CHECK_THAT(run.err, Contains("rt/j100_0000/platform/motors/cmd_drive is also written by the "
                                 "DDS writer"));
    CHECK_THAT(run.err, Contains("clearpath_platform_msgs::msg::dds_::Drive_"));
    CHECK_THAT(run.err, Contains("exclusive: false"));
  }
  SECTION("allowed") {
    auto run = test::run_program(
        test::aidrive_run(dir.path() + "/run",
                          {"--set", "time.duration=0.5", "--set", "plant.exclusive=false"}),
        30s, env);
    INFO(run.out << run.err);
    REQUIRE(run.code == 0);
  }
}

TEST_CASE(
    "jackal_ros2 with a reliable IMU reader facing a best-effort IMU writer fails before t = 0 "
    "naming the incompatible reliability",
    "[ros2]") {
  const auto& env = test::dds_env();
  test::TempDir dir("aidrive_ros2_qos");
  test::ChildProcess node({test::jackal_sim_node2(), "--set", "robot.imu_qos=best_effort"},
                          dir.path() + "/node", env);
  SECTION("reliable reader: refused") {
    auto run = test::run_program(
        test::aidrive_run(dir.path() + "/run", {"--set", "time.duration=0.5"}), 30s, env);
    INFO(run.out << run.err);
    REQUIRE(run.code == 1);
    CHECK_THAT(run.err, Contains("reliable reader of rt/j100_0000/sensors/imu_0/data"));
    CHECK_THAT(run.err, Contains("incompatible reliability"));
  }
  SECTION("best-effort reader: runs") {
    auto run = test::run_program(
        test::aidrive_run(dir.path() + "/run",
                          {"--set", "time.duration=0.5", "--set", "plant.imu_qos=best_effort"}),
        30s, env);
    INFO(run.out << run.err);
    REQUIRE(run.code == 0);
  }
}

TEST_CASE(
    "jackal_ros2 rejects implausible joint states (a real recording's 263430.5 rad/s) and "
    "stops naming the joint, with the zero command then MODE_NONE",
    "[ros2]") {
  const auto& env = test::dds_env();
  test::TempDir dir("aidrive_ros2_implausible");
  test::FakeRobot robot;
  test::DriveRecorder recorder;  // also the matched cmd_drive reader the block waits for
  test::ChildProcess run(test::aidrive_run(dir.path() + "/run"), dir.path() + "/aidrive", env);
  REQUIRE(test::driving(recorder, 50));
  robot.set_joints({"front_left_wheel_joint", "front_right_wheel_joint", "rear_left_wheel_joint",
                    "rear_right_wheel_joint"},
                   {0.0, 263430.5, 0.0, 0.0});
  auto code = run.wait(10s);
  INFO(run.out() << run.err());
  REQUIRE(code == 1);
  CHECK_THAT(run.err(), Contains("no valid rt/j100_0000/platform/joint_states"));
  CHECK_THAT(run.err(), Contains("front_right_wheel_joint) = 263430.5, beyond wheel_speed_bound"));
  REQUIRE(test::wait_until([&] { return test::ends_with_zero_then_none(recorder.records()); }, 2s));
}

TEST_CASE(
    "with wheel_source: feedback a motor driver's fault rejects the feedback and stops the run "
    "naming the driver, with the zero command then MODE_NONE",
    "[ros2]") {
  const auto& env = test::dds_env();
  test::TempDir dir("aidrive_ros2_fault");
  test::FakeRobot robot;
  test::DriveRecorder recorder;
  test::ChildProcess run(
      test::aidrive_run(dir.path() + "/run", {"--set", "plant.wheel_source=feedback"}),
      dir.path() + "/aidrive", env);
  REQUIRE(test::driving(recorder, 50));
  robot.set_right_driver_fault(true);
  auto code = run.wait(10s);
  INFO(run.out() << run.err());
  REQUIRE(code == 1);
  CHECK_THAT(run.err(), Contains("no valid rt/j100_0000/platform/motors/feedback"));
  CHECK_THAT(run.err(), Contains("drivers[1] reports a driver fault"));
  REQUIRE(test::wait_until([&] { return test::ends_with_zero_then_none(recorder.records()); }, 2s));
}

TEST_CASE(
    "without a robot jackal_ros2 gives up after connect_timeout naming what is missing, and "
    "Ctrl-C ends the wait at once with exit 130",
    "[ros2]") {
  const auto& env = test::dds_env();
  test::TempDir dir("aidrive_ros2_connect");
  SECTION("connect_timeout") {
    auto run = test::run_program(
        test::aidrive_run(dir.path() + "/run", {"--set", "plant.connect_timeout=0.5"}), 30s, env);
    INFO(run.out << run.err);
    REQUIRE(run.code == 1);
    CHECK_THAT(run.err, Contains("not connected after connect_timeout = 0.5 s (DDS domain " +
                                 std::to_string(test::test_domain())));
    CHECK_THAT(run.err,
               Contains("no rt/j100_0000/platform/joint_states sample (0 writers matched"));
    CHECK_THAT(run.err, Contains("no reader of rt/j100_0000/platform/motors/cmd_drive matched"));
  }
  SECTION("Ctrl-C while connecting") {
    test::ChildProcess run(
        test::aidrive_run(dir.path() + "/run", {"--set", "plant.connect_timeout=60"}),
        dir.path() + "/aidrive", env);
    std::this_thread::sleep_for(500ms);
    run.signal(SIGINT);
    auto code = run.wait(5s);  // far below connect_timeout
    INFO(run.out() << run.err());
    REQUIRE(code == 130);
    CHECK_THAT(run.err(), Contains("stopped (interrupted while waiting to connect)"));
  }
}
