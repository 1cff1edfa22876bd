// The fixed-step rosenbrock2 solver as a faster stand-in for CVODE on the thesis'
// 500 Hz loop (docs/engine.md, docs/PERFORMANCE.md): both shipped controllers,
// circle on the ground, sensor noise on (same seeds), logs compared signal by signal.
// Also with continuous beliefs (the layers integrated with the plant), where the
// command step reaches the ODE: its error and its order of convergence.
#include <fmt/format.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/csv_log.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;

namespace {
using test::largest_difference;
using test::plus;
using test::LogDifference;
using test::run_file;

const std::vector<std::string> continuous_beliefs = {"top.rate=~", "bottom.rate=~"};
const std::vector<std::string> rosenbrock2_at_half_ms = {"time.solver=rosenbrock2",
                                                         "time.step=0.0005"};
}  // namespace

TEST_CASE("rosenbrock2 at 0.5 ms reproduces the CVODE logs of both thesis controllers",
          "[thesis][solver]") {
  for (const char* file : {"diagrams/hierarchical.yaml", "diagrams/nonhierarchical.yaml"}) {
    INFO(file);
    const auto cvode = run_file(file, {"time.solver=cvode-bdf"});
    const auto rosenbrock2 = run_file(file, {"time.solver=rosenbrock2", "time.step=0.0005"});
    CHECK(cvode.stats.solver_restarts > 2000);  // CVODE restarts at every 500 Hz hit or more
    CHECK(rosenbrock2.stats.solver_restarts == 0);
    // Where CVODE's time goes after each restart: many small steps and LU factorisations.
    CHECK(rosenbrock2.stats.solver_steps * 3 < cvode.stats.solver_steps);
    CHECK(rosenbrock2.stats.linear_setups * 4 < cvode.stats.linear_setups);
    REQUIRE(cvode.log.columns() == rosenbrock2.log.columns());
    REQUIRE(cvode.log.rows() == rosenbrock2.log.rows());
    for (const auto& name : cvode.log.columns()) {
      const auto& a = cvode.log.column(name);
      const auto& b = rosenbrock2.log.column(name);
      const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
      double worst = 0;
      for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
      INFO(name << ": range " << *hi - *lo << ", largest difference " << worst);
      CHECK(worst <= 0.01 * std::max(*hi - *lo, 1e-6));  // within 1 % of the signal's range
    }
  }
}

TEST_CASE(
    "rosenbrock2 at 0.5 ms agrees with CVODE on both thesis controllers with continuous beliefs",
    "[thesis][solver]") {
  // Measured: 0.19 % (nonhierarchical), 6.7 % (hierarchical). The hierarchical
  // one's worst signals are the top layer's beliefs in the 10 ms after the
  // command step (top.mu_x[3], a small higher-order belief; order 0 of the
  // beliefs: 1.8 %): a transient with eigenvalues up to 650/s, h lambda = 0.33
  // at 0.5 ms, where ROS2 (gamma = 1 + 1/sqrt(2), a large error constant) is not
  // yet in its h^2 regime (see the next test). Bounds: the measured values plus
  // margin.
  struct Case {
    const char* file;
    std::vector<std::string> continuous;
    double bound;
  };
  for (const Case& c : {Case{"diagrams/nonhierarchical.yaml", {"aic.rate=~"}, 0.005},
                        Case{"diagrams/hierarchical.yaml", continuous_beliefs, 0.08}}) {
    INFO(c.file);
    const auto cvode = run_file(c.file, plus(c.continuous, {"time.solver=cvode-bdf"}));
    const auto rosenbrock2 = run_file(c.file, plus(c.continuous, rosenbrock2_at_half_ms));
    CHECK(rosenbrock2.stats.solver_restarts == 0);
    const LogDifference d = largest_difference(cvode.log, rosenbrock2.log);
    INFO(d.column << " differs by " << d.relative << " of its range");
    CHECK(d.relative <= c.bound);
  }
}

TEST_CASE(
    "rosenbrock2 converges at order 2 against CVODE on the hierarchical controller with "
    "continuous beliefs",
    "[thesis][solver][events]") {
  // Noise off, the command stepping at 0.05 s (it reaches the ODE through the
  // top layer's prior), 0.3 s simulated; CVODE at rtol 1e-10 is the reference.
  // Steps where the top layer's fast transient after the step (eigenvalues up to
  // 650/s) is resolved, h lambda <= 0.04: from 1 to 0.125 ms ROS2's error there falls
  // only by 2.5-3.3x per halving (it does so on x' = -650 x alone). The event
  // leak (h/2 of the jump integrated early, at the steps where t0 + k h rounds
  // to the switching time) gave 0.039 at the first step and an "order" of 6.
  const auto base =
      plus(continuous_beliefs, {"plant.encoder_noise=0", "plant.gyro_noise=0",
                                "plant.accel_noise=0", "cmd.time=0.05", "time.duration=0.3"});
  const auto file = "diagrams/hierarchical.yaml";
  const auto reference =
      run_file(file, plus(base, {"time.solver=cvode-bdf", "time.rtol=1e-10", "time.atol=1e-12"}));
  std::vector<double> errors;
  for (double h : {6.25e-5, 3.125e-5, 1.5625e-5}) {
    const auto rosenbrock2 =
        run_file(file, plus(base, {"time.solver=rosenbrock2", fmt::format("time.step={}", h)}));
    const LogDifference d = largest_difference(reference.log, rosenbrock2.log);
    UNSCOPED_INFO("step " << h << ": " << d.column << " differs by " << d.relative);
    errors.push_back(d.relative);
  }
  CHECK(errors.front() < 0.005);  // measured 0.0023
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    const double order = std::log2(errors[i] / errors[i + 1]);  // measured 1.89, 1.94
    CHECK(order >= 1.8);
    CHECK(order <= 2.5);
  }
}
