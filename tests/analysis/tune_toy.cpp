// `aidrive tune` on the toy with a known optimum: one layer on a first-order motor,
// its action rate kappa_a tuned to the least IAE. The optimum is found here on a
// fine grid by direct simulation; the tuner must land within 2 % of it within its
// small budget, hold its constraints, and --resume must not simulate again.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "analysis/tune.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/sim_helpers.hpp"

#ifdef AIDRIVE_WITH_TUNE
namespace fs = std::filesystem;
using namespace aidrive;

namespace {

const double kappa_min = 1e-4, kappa_max = 1;

// The toy tune file with `constraints` (YAML lines) and a budget, its output in `dir`.
TuneSpec toy_spec(const std::string& dir, const std::string& constraints, int evaluations) {
  fs::create_directories(dir);
  const std::string path = dir + "/toy.yaml";
  std::ofstream(path) << fmt::format(
      R"(tune: toy
out: {out}
seed: 3
parameters:
  - {{path: layer.kappa_a, min: {lo}, max: {hi}, scale: log}}
scenarios:
  - {{name: step, diagram: {diagram}}}
metrics:
  - {{name: iae, kind: iae, signal: "motor.out[0]", target: "cmd.out[0]", from: 0.2}}
  - {{name: overshoot, kind: overshoot, signal: "motor.out[0]", target: "1", from: 0.2}}
objective:
  - {{metric: iae}}
{constraints}
budget: {{evaluations: {evals}}}
)",
      fmt::arg("out", dir + "/out"), fmt::arg("lo", kappa_min), fmt::arg("hi", kappa_max),
      fmt::arg("diagram", test::source_path("examples/tune/first_order.yaml")),
      fmt::arg("constraints", constraints), fmt::arg("evals", evaluations));
  TuneSpec spec = load_tune(path);
  resolve_starts(spec, test::all_blocks(), {});
  return spec;
}

std::string diagram_text() {
  std::ifstream in(test::source_path("examples/tune/first_order.yaml"));
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The metric `name` of the spec at kappa_a, simulated directly (not through the tuner).
double metric_at(const TuneSpec& spec, const std::string& name, double kappa_a) {
  static const std::string text = diagram_text();
  const auto run = test::run_yaml(text, {{"layer.kappa_a", fmt::format("{:.17g}", kappa_a)}});
  for (const auto& m : spec.metrics)
    if (m.name == name) return compute_metric(m, run.log, true).value();
  FAIL("no metric " << name);
  return 0;
}

// The least of `f` on a log grid of kappa_a: (value, kappa_a).
template <class F>
std::pair<double, double> grid_minimum(F f, int points, double lo, double hi) {
  std::pair<double, double> best{INFINITY, 0};
  for (int i = 0; i < points; ++i) {
    const double k = lo * std::pow(hi / lo, i / (points - 1.0));
    const double v = f(k);
    if (v < best.first) best = {v, k};
  }
  return best;
}

}  // namespace

TEST_CASE("tune simulates the global phase's population as one batch, and -j changes nothing",
          "[analysis][tune]") {
  const std::string dir = test::fresh_dir("tune_toy_batch");
  const TuneSpec spec = toy_spec(dir, "", 24);
  TuneOptions one;
  one.jobs = 1;
  const TuneResult r1 = run_tune(spec, test::all_blocks(), one);
  const auto rows1 = aidrive::test::journal_rows_without_wall_time(journal_path(spec));
  TuneOptions two;
  two.jobs = 2;
  const TuneResult r2 = run_tune(spec, test::all_blocks(), two);
  REQUIRE(r1.stages.size() == 1);
  const StageResult& s = r1.stages[0];
  // The start alone, CRS2's population (what the global phase's share leaves of it: 10
  // points) together, then one point at a time.
  INFO(s.simulated << " evaluations simulated in " << s.batches << " batches");
  CHECK(s.simulated == static_cast<int>(rows1.size()));
  CHECK(s.batches <= s.simulated - 9);
  CHECK(r2.best == r1.best);
  CHECK(r2.stages[0].best_so_far == s.best_so_far);
  CHECK(r2.stages[0].batches == s.batches);
  CHECK(aidrive::test::journal_rows_without_wall_time(journal_path(spec)) == rows1);
}

