// The error-controlled one-step arkode solver (ARKStep, ESDIRK) against CVODE
// at rtol 1e-10 on both thesis controllers, sensor noise off, the command
// stepping at 0.05 s: the 500 Hz loop (a reset at every hit that changes the
// plant's input) and continuous beliefs (the layers integrated with the plant).
#include <catch2/catch.hpp>

#include "engine/csv_log.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;

namespace {
using test::plus;

double largest_relative_difference(const MemoryLog& reference, const MemoryLog& other) {
  return test::largest_difference(reference, other).relative;
}
}  // namespace

TEST_CASE("arkode at rtol 1e-8 matches CVODE at rtol 1e-10 on both thesis controllers",
          "[thesis][solver]") {
  const std::vector<std::string> quiet = {"plant.encoder_noise=0", "plant.gyro_noise=0",
                                          "plant.accel_noise=0",   "cmd.time=0.05",
                                          "time.duration=0.3",     "time.atol=1e-12"};
  struct Case {
    const char* file;
    std::vector<std::string> loop;  // {}: the 500 Hz discrete loop
  };
  // Measured (largest difference over the signal's range): 3.5e-7 and 8.8e-7 on
  // the 500 Hz loop, 6.1e-7 with continuous beliefs; at rtol 1e-6 7.9e-6.
  for (const Case& c :
       {Case{"diagrams/hierarchical.yaml", {}}, Case{"diagrams/nonhierarchical.yaml", {}},
        Case{"diagrams/hierarchical.yaml", {"top.rate=~", "bottom.rate=~"}}}) {
    INFO(c.file << (c.loop.empty() ? ", 500 Hz loop" : ", continuous beliefs"));
    auto base = quiet;
    base.insert(base.end(), c.loop.begin(), c.loop.end());
    const auto reference =
        test::run_file(c.file, plus(base, {"time.solver=cvode-bdf", "time.rtol=1e-10"}));
    const auto arkode = test::run_file(c.file, plus(base, {"time.solver=arkode", "time.rtol=1e-8"}));
    CHECK(arkode.stats.solver_steps > 0);
    CHECK(arkode.stats.solver_restarts > 0);  // it was reset at the hits (or the step event)
    CHECK(largest_relative_difference(reference.log, arkode.log) < 1e-5);
    // Its error follows the tolerance: 100x looser is clearly worse, still small.
    const auto loose = test::run_file(c.file, plus(base, {"time.solver=arkode", "time.rtol=1e-6"}));
    const double loose_error = largest_relative_difference(reference.log, loose.log);
    CHECK(loose_error < 1e-3);
    CHECK(loose_error > largest_relative_difference(reference.log, arkode.log));
  }
}
