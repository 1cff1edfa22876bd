// examples/jackal_heading.yaml: a nonlinear top layer with the heading in its beliefs
// steers the simulated Jackal to a commanded heading and drives along it.
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/support/sim_helpers.hpp"

using namespace aidrive;
using namespace aidrive::test;

TEST_CASE("the heading example turns the Jackal to the commanded heading and drives along it "
          "at the commanded speed",
          "[ai][nonlinear][examples][no-asan]") {
  const RunResult r =
      run_yaml(source_text("examples/jackal_heading.yaml"), {{"time.duration", "6"}});
  REQUIRE(r.stats.completed);
  // At rest before the command at 1 s; the command is [0.2 m/s, -, 1 rad].
  CHECK(std::abs(value_at(r, "plant.truth[7]", 0.99)) < 1e-3);
  CHECK(std::abs(value_at(r, "plant.truth[0]", 0.99)) < 1e-3);
  // Turned: the true heading (truth[7]) at the command, and no longer turning.
  CHECK(mean_over(r, "plant.truth[7]", 5, 6) == Approx(1.0).margin(0.03));
  CHECK(std::abs(mean_over(r, "plant.truth[2]", 5, 6)) < 0.02);
  // Driving along it: the speed and the direction of travel on the ground.
  CHECK(mean_over(r, "plant.truth[0]", 5, 6) == Approx(0.2).margin(0.01));
  const double dx = value_at(r, "plant.truth[5]", 5.99) - value_at(r, "plant.truth[5]", 5.0);
  const double dy = value_at(r, "plant.truth[6]", 5.99) - value_at(r, "plant.truth[6]", 5.0);
  CHECK(std::atan2(dy, dx) == Approx(1.0).margin(0.05));
  CHECK(std::hypot(dx, dy) / 0.99 == Approx(0.2).margin(0.01));
  // The beliefs about the heading and the speed are on the robot's.
  // (while turning it lags by about 0.05 rad; settled, it is on it)
  for (double t : {2.0, 3.0})
    CHECK(value_at(r, "top.mu_x[2]", t) == Approx(value_at(r, "plant.truth[7]", t)).margin(0.1));
  CHECK(mean_over(r, "top.mu_x[2]", 5, 6) == Approx(mean_over(r, "plant.truth[7]", 5, 6)).margin(0.01));
  CHECK(mean_over(r, "top.mu_x[0]", 5, 6) == Approx(mean_over(r, "plant.truth[0]", 5, 6)).margin(0.01));
}