TEST_CASE("tune lands within 2 % of the toy's grid optimum within its budget",
          "[analysis][tune]") {
  const std::string dir = test::fresh_dir("tune_toy");
  const TuneSpec spec = toy_spec(dir, "", 24);
  // The optimum on a fine grid (log-spaced), refined around its best cell.
  auto iae = [&](double k) { return metric_at(spec, "iae", k); };
  auto coarse = grid_minimum(iae, 60, kappa_min, kappa_max);
  const double step = std::pow(kappa_max / kappa_min, 1.0 / 59);
  auto fine = grid_minimum(iae, 40, coarse.second / step, coarse.second * step);
  const double optimum = std::min(coarse.first, fine.first);
  REQUIRE(coarse.second > kappa_min * 1.5);  // an interior optimum: the test means something
  REQUIRE(coarse.second < kappa_max / 1.5);
  TuneOptions opt;
  const TuneResult r = run_tune(spec, test::all_blocks(), opt);
  REQUIRE(r.stages.size() == 1);
  CHECK(r.stages[0].evaluations <= 24);
  const double tuned = metric_at(spec, "iae", r.best[0]);
  INFO("grid optimum " << optimum << " at kappa_a " << fine.second << "; tuned " << tuned
                       << " at " << r.best[0] << " from " << r.start[0]);
  CHECK(tuned <= optimum * 1.02);
  CHECK(r.stages[0].best_eval.objective == Approx(tuned).epsilon(1e-9));
  CHECK(r.feasible);
}

TEST_CASE("tune keeps its constraints: the result's overshoot is within the bound",
          "[analysis][tune]") {
  const std::string dir = test::fresh_dir("tune_toy_constraint");
  const TuneSpec free_spec = toy_spec(dir, "", 24);
  // Without a constraint the best IAE rings: the bound below binds.
  auto iae = [&](double k) { return metric_at(free_spec, "iae", k); };
  const auto unconstrained = grid_minimum(iae, 30, kappa_min, kappa_max);
  const double free_overshoot = metric_at(free_spec, "overshoot", unconstrained.second);
  REQUIRE(free_overshoot > 2);
  const double bound = free_overshoot / 2;
  const TuneSpec spec =
      toy_spec(dir, fmt::format("constraints:\n  - {{metric: overshoot, max: {}}}", bound), 24);
  const TuneResult r = run_tune(spec, test::all_blocks(), TuneOptions{});
  CHECK(r.feasible);
  const double overshoot = metric_at(spec, "overshoot", r.best[0]);
  INFO("bound " << bound << ", unconstrained overshoot " << free_overshoot);
  CHECK(overshoot <= bound);
  CHECK(overshoot > 0.5 * bound);  // the constraint is active, not dodged by a slow loop
}

TEST_CASE("tune --resume replays the journal: no evaluation is simulated twice",
          "[analysis][tune]") {
  const std::string dir = test::fresh_dir("tune_toy_resume");
  const TuneSpec spec = toy_spec(dir, "", 12);
  const TuneResult full = run_tune(spec, test::all_blocks(), TuneOptions{});
  CHECK(full.simulated >= 8);  // a few repeat points are taken from the journal already
  // Interrupted after 5 evaluations (as Ctrl-C does: the stop flag), then resumed.
  fs::remove_all(spec.out_dir);
  std::atomic<bool> stop{false};
  int lines = 0;
  TuneOptions opt;
  opt.stop = &stop;
  opt.progress = [&](const std::string&) {
    if (++lines == 5) stop = true;
  };
  const TuneResult cut = run_tune(spec, test::all_blocks(), opt);
  CHECK(cut.interrupted);
  CHECK(cut.simulated <= 5);
  std::ifstream journal(journal_path(spec));
  int rows = -1;  // the header
  for (std::string l; std::getline(journal, l);) ++rows;
  CHECK(rows == cut.simulated);
  TuneOptions again;
  again.resume = true;
  const TuneResult resumed = run_tune(spec, test::all_blocks(), again);
  CHECK_FALSE(resumed.interrupted);
  CHECK(resumed.simulated == full.simulated - cut.simulated);
  CHECK(resumed.best == full.best);
  // A second resume simulates nothing at all.
  const TuneResult replay = run_tune(spec, test::all_blocks(), again);
  CHECK(replay.simulated == 0);
  CHECK(replay.best == full.best);
}
#endif
