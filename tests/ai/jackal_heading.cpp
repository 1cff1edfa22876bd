// examples/jackal_heading.yaml: a nonlinear top layer with the heading in its beliefs
// steers the simulated Jackal to a commanded heading and drives along it.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <iterator>

#include "tests/support/sim_helpers.hpp"

using namespace aidrive;
using namespace aidrive::test;

namespace {
double mean_over(const RunResult& r, const std::string& column, double t0, double t1) {
  const auto& t = r.log.t();
  const auto& c = r.log.column(column);
  double s = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t0 && t[k] < t1) s += c[k], ++n;
  REQUIRE(n > 0);
  return s / n;
}

// The value of a column at the first logged time >= t.
double at(const RunResult& r, const std::string& column, double t) {
  const auto& ts = r.log.t();
  for (std::size_t k = 0; k < ts.size(); ++k)
    if (ts[k] >= t) return r.log.column(column)[k];
  FAIL("no row at t = " << t);
  return 0.0;
}
}  // namespace

TEST_CASE("the heading example turns the Jackal to the commanded heading and drives along it "
          "at the commanded speed",
          "[ai][nonlinear][examples]") {
  std::ifstream in(source_path("examples/jackal_heading.yaml"));
  const std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const RunResult r = run_yaml(yaml, {{"time.duration", "6"}});
  REQUIRE(r.stats.completed);
  // At rest before the command at 1 s; the command is [0.2 m/s, -, 1 rad].
  CHECK(std::abs(at(r, "plant.truth[7]", 0.99)) < 1e-3);
  CHECK(std::abs(at(r, "plant.truth[0]", 0.99)) < 1e-3);
  // Turned: the true heading (truth[7]) at the command, and no longer turning.
  CHECK(mean_over(r, "plant.truth[7]", 5, 6) == Approx(1.0).margin(0.03));
  CHECK(std::abs(mean_over(r, "plant.truth[2]", 5, 6)) < 0.02);
  // Driving along it: the speed and the direction of travel on the ground.
  CHECK(mean_over(r, "plant.truth[0]", 5, 6) == Approx(0.2).margin(0.01));
  const double dx = at(r, "plant.truth[5]", 5.99) - at(r, "plant.truth[5]", 5.0);
  const double dy = at(r, "plant.truth[6]", 5.99) - at(r, "plant.truth[6]", 5.0);
  CHECK(std::atan2(dy, dx) == Approx(1.0).margin(0.05));
  CHECK(std::hypot(dx, dy) / 0.99 == Approx(0.2).margin(0.01));
  // The beliefs about the heading and the speed are on the robot's.
  // (while turning it lags by about 0.05 rad; settled, it is on it)
  for (double t : {2.0, 3.0})
    CHECK(at(r, "top.mu_x[2]", t) == Approx(at(r, "plant.truth[7]", t)).margin(0.1));
  CHECK(mean_over(r, "top.mu_x[2]", 5, 6) == Approx(mean_over(r, "plant.truth[7]", 5, 6)).margin(0.01));
  CHECK(mean_over(r, "top.mu_x[0]", 5, 6) == Approx(mean_over(r, "plant.truth[0]", 5, 6)).margin(0.01));
}
