// The thesis' low-level tuning (ch. 6.2.1, fig. 6.1-6.5), checked on the metrics of
// diagrams/tuning/bottom_layer_study.yaml (docs/results/tuning_bottom.md).
#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>

#include "tests/support/sim_helpers.hpp"
#include "tests/thesis/thesis_study.hpp"

using aidrive::test::run_thesis_study;

namespace {
const char* const kStudy = "diagrams/tuning/bottom_layer_study.yaml";
const char* const kSettle = "settling 2% [s]";
const char* const kBelief = "belief settling 2% [s]";
}  // namespace

TEST_CASE(
    "the tuned bottom layer settles within 0.5 s, smaller tau and larger kappa_x "
    "and kappa_a speed it up, and kappa_a is the first to go unstable",
    "[thesis]") {
  const auto r = run_thesis_study(kStudy, {"tau-1", "tau-0.1", "kappa_x-0.1", "kappa_a-0.02",
                                           "kappa_a-0.2", "kappa_a-0.4", "kappa_x-2"});
  CHECK(r.value("tau-0.1", kSettle) < 0.5);
  // fig. 6.1: tau = 1 has not even reached the prior after 2 s (the bias towards eta is small)
  CHECK(r.value("tau-1", "error at 3 s [rad/s]") < -0.5);
  // fig. 6.2: kappa_x speeds up the beliefs
  CHECK(r.value("kappa_x-0.1", kBelief) > 2 * r.value("tau-0.1", kBelief));
  // fig. 6.3: kappa_a speeds up the wheels, then rings, then diverges
  CHECK(r.value("kappa_a-0.02", kSettle) > 2 * r.value("tau-0.1", kSettle));
  CHECK(r.value("kappa_a-0.2", "overshoot [%]") > 2 * r.value("tau-0.1", "overshoot [%]"));
  CHECK_FALSE(r.stable("kappa_a-0.4"));
  CHECK(r.stable("kappa_x-2"));  // four times the tuned kappa_x is still fine
}

TEST_CASE(
    "the bottom layer runs at loop rates from 50 to 500 Hz, smoother the faster, at "
    "20 Hz forward Euler diverges with the tuned tau",
    "[thesis]") {
  const auto r =
      run_thesis_study(kStudy, {"rate-20", "rate-20-tau-0.25", "rate-50", "rate-100", "rate-500"});
  // kappa_x Pi_x h / tau^2 = 0.5 * 1 * 0.05 / 0.01 = 2.5 > 2 at 20 Hz: Euler diverges.
  CHECK_FALSE(r.stable("rate-20"));
  CHECK(r.stable("rate-20-tau-0.25"));  // 0.4: stable, the thesis' "no problem" at 20 Hz
  for (const char* run : {"rate-50", "rate-100", "rate-500"}) CHECK(r.stable(run));
  // fig. 6.4: faster loops give smoother (less overshooting) responses
  CHECK(r.value("rate-50", "overshoot [%]") > r.value("rate-100", "overshoot [%]"));
  CHECK(r.value("rate-100", "overshoot [%]") > r.value("rate-500", "overshoot [%]"));
  CHECK(r.value("rate-500", kSettle) < r.value("rate-50", kSettle));
}

TEST_CASE("the hierarchical controller's bottom layer is the one tuned on its own", "[thesis]") {
  const YAML::Node alone = YAML::LoadFile(
      aidrive::test::source_path("diagrams/tuning/bottom_layer.yaml"))["blocks"]["bottom"];
  const YAML::Node stacked =
      YAML::LoadFile(aidrive::test::source_path("diagrams/hierarchical.yaml"))["blocks"]["bottom"];
  REQUIRE(alone.IsMap());
  REQUIRE(stacked.IsMap());
  CHECK(alone.size() == stacked.size());
  for (const auto& kv : alone) {
    const std::string key = kv.first.as<std::string>();
    CAPTURE(key);
    REQUIRE(stacked[key]);
    if (key == "include") continue;  // the same loop file, seen from two directories
    CHECK(YAML::Dump(kv.second) == YAML::Dump(stacked[key]));
  }
}
