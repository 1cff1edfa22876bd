// A stability margin as a constraint of `aidrive tune` on a diagram with a neutral
// integrator: the discrete loop x_{k+1} = (1 - k h) x_k (h = 0.1 s) with a "position"
// that integrates x and feeds nothing back (multiplier 1, as the Jackal's pose and
// wheel angles). The objective (the control's peak, k) prefers a slow loop; the
// margin growth_rate_without_neutral <= -2 1/s asks ln(1 - k h) / h <= -2, so it binds
// at k* = (1 - e^-0.2) / h. The full growth rate stays 0, so the same margin on it
// can never hold.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "analysis/tune.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/sim_helpers.hpp"

#ifdef AIDRIVE_WITH_TUNE
namespace fs = std::filesystem;
using namespace aidrive;

namespace {

const char* const kLoop = R"(
diagram: integrator_loop_position
time: {duration: 1.0}
blocks:
  x: {type: integrator, rate: 10, initial: [1]}
  k: {type: gain, k: -1}
  position: {type: integrator, rate: 10, initial: [0]}
wires: [x.out -> k.in, k.out -> x.in, x.out -> position.in]
)";

// The tune of the loop's gain -k.k in [0.5, 9] against the margin on `kind`.
TuneSpec margin_spec(const std::string& dir, const std::string& kind) {
  fs::create_directories(dir);
  std::ofstream(dir + "/loop.yaml") << kLoop;
  const std::string path = dir + "/margin.yaml";
  std::ofstream(path) << fmt::format(
      R"(tune: margin
out: {out}
seed: 2
parameters:
  - {{path: k.k, min: -9, max: -0.5, start: -0.5}}
scenarios:
  - {{name: loop, diagram: {diagram}}}
metrics:
  - {{name: effort, kind: peak, signal: "k.out[0]", window: [0, 1]}}
  - {{name: growth, kind: {kind}, at: 0.3}}
objective:
  - {{metric: effort}}
constraints:
  - {{metric: growth, max: -2}}
budget: {{evaluations: 60}}
)",
      fmt::arg("out", dir + "/out"), fmt::arg("diagram", dir + "/loop.yaml"),
      fmt::arg("kind", kind));
  TuneSpec spec = load_tune(path);
  resolve_starts(spec, test::all_blocks(), {});
  return spec;
}

}  // namespace

TEST_CASE("a growth-rate margin without the neutral modes binds in a tune, while on the full "
          "growth rate it cannot hold",
          "[analysis][tune]") {
  const std::string dir = test::fresh_dir("tune_margin");
  const double h = 0.1, k_star = (1 - std::exp(-2 * h)) / h;  // ln(1 - k h) / h = -2
  const TuneResult r = run_tune(margin_spec(dir + "/reduced", "growth_rate_without_neutral"),
                                test::all_blocks(), TuneOptions{});
  CHECK(r.feasible);
  const double k = -r.best[0];
  INFO("tuned k " << k << ", the margin binds at " << k_star);
  CHECK(k >= k_star * (1 - 1e-6));  // the margin holds (within the analysis' accuracy)
  CHECK(k <= k_star * 1.02);        // and binds: the objective alone wants k = 0.5
  const Evaluation& best = r.stages[0].best_eval;
  CHECK(best.metrics.at("loop:growth") == Approx(-2).margin(0.05));

  // The validation re-runs the experiments study's runs on the tuned diagram, start and tuned.
  TuneSpec with_experiments = margin_spec(dir + "/reduced", "growth_rate_without_neutral");
  std::ofstream(dir + "/exp.yaml")
      << "study: exp\nruns:\n  - {name: slow, diagram: " << dir << "/reduced/loop.yaml}\n"
      << "  - {name: other, diagram: " << test::source_path("examples/tune/first_order.yaml")
      << "}\nmetrics:\n  - {name: effort, kind: peak, signal: \"k.out[0]\", window: [0, 1]}\n";
  with_experiments.experiments = dir + "/exp.yaml";
  const std::string report =
      write_tune_outputs(with_experiments, r, test::all_blocks(), TuneOptions{}, false);
  std::ifstream in(report);
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(md.find("| slow-start | 0.5000 |") != std::string::npos);  // the start k = 0.5
  CHECK(md.find(fmt::format("| slow-tuned | {:.4f} |", k)) != std::string::npos);
  CHECK(md.find("other-") == std::string::npos);  // another diagram's run: not re-run
  // The convergence figure's x axis: the evaluation number, labelled so by its columns table.
  std::ifstream columns(with_experiments.out_dir + "/convergence.columns.csv");
  const std::string table((std::istreambuf_iterator<char>(columns)), std::istreambuf_iterator<char>());
  CHECK(table.find("tune.evaluation[0],\"evaluations") != std::string::npos);

  const TuneResult full = run_tune(margin_spec(dir + "/full", "growth_rate"), test::all_blocks(),
                                   TuneOptions{});
  CHECK_FALSE(full.feasible);  // the position's multiplier 1: growth rate 0 whatever k
  CHECK(full.binding == "growth@loop<=-2");
}

TEST_CASE("a tune analyses stability only on the scenarios whose terms use the margin",
          "[analysis][tune]") {
  // The margin constrained on `loop` only: the runs of `again` skip the analysis.
  const std::string dir = test::fresh_dir("tune_margin_skip");
  std::ofstream(dir + "/loop.yaml") << kLoop;
  const std::string path = dir + "/skip.yaml";
  std::ofstream(path) << fmt::format(
      R"(tune: skip
out: {out}
parameters:
  - {{path: k.k, min: -9, max: -0.5, start: -5}}
scenarios:
  - {{name: loop, diagram: {diagram}}}
  - {{name: again, diagram: {diagram}}}
metrics:
  - {{name: effort, kind: peak, signal: "k.out[0]", window: [0, 1]}}
  - {{name: growth, kind: growth_rate_without_neutral, at: 0.3}}
objective:
  - {{metric: effort}}
constraints:
  - {{metric: growth, max: -2, scenarios: [loop]}}
optimiser: {{global: none, local: sbplx}}
budget: {{evaluations: 2}}
)",
      fmt::arg("out", dir + "/out"), fmt::arg("diagram", dir + "/loop.yaml"));
  TuneSpec spec = load_tune(path);
  resolve_starts(spec, test::all_blocks(), {});
  const TuneResult r = run_tune(spec, test::all_blocks(), TuneOptions{});
  const Evaluation& start = r.stages[0].best_eval;
  CHECK(start.metrics.count("loop:growth") == 1);
  CHECK(start.metrics.count("again:growth") == 0);  // not analysed
  CHECK(start.metrics.count("again:effort") == 1);  // its other metrics are
}
#endif
