// Closed-loop real-time factor of the thesis' 8 experiments (tables 3.1 / 7.1:
// non-hierarchical and hierarchical controller, pivot and circle, on the box and
// on the ground), each with the 500 Hz discrete controller loop (the thesis'
// forward Euler, tuning/loop_500hz.yaml) and with continuous beliefs integrated
// together with the plant (tuning/loop_continuous.yaml). The diagrams are the
// shipped ones (diagrams/nonhierarchical.yaml, diagrams/hierarchical.yaml) with the
// overrides of diagrams/experiments/thesis_experiments.yaml: first under the solver
// the default rule picks for them (they name none), without a log and with their
// log written as CSV; then under CVODE and rosenbrock2 for comparison, no log.
//
//   bench_closed_loop [repetitions (default 3)] [duration s (default 6, the experiments')]
//                     [jacobian: blocks (default) or difference]
//                     [extra loops: none (all, the default), or a solver's name, e.g. arkode]
//                     [overrides of that solver's loops, e.g. time.rtol=1e-5 ...]
//
// `difference` sets time.jacobian: difference (the implicit solvers difference the
// whole diagram instead of assembling the blocks' Jacobians), to measure what the
// block Jacobians change; a solver's name (`arkode`, `rosenbrock3`) adds the 500 Hz
// loop and continuous beliefs under that solver (with the overrides that follow), to
// compare it with the others in the same run.
//
// Prints a Markdown section (scripts/bench.sh assembles docs/PERFORMANCE.md):
// per case the median CPU time of this process over the repetitions (the
// figure to compare on a shared machine), the real-time factor simulated / CPU,
// the wall figure, and the solver's counters of one run.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "blocks/ai/register.hpp"
#include "blocks/generic/register.hpp"
#include "engine/csv_log.hpp"
#include "engine/loader.hpp"
#include "engine/simulator.hpp"
#include "plant/register.hpp"
#include "tests/bench/bench_clock.hpp"

namespace {

using namespace aidrive;
using bench::cpu_seconds;
using bench::median;

struct Experiment {
  std::string name, diagram;           // diagram file under diagrams/
  std::vector<std::string> layers;     // the layer blocks whose loop is switched
  std::vector<std::string> overrides;  // as in thesis_experiments.yaml
};

}  // namespace

