// jackal_ros2's body-velocity route (route: cmd_vel) over DDS on loopback: a body-velocity
// step through <namespace>/cmd_vel against jackal_sim_node2, which does what twist_mux and
// the platform's diff-drive controller do (w = (v -+ omega B / 2) / r); Twist (Humble) and
// TwistStamped (Jazzy); every stop ending with a zero Twist, seen by an independent
// cmd_vel reader in this process; the refusals of a mode that does not fit the route and
// of a cmd_vel type the robot does not read.
#include <signal.h>

#include <catch2/catch.hpp>
#include <chrono>

#include "tests/ros2/dds_fixture.hpp"

using namespace aidrive;
using namespace std::chrono_literals;
using Catch::Matchers::Contains;

namespace {

// The J100's geometry as diagrams/plants/jackal.yaml gives it: r, and the stock
// controller's separation B = wheel_separation_multiplier x track.
constexpr double kRadius = 0.098, kSeparation = 1.5 * 0.37559;
// The body-velocity step of these runs, from t = 1 s (examples/hil_velocity_step.yaml).
constexpr double kV = 0.3, kOmega = 0.6;

std::vector<std::string> twist_run(const std::string& out, const std::string& type,
                                   std::vector<std::string> extra = {}) {
  std::vector<std::string> sets = {"--set", "plant.route=cmd_vel",
                                   "--set", "plant.mode=twist",
                                   "--set", "plant.cmd_vel_type=" + type,
                                   "--set", "up.after=[0.3,0.6]",
                                   "--set", "down.after=[-0.3,-0.6]"};
  for (auto& e : extra) sets.push_back(std::move(e));
  return test::aidrive_run(out, sets);
}

bool ends_with_zero_twist(const std::vector<test::TwistRecord>& r) {
  return !r.empty() && r.back().v == 0.0 && r.back().omega == 0.0 && r.back().other == 0.0;
}

/// A body-velocity step through cmd_vel in `type` (twist | twist_stamped), the robot
/// reading that type: the wheels reach the diff-drive controller's speeds and the run
/// ends with a zero Twist.
void drives_the_step_through_cmd_vel(const std::string& type) {
  const auto& env = test::dds_env();
  test::TempDir dir("aidrive_ros2_cmd_vel");
  const auto kind =
      type == "twist" ? dds_io::TwistType::twist : dds_io::TwistType::twist_stamped;
  test::TwistRecorder recorder(kind);
  test::ChildProcess node({test::jackal_sim_node2(), "--set", "robot.cmd_vel_type=" + type},
                          dir.path() + "/node", env);
  const auto start = std::chrono::system_clock::now();
  auto run = test::run_program(twist_run(dir.path() + "/run", type, {"--set", "time.duration=3"}),
                               30s, env);
  INFO(run.out << run.err);
  REQUIRE(run.code == 0);
  CHECK_THAT(run.out, Contains("rt/j100_0000/cmd_vel: "));
  CHECK_THAT(run.out, Contains(type == "twist" ? "geometry_msgs/msg/Twist "
                                               : "geometry_msgs/msg/TwistStamped "));
  // w_L = (v - omega B / 2) / r = 1.34 rad/s, w_R = 4.79 rad/s (on the box): the MCU's PID
  // holds them within 0.3 rad/s (as the wheel-speed step) 2 s after the step.
  const auto row = test::last_row(dir.path() + "/run/log.csv");
  REQUIRE(row.size() == 8);  // t, cmd [2], encoders [2], imu [3]
  CHECK(row[3] == Approx((kV - kOmega * kSeparation / 2) / kRadius).margin(0.3));
  CHECK(row[4] == Approx((kV + kOmega * kSeparation / 2) / kRadius).margin(0.3));
  const auto r = recorder.records();
  int stepped = 0;
  for (const auto& x : r) stepped += x.v == kV && x.omega == kOmega && x.other == 0.0;
  CHECK(stepped > 100);  // 2 s at 500 Hz, reliable: nearly all of them
  REQUIRE(ends_with_zero_twist(r));
  if (kind == dds_io::TwistType::twist_stamped) {
    // Stamped with the wall clock (the Jazzy diff-drive controller drops old commands).
    const double t0 = std::chrono::duration<double>(start.time_since_epoch()).count();
    CHECK(r.back().stamp > t0);
    CHECK(r.back().stamp < t0 + 30);
    CHECK(r.back().frame_id == "base_link");
  }
  CHECK(node.running());
}

}  // namespace

