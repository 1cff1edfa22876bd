// jackal_sim on the ground and on the box: kinematics that emerge from the
// contact model, MCU speed control, stick-slip, and passivity.
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/plant/jackal_diagram.hpp"

using namespace aidrive;
using namespace aidrive::test;

namespace {
constexpr double kRadius = 0.098;   // jackal.yaml wheel_radius
constexpr double kTrack = 0.37559;  // jackal.yaml track

std::string constant(double a, double b) {
  return fmt::format("{{type: constant, value: [{}, {}]}}", a, b);
}
}  // namespace

TEST_CASE(
    "jackal_sim: unequal wheel speeds on the ground give a virtual width near the thesis' "
    "0.5621 m",
    "[plant][no-asan]") {
  // Thesis ch. 3.1: two different wheel speeds, omega from the IMU, b = r (w_R - w_L) / omega.
  const std::vector<std::pair<double, double>> speeds = {{-1.15, 1.15}, {-3, 3}, {0.894, 3.188},
                                                         {2, 4},        {1, 3},  {4, 6}};
  for (const auto& [wl, wr] : speeds) {
    JackalRun r;
    r.mode = "velocity";
    r.command = constant(wl, wr);
    r.duration = 3.0;
    const MemoryLog log = run_yaml(jackal_yaml(r)).log;
    const double enc_l = mean_over(log, "plant.encoders[0]", 1.5);
    const double enc_r = mean_over(log, "plant.encoders[1]", 1.5);
    const double gyro = mean_over(log, "plant.imu[0]", 1.5);
    const double b = kRadius * (enc_r - enc_l) / gyro;
    CAPTURE(wl, wr, enc_l, enc_r, gyro, b);
    // The friction ellipse gives b = 2 (c^2 + rho^2 a^2) / c = 0.5621 m for a pivot
    // (docs/plant.md); circling moves it by a few mm (observed 0.559-0.562 m). The
    // band is +-0.006 m (1 %): a 1 % change of the lateral friction ratio moves b by
    // about 0.005 m, so a wrong contact geometry or friction model shows.
    CHECK(b > 0.5561);
    CHECK(b < 0.5681);
    CHECK(enc_l == Approx(wl).epsilon(0.02));  // the MCU holds the commanded speeds
    CHECK(enc_r == Approx(wr).epsilon(0.02));
  }
}

TEST_CASE("jackal_sim: equal wheel speeds drive straight at v = r w", "[plant]") {
  for (double w : {1.0, 5.0}) {
    JackalRun r;
    r.mode = "velocity";
    r.command = constant(w, w);
    r.duration = 2.0;
    const MemoryLog log = run_yaml(jackal_yaml(r)).log;
    const double v = mean_over(log, "plant.truth[0]", 1.0);
    CAPTURE(w, v);
    // Rolling straight needs only the longitudinal slip that carries the drivetrain's
    // losses (observed 0.2-0.3 %); 1 % leaves room for that and catches a wrong radius.
    CHECK(std::abs(v - kRadius * w) < 0.01 * kRadius * w);
    CHECK(std::abs(mean_over(log, "plant.truth[2]", 1.0)) < 1e-6);
  }
}

TEST_CASE("jackal_sim: full PWM on the ground drives at about the 2 m/s top speed", "[plant]") {
  JackalRun r;
  r.command = constant(1, 1);
  r.duration = 2.0;
  const double v = mean_over(run_yaml(jackal_yaml(r)).log, "plant.truth[0]", 1.5);
  CHECK(v == Approx(2.0).epsilon(0.05));
}

TEST_CASE("jackal_sim: twist mode goes through the stock diff-drive kinematics with 1.5 x track",
          "[plant]") {
  JackalRun r;
  r.mode = "twist";
  r.command = constant(0.2, 0.4);
  r.duration = 2.0;
  const MemoryLog log = run_yaml(jackal_yaml(r)).log;
  const double separation = 1.5 * kTrack;
  CHECK(mean_over(log, "plant.encoders[0]", 1.0) ==
        Approx((0.2 - 0.4 * separation / 2) / kRadius).epsilon(0.02));
  CHECK(mean_over(log, "plant.encoders[1]", 1.0) ==
        Approx((0.2 + 0.4 * separation / 2) / kRadius).epsilon(0.02));
  // The robot turns at about the commanded rate because 1.5 x track is close to the virtual width.
  CHECK(mean_over(log, "plant.truth[2]", 1.0) == Approx(0.4).epsilon(0.05));
}