int main(int argc, char** argv) {
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const double duration = argc > 2 ? std::atof(argv[2]) : 6.0;
  const std::string jacobian = argc > 3 ? argv[3] : "blocks";
  const std::string extra = argc > 4 && std::string(argv[4]) != "all" ? argv[4] : "";
  const std::vector<std::string> extra_sets(argv + std::min(argc, 5), argv + argc);
  const auto diagrams =
      (std::filesystem::path(__FILE__).parent_path() / "../../diagrams").lexically_normal();
  Registry registry;
  register_generic_blocks(registry);
  register_ai_blocks(registry);
  register_plant_blocks(registry);

  const std::vector<std::string> nh = {"aic"}, h = {"top", "bottom"};
  const std::string pivot = "cmd.after=[0,0,0.4]", box = "plant.on_box=true";
  const std::vector<Experiment> experiments = {
      {"nh-1 pivot, box", "nonhierarchical.yaml", nh, {pivot, box}},
      {"nh-2 circle, box", "nonhierarchical.yaml", nh, {box}},
      {"nh-3 pivot, ground", "nonhierarchical.yaml", nh, {pivot}},
      {"nh-4 circle, ground", "nonhierarchical.yaml", nh, {}},
      {"h-1 pivot, box", "hierarchical.yaml", h, {pivot, box}},
      {"h-2 circle, box", "hierarchical.yaml", h, {box}},
      {"h-3 pivot, ground", "hierarchical.yaml", h, {pivot}},
      {"h-4 circle, ground", "hierarchical.yaml", h, {}},
  };
  struct Loop {
    std::string name, include, solver;  // solver "" = the diagram's: the default rule's choice
    std::vector<std::string> sets = {};
    bool log = false;  // the diagram's log section written as CSV, as `aidrive run` does
  };
  std::vector<Loop> loops = {
      {"500 Hz discrete, default (rosenbrock3)", "tuning/loop_500hz.yaml", ""},
      {"continuous, default (rosenbrock3)", "tuning/loop_continuous.yaml", ""},
      {"500 Hz discrete, default, log as shipped", "tuning/loop_500hz.yaml", "", {}, true},
      {"continuous, default, log as shipped", "tuning/loop_continuous.yaml", "", {}, true},
      {"500 Hz discrete, CVODE", "tuning/loop_500hz.yaml", "cvode-bdf"},
      {"continuous, CVODE", "tuning/loop_continuous.yaml", "cvode-bdf"},
      {"500 Hz discrete, rosenbrock2 0.5 ms", "tuning/loop_500hz.yaml", "rosenbrock2",
       {"time.step=0.0005"}},
  };
  if (!extra.empty()) {
    std::string label = extra;
    for (const auto& o : extra_sets) label += " " + o;
    loops.push_back({"500 Hz discrete, " + label, "tuning/loop_500hz.yaml", extra, extra_sets});
    loops.push_back({"continuous, " + label, "tuning/loop_continuous.yaml", extra, extra_sets});
  }
  const auto log_dir = std::filesystem::temp_directory_path() / "aidrive_bench_closed_loop";
  std::filesystem::create_directories(log_dir);

  fmt::print("## Closed loop: the thesis' 8 experiments (bench_closed_loop)\n\n");
  fmt::print(
      "Each experiment of diagrams/experiments/thesis_experiments.yaml (the shipped diagrams with "
      "the study's overrides, sensor noise on), {} s simulated, at the diagrams' rtol 1e-6, "
      "atol 1e-8. The controller either runs its 500 Hz forward Euler loop "
      "(tuning/loop_500hz.yaml, the thesis' setting and the diagrams' default) or has continuous "
      "beliefs integrated together with the plant (tuning/loop_continuous.yaml). *default*: the "
      "diagrams as shipped, which name no solver, so the default rule picks rosenbrock3 (a "
      "discrete output drives the plant; docs/engine.md), with no log or with the diagram's log "
      "section written as CSV to a temporary file (*log as shipped*, as `aidrive run` writes "
      "it). For comparison CVODE BDF and the fixed-step rosenbrock2 at 0.5 ms (no error "
      "control), no log. Median of {} runs; RTF = simulated time / CPU time of this process "
      "(one core); wall in brackets. Solver counters of one run: restarts, steps, RHS "
      "evaluations, Jacobians (time.jacobian: {}; assembled from the blocks' own, which costs "
      "no RHS evaluation, or with difference one RHS evaluation per state, counted), LU "
      "factorisations.\n\n",
      duration, repetitions, jacobian);
  fmt::print(
      "| experiment | loop | CPU [s] | RTF CPU (wall) | restarts | steps | RHS evals | Jacobians "
      "| LU |\n");
  fmt::print("|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  double worst = 1e300, best = 0;
  std::string worst_case;
  for (const Loop& loop : loops) {
    for (const Experiment& e : experiments) {
      std::vector<Override> overrides;
      for (const auto& o : e.overrides) overrides.push_back(parse_override(o));
      for (const auto& layer : e.layers)
        overrides.push_back(parse_override(layer + ".include=" + loop.include));
      if (!loop.solver.empty()) overrides.push_back(parse_override("time.solver=" + loop.solver));
      for (const auto& o : loop.sets) overrides.push_back(parse_override(o));
      overrides.push_back(parse_override("time.jacobian=" + jacobian));
      overrides.push_back(parse_override(fmt::format("time.duration={}", duration)));
      std::vector<double> walls, cpus;
      RunStats stats;
      for (int r = 0; r < repetitions; ++r) {
        LoadedDiagram d = load_diagram_file((diagrams / e.diagram).string(), registry, overrides);
        Simulator sim(*d.diagram, d.time);
        std::unique_ptr<CsvLog> csv;
        if (loop.log) csv = std::make_unique<CsvLog>((log_dir / "log.csv").string());
        sim.set_log(csv.get(), loop.log ? d.log : LogSpec{});
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_seconds();
        stats = sim.run();
        csv.reset();  // the file closed: its last buffer written, inside the timing
        cpus.push_back(cpu_seconds() - c0);
        walls.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      const double cpu = median(cpus), wall = median(walls);
      if (loop.solver.empty()) {  // the target is the default solver's
        if (duration / cpu < worst) {
          worst = duration / cpu;
          worst_case = e.name + ", " + loop.name;
        }
        best = std::max(best, duration / cpu);
      }
      fmt::print("| {} | {} | {:.3f} | {:.0f} ({:.0f}) | {} | {} | {} | {} | {} |\n", e.name,
                 loop.name, cpu, duration / cpu, duration / wall, stats.solver_restarts,
                 stats.solver_steps, stats.rhs_evals, stats.jacobians, stats.linear_setups);
    }
  }
  std::filesystem::remove_all(log_dir);
  fmt::print(
      "\nDefault solver, both loops, with and without the log: slowest {}, {:.0f}x real time on "
      "one core; fastest {:.0f}x (target: every experiment at least 200x).\n\n",
      worst_case, worst, best);
  return 0;
}