TEST_CASE(
    "through cmd_vel as TwistStamped (Jazzy) jackal_ros2 drives a body-velocity step on "
    "jackal_sim_node2 to the diff-drive controller's wheel speeds and ends with a zero Twist",
    "[ros2]") {
  drives_the_step_through_cmd_vel("twist_stamped");
}

TEST_CASE(
    "through cmd_vel as Twist (Humble) jackal_ros2 drives a body-velocity step on "
    "jackal_sim_node2 to the diff-drive controller's wheel speeds and ends with a zero Twist",
    "[ros2]") {
  drives_the_step_through_cmd_vel("twist");
}

TEST_CASE("on Ctrl-C jackal_ros2 on cmd_vel sends zero Twists, the last one zero, and exits 130",
          "[ros2]") {
  const auto& env = test::dds_env();
  test::TempDir dir("aidrive_ros2_cmd_vel_sigint");
  test::TwistRecorder recorder(dds_io::TwistType::twist_stamped);
  test::ChildProcess node({test::jackal_sim_node2()}, dir.path() + "/node", env);
  test::ChildProcess run(twist_run(dir.path() + "/run", "twist_stamped"), dir.path() + "/aidrive",
                         env);
  REQUIRE(test::wait_until(
      [&] {
        int n = 0;
        for (const auto& x : recorder.records()) n += x.v == kV;
        return n >= 50;
      },
      10s));
  run.signal(SIGINT);
  auto code = run.wait(10s);
  INFO(run.out() << run.err());
  REQUIRE(code == 130);
  CHECK_THAT(run.err(), Contains("sent the zero body velocity (zero Twist) on cmd_vel"));
  REQUIRE(test::wait_until([&] { return ends_with_zero_twist(recorder.records()); }, 2s));
  // The stop hold: at least 0.1 s of zero Twists at 500 Hz after the last moving one.
  const auto r = recorder.records();
  int zeros = 0;
  for (auto it = r.rbegin(); it != r.rend() && it->v == 0.0 && it->omega == 0.0; ++it) ++zeros;
  CHECK(zeros >= 40);
}

TEST_CASE(
    "jackal_ros2 on cmd_vel whose type the robot does not read (Twist to a Jazzy robot) names "
    "cmd_vel_type after connect_timeout",
    "[ros2]") {
  const auto& env = test::dds_env();
  test::TempDir dir("aidrive_ros2_cmd_vel_type");
  test::ChildProcess node({test::jackal_sim_node2()}, dir.path() + "/node", env);  // TwistStamped
  auto run = test::run_program(
      twist_run(dir.path() + "/run", "twist", {"--set", "plant.connect_timeout=1"}), 30s, env);
  INFO(run.out << run.err);
  REQUIRE(run.code == 1);
  CHECK_THAT(run.err, Contains("no reader of rt/j100_0000/cmd_vel matched"));
  CHECK_THAT(run.err, Contains("geometry_msgs/msg/Twist here"));
  CHECK_THAT(run.err, Contains("(cmd_vel_type)"));
}

TEST_CASE("jackal_ros2 refuses a mode that does not fit its command route, saying which fits",
          "[ros2]") {
  const auto& env = test::dds_env();
  test::TempDir dir("aidrive_ros2_route");
  SECTION("twist on cmd_drive") {
    auto run = test::run_program(
        test::aidrive_run(dir.path() + "/run", {"--set", "plant.mode=twist"}), 30s, env);
    INFO(run.out << run.err);
    REQUIRE(run.code == 2);
    CHECK_THAT(run.err, Contains("set route: cmd_vel"));
  }
  SECTION("wheel speeds on cmd_vel") {
    auto run = test::run_program(
        test::aidrive_run(dir.path() + "/run", {"--set", "plant.route=cmd_vel"}), 30s, env);
    INFO(run.out << run.err);
    REQUIRE(run.code == 2);
    CHECK_THAT(run.err, Contains("route: cmd_vel sends a body velocity: expected twist"));
  }
  SECTION("an unknown cmd_vel type") {
    auto run = test::run_program(twist_run(dir.path() + "/run", "twist_jazzy"), 30s, env);
    INFO(run.out << run.err);
    REQUIRE(run.code == 2);
    CHECK_THAT(run.err, Contains("expected twist (Humble) or twist_stamped (Jazzy)"));
  }
}
