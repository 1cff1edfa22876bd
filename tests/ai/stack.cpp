// Layers stacked in diagram files: the examples run, two layers joined by
// down/up are not an algebraic loop, a three-level stack written only as a
// diagram settles with every level consistent with the prior handed down.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "engine/errors.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;
using namespace aidrive::test;

namespace {

double last(const RunResult& r, const std::string& column) {
  return r.log.column(column).back();
}

// Largest value of a column over [t0, t1).
double max_over(const RunResult& r, const std::string& column, double t0, double t1) {
  const auto& t = r.log.t();
  const auto& c = r.log.column(column);
  double m = -1e300;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t0 && t[k] < t1) m = std::max(m, c[k]);
  return m;
}

}  // namespace

TEST_CASE("examples/one_layer.yaml brings the wheels to the command", "[ai][examples]") {
  const RunResult r = run_file("examples/one_layer.yaml");
  REQUIRE(r.stats.completed);
  CHECK(last(r, "motors.out[0]") == Approx(3.0).margin(1e-3));
  CHECK(last(r, "motors.out[1]") == Approx(5.0).margin(1e-3));
  CHECK(last(r, "layer.free_energy[0]") < 1e-4);
  CHECK(max_over(r, "layer.free_energy[0]", 0.5, 1.0) > 100.0);
}

TEST_CASE(
    "two layers joined by down -> prior and up -> below are not an algebraic loop and "
    "drive the robot to the command",
    "[ai][examples][stack]") {
  const RunResult r = run_file("examples/two_layer.yaml");
  REQUIRE(r.stats.completed);
  CHECK(last(r, "body.out[0]") == Approx(0.2).margin(2e-3));
  CHECK(last(r, "body.out[2]") == Approx(0.4).margin(2e-3));
  // The wheel speeds the kinematics give for (0.2, 0.4): docs/design.md §4.
  CHECK(last(r, "top.down[0]") == Approx(0.894).margin(5e-3));
  CHECK(last(r, "top.down[1]") == Approx(3.188).margin(5e-3));
}

TEST_CASE("the two-layer example also runs with continuous layers integrated by CVODE",
          "[ai][examples][stack]") {
  // Drop the layers' `rate: 500`: beliefs, causal states and actions become continuous states.
  std::string yaml = source_text("examples/two_layer.yaml");
  for (std::size_t at; (at = yaml.find("\n    rate: 500")) != std::string::npos;)
    yaml.erase(at, std::string("\n    rate: 500").size());
  REQUIRE(yaml.find("rate: 500") == std::string::npos);
  const RunResult r = run_yaml(yaml);
  REQUIRE(r.stats.completed);
  CHECK(last(r, "body.out[0]") == Approx(0.2).margin(2e-3));
  CHECK(last(r, "body.out[2]") == Approx(0.4).margin(2e-3));
}

TEST_CASE("wiring a port a layer does not have is an error naming the port", "[ai][stack]") {
  const std::string yaml = R"(
diagram: miswired
time: {duration: 1}
blocks:
  cmd: {type: constant, value: [1, 2]}
  zero: {type: constant, value: [0, 0]}
  L: {type: layer, n_x: 2, order: 1}
wires: [cmd.out -> L.prior, zero.out -> L.below]
)";
  CHECK_THROWS_AS(run_yaml(yaml), InputError);
  CHECK_THROWS_WITH(run_yaml(yaml), Catch::Contains("below"));
}

TEST_CASE(
    "a three-level stack written only as a diagram settles, each level consistent with "
    "the prior handed down",
    "[ai][examples][stack]") {
  const RunResult r = run_file("examples/three_level.yaml");
  REQUIRE(r.stats.completed);
  const double end = r.log.t().back();
  for (const std::string level : {"intent", "body", "wheels"}) {
    const std::string F = level + ".free_energy[0]";
    INFO(level);
    // After the command step at 0.5 s the free energy rises, then decays to a steady value.
    const double peak = max_over(r, F, 0.5, 1.5);
    double previous = peak;
    for (double t0 = 1.5; t0 < end; t0 += 2.0) {
      const double window = max_over(r, F, t0, t0 + 2.0);
      CHECK(window < previous);
      previous = window;
    }
    CHECK(last(r, F) < 1e-6 * peak);
    CHECK(std::abs(last(r, F) - max_over(r, F, end - 1.0, end + 1.0)) < 1e-6);
  }
  // Each level's order-0 beliefs equal the prior handed down by the level above.
  for (int i = 0; i < 3; ++i) {
    CHECK(last(r, fmt::format("intent.mu_x[{}]", i)) ==
          Approx(last(r, fmt::format("cmd.out[{}]", i))).margin(1e-3));
    CHECK(last(r, fmt::format("body.mu_x[{}]", i)) ==
          Approx(last(r, fmt::format("intent.down[{}]", i))).margin(1e-3));
  }
  for (int i = 0; i < 2; ++i)
    CHECK(last(r, fmt::format("wheels.mu_x[{}]", i)) ==
          Approx(last(r, fmt::format("body.down[{}]", i))).margin(1e-3));
  // And the robot does what the top was told.
  CHECK(last(r, "kinematics.out[0]") == Approx(0.2).margin(1e-3));
  CHECK(last(r, "kinematics.out[2]") == Approx(0.4).margin(1e-3));
}