TEST_CASE(
    "jackal_sim: on the box the MCU PID brings the wheels to 3 rad/s within 0.1 s and the "
    "gyro reads only noise",
    "[plant]") {
  JackalRun r;
  r.mode = "velocity";
  r.command = constant(3, 3);
  r.duration = 1.0;
  r.plant_extra = ", on_box: true";
  r.log_rate = 1000;
  const MemoryLog log = run_yaml(jackal_yaml(r)).log;
  const auto& t = log.t();
  for (const char* wheel : {"plant.truth[3]", "plant.truth[4]"}) {
    const auto& w = log.column(wheel);
    double reached = -1;
    for (std::size_t i = 0; i < t.size() && reached < 0; ++i)
      if (w[i] >= 0.95 * 3) reached = t[i];
    CAPTURE(wheel, reached);
    CHECK(reached > 0);
    CHECK(reached < 0.1);
    for (double x : window(log, wheel, 0.1)) REQUIRE(std::abs(x - 3) < 0.05 * 3);
  }
  // The chassis does not move; the gyro mean is zero within its noise (0.01 rad/s per sample).
  for (int i : {0, 1, 2, 5, 6, 7}) CHECK(mean_over(log, fmt::format("plant.truth[{}]", i), 0) == 0);
  const auto gyro = window(log, "plant.imu[0]", 0);
  double mean = 0, var = 0;
  for (double g : gyro) mean += g / gyro.size();
  for (double g : gyro) var += (g - mean) * (g - mean) / (gyro.size() - 1);
  CAPTURE(mean, std::sqrt(var));
  CHECK(std::abs(mean) < 4 * 0.01 / std::sqrt(70.0));  // 70 independent samples in 1 s
  CHECK(std::sqrt(var) == Approx(0.01).epsilon(0.3));
}

namespace {
// Stick-slip cycles of a wheel-speed trace: entries into |w| < 5 % of the peak after a slip
// above half the peak.
int stick_slip_cycles(const std::vector<double>& w) {
  double peak = 0;
  for (double x : w) peak = std::max(peak, std::abs(x));
  int cycles = 0;
  bool slipping = false;
  for (double x : w) {
    if (std::abs(x) > 0.5 * peak) slipping = true;
    if (slipping && std::abs(x) < 0.05 * peak) {
      ++cycles;
      slipping = false;
    }
  }
  return cycles;
}
}  // namespace

TEST_CASE(
    "jackal_sim: a slow pivot at low PWM sticks and slips repeatedly, not when static "
    "friction equals kinetic friction",
    "[plant]") {
  JackalRun r;
  r.command = constant(-0.082, 0.082);
  r.duration = 4.0;
  r.log_rate = 500;
  r.signals = "[plant.truth]";
  const MemoryLog log = run_yaml(jackal_yaml(r)).log;
  for (const char* wheel : {"plant.truth[3]", "plant.truth[4]"}) {
    const auto w = window(log, wheel, 1.5);
    CAPTURE(wheel);
    CHECK(stick_slip_cycles(w) >= 4);  // a cycle takes about 0.4 s here
  }
  // The same pivot with mu_static = mu_kinetic slides steadily.
  const MemoryLog smooth = run_yaml(jackal_yaml(r), {{"plant.mu_static", "[0.5, 0.505]"}}).log;
  const auto w = window(smooth, "plant.truth[4]", 1.5);
  const auto [lo, hi] = std::minmax_element(w.begin(), w.end());
  CAPTURE(*lo, *hi);
  CHECK(stick_slip_cycles(w) == 0);
  CHECK(*lo > 0.1);
  CHECK(*hi - *lo < 0.01 * *hi);
}

TEST_CASE("jackal_sim: with zero command the robot comes to rest and its energy never grows",
          "[plant]") {
  JackalRun r;
  r.command = "{type: step, time: 1.0, before: [0.3, 0.6], after: [0, 0]}";
  r.duration = 4.0;
  r.log_rate = 1000;
  r.signals = "[plant.truth, plant.energy]";
  r.time_extra = ", rtol: 1.0e-9, atol: 1.0e-12";
  const MemoryLog log = run_yaml(jackal_yaml(r)).log;
  const auto& t = log.t();
  std::vector<double> energy(t.size(), 0.0);
  for (int k = 0; k < 4; ++k) {
    const auto& e = log.column(fmt::format("plant.energy[{}]", k));
    for (std::size_t i = 0; i < t.size(); ++i) energy[i] += e[i];
  }
  double grown = 0;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i - 1] >= 1.0) grown = std::max(grown, energy[i] - energy[i - 1]);
  CAPTURE(grown);
  CHECK(energy[t.size() / 4 - 1] > 1.0);  // it was moving
  CHECK(grown < 1e-7);
  CHECK(energy.back() < 1e-6);
  for (int i : {0, 1, 2, 3, 4})
    CHECK(std::abs(log.column(fmt::format("plant.truth[{}]", i)).back()) < 1e-3);

  // In velocity mode, the MCU holds a zero command at rest.
  JackalRun v;
  v.mode = "velocity";
  v.command = "{type: step, time: 0.5, before: [1, 2], after: [0, 0]}";
  v.duration = 4.0;
  const MemoryLog vl = run_yaml(jackal_yaml(v)).log;
  for (int i : {0, 1, 2, 3, 4})
    CHECK(std::abs(vl.column(fmt::format("plant.truth[{}]", i)).back()) < 1e-3);
}
