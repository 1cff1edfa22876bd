// The thesis' comparison of the two controllers (ch. 7, tables 3.1 / 7.1), checked on the
// metrics of diagrams/experiments/thesis_experiments.yaml, the study behind docs/RESULTS.md.
#include <catch2/catch.hpp>

#include "tests/thesis/thesis_study.hpp"

using aidrive::test::run_thesis_study;

namespace {
const char* const kStudy = "diagrams/experiments/thesis_experiments.yaml";
const char* const kSettleL = "settling w_L 2% [s]";
const char* const kSettleR = "settling w_R 2% [s]";
const char* const kYawRms = "yaw-rate RMS [rad/s]";
const char* const kOmegaBelief = "omega belief [rad/s]";
}  // namespace

TEST_CASE("on the box both controllers settle within 0.5 s on the wheel measurements, alike",
          "[thesis]") {
  const auto r =
      run_thesis_study(kStudy, {"nh-1-pivot-box-noise-free", "nh-2-circle-box-noise-free",
                                "h-1-pivot-box-noise-free", "h-2-circle-box-noise-free"});
  for (const char* exp : {"1-pivot-box-noise-free", "2-circle-box-noise-free"}) {
    const std::string nh = std::string("nh-") + exp, h = std::string("h-") + exp;
    for (const char* wheel : {kSettleL, kSettleR}) {
      const double t_nh = r.value(nh, wheel), t_h = r.value(h, wheel);
      CAPTURE(exp, wheel, t_nh, t_h);
      CHECK(t_nh < 0.5);
      CHECK(t_h < 0.5);
      CHECK(std::abs(t_h - t_nh) <= 0.15);  // tuned to roughly the same step response (ch. 6)
    }
    CHECK(r.value(nh, "overshoot w_R [%]") < 5);
    CHECK(r.value(h, "overshoot w_R [%]") < 5);
  }
}

TEST_CASE(
    "on the ground the hierarchical controller's yaw rate oscillates more, faster "
    "encoders shrink the gap, pivoting and circling oscillate alike",
    "[thesis]") {
  const auto r =
      run_thesis_study(kStudy, {"nh-3-pivot-ground", "nh-4-circle-ground", "h-3-pivot-ground",
                                "h-4-circle-ground", "h-4-circle-ground-encoders-100hz"});
  const double nh = r.value("nh-4-circle-ground", kYawRms);
  const double h20 = r.value("h-4-circle-ground", kYawRms);
  const double h100 = r.value("h-4-circle-ground-encoders-100hz", kYawRms);
  CAPTURE(nh, h20, h100);
  CHECK(h20 > 1.1 * nh);                // 20 Hz encoders against the MCU's full-rate PID
  CHECK(h100 < h20 / 2);                // the thesis' explanation (ch. 7.3)
  CHECK(h100 - nh < 0.5 * (h20 - nh));  // the gap shrinks (here it even reverses)
  // Not the thesis' "worst when circling": in the simulation both manoeuvres slide on
  // saturated (Coulomb) lateral friction with the same wheel-speed difference, and the
  // yaw-rate fluctuations of the two are the same (docs/RESULTS.md).
  const double h_pivot = r.value("h-3-pivot-ground", kYawRms);
  const double nh_pivot = r.value("nh-3-pivot-ground", kYawRms);
  CAPTURE(h_pivot, nh_pivot);
  CHECK(h20 == Approx(h_pivot).epsilon(0.1));
  CHECK(nh == Approx(nh_pivot).epsilon(0.1));
  for (const auto& [name, o] : r.by_name) {
    CAPTURE(name);
    CHECK(r.stable(name));
    CHECK(std::abs(r.value(name, "omega error [rad/s]")) < 0.01);
  }
}

TEST_CASE(
    "on the box the top layer's omega belief settles short of the prior, on the "
    "ground it does not, the causal states settle at the kinematic wheel speeds",
    "[thesis]") {
  const auto r =
      run_thesis_study(kStudy, {"nh-2-circle-box", "h-2-circle-box", "h-4-circle-ground"});
  // The gyro reads 0 on the box and pulls the top layer's belief below 0.4 (fig. 7.5-7.6).
  CHECK(r.value("h-2-circle-box", kOmegaBelief) < 0.39);
  CHECK(r.value("h-2-circle-box", kOmegaBelief) > 0.3);  // "slightly": the prior still dominates
  CHECK(r.value("h-4-circle-ground", kOmegaBelief) == Approx(0.4).margin(0.005));
  // The non-hierarchical controller barely weighs its gyro: no such error (ch. 7.3).
  CHECK(r.value("nh-2-circle-box", kOmegaBelief) == Approx(0.4).margin(0.005));
  // mu_v of the top layer: (v, omega) = (0.2, 0.4) through the kinematics, eq. 5.15.
  CHECK(r.value("h-4-circle-ground", "believed w_L [rad/s]") == Approx(0.894).margin(0.01));
  CHECK(r.value("h-4-circle-ground", "believed w_R [rad/s]") == Approx(3.188).margin(0.01));
}
