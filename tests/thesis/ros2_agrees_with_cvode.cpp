// The fixed-step ros2 solver as a faster stand-in for CVODE on the thesis'
// 500 Hz loop (docs/engine.md, docs/PERFORMANCE.md): both shipped controllers,
// circle on the ground, sensor noise on (same seeds), logs compared signal by signal.
#include <fmt/format.h>

#include <algorithm>
#include <catch2/catch.hpp>

#include "engine/csv_log.hpp"
#include "engine/loader.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;

namespace {
test::RunResult run_file(const std::string& file, const std::vector<std::string>& sets) {
  std::vector<Override> overrides;
  for (const auto& s : sets) overrides.push_back(parse_override(s));
  LoadedDiagram d = load_diagram_file(test::source_path(file), test::all_blocks(), overrides);
  test::RunResult r;
  Simulator sim(*d.diagram, d.time);
  sim.set_log(&r.log, d.log);
  r.stats = sim.run();
  return r;
}
}  // namespace

TEST_CASE("ros2 at 0.5 ms reproduces the CVODE logs of both thesis controllers",
          "[thesis][solver]") {
  for (const char* file : {"diagrams/hierarchical.yaml", "diagrams/nonhierarchical.yaml"}) {
    INFO(file);
    const auto cvode = run_file(file, {});
    const auto ros2 = run_file(file, {"time.solver=ros2", "time.step=0.0005"});
    CHECK(cvode.stats.solver_restarts > 2000);  // CVODE restarts at every 500 Hz hit or more
    CHECK(ros2.stats.solver_restarts == 0);
    // Where CVODE's time goes after each restart: many small steps and LU factorisations.
    CHECK(ros2.stats.solver_steps * 3 < cvode.stats.solver_steps);
    CHECK(ros2.stats.linear_setups * 4 < cvode.stats.linear_setups);
    REQUIRE(cvode.log.columns() == ros2.log.columns());
    REQUIRE(cvode.log.rows() == ros2.log.rows());
    for (const auto& name : cvode.log.columns()) {
      const auto& a = cvode.log.column(name);
      const auto& b = ros2.log.column(name);
      const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
      double worst = 0;
      for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
      INFO(name << ": range " << *hi - *lo << ", largest difference " << worst);
      CHECK(worst <= 0.01 * std::max(*hi - *lo, 1e-6));  // within 1 % of the signal's range
    }
  }
}
