// Closed-loop real-time factor of the thesis' 8 experiments (tables 3.1 / 7.1:
// non-hierarchical and hierarchical controller, pivot and circle, on the box and
// on the ground), each with the 500 Hz discrete controller loop (the thesis'
// forward Euler, tuning/loop_500hz.yaml) and with continuous beliefs integrated
// by CVODE together with the plant (tuning/loop_continuous.yaml). The diagrams
// are the shipped ones (diagrams/nonhierarchical.yaml, diagrams/hierarchical.yaml)
// with the overrides of diagrams/experiments/thesis_experiments.yaml, no log.
//
//   bench_closed_loop [repetitions (default 3)] [duration s (default 6, the experiments')]
//                     [jacobian: blocks (default) or difference]
//                     [loops: all (default), or a solver's name, e.g. arkode or rosenbrock3]
//                     [overrides of that solver's loops, e.g. time.rtol=1e-5 ...]
//
// `difference` sets time.jacobian: difference (the implicit solvers difference the
// whole diagram instead of assembling the blocks' Jacobians), to measure what the
// block Jacobians change; a solver's name (`arkode`, `rosenbrock3`) adds the 500 Hz
// loop and continuous beliefs under that solver at its default tolerances, to compare
// it with CVODE in the same run (the default-solver rule, docs/engine.md).
//
// Prints a Markdown section (scripts/bench.sh assembles docs/PERFORMANCE.md):
// per case the median CPU time of this process over the repetitions (the
// figure to compare on a shared machine), the real-time factor simulated / CPU,
// the wall figure, and the solver's counters of one run.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "blocks/ai/register.hpp"
#include "blocks/generic/register.hpp"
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
    std::string name, include, solver;  // solver "" = the diagram's (cvode-bdf)
    std::vector<std::string> sets = {};
  };
  std::vector<Loop> loops = {
      {"500 Hz discrete, CVODE", "tuning/loop_500hz.yaml", ""},
      {"500 Hz discrete, rosenbrock2 0.5 ms", "tuning/loop_500hz.yaml", "rosenbrock2"},
      {"continuous, CVODE", "tuning/loop_continuous.yaml", ""},
  };
  if (!extra.empty()) {
    std::string label = extra;
    for (const auto& o : extra_sets) label += " " + o;
    loops.push_back({"500 Hz discrete, " + label, "tuning/loop_500hz.yaml", extra, extra_sets});
    loops.push_back({"continuous, " + label, "tuning/loop_continuous.yaml", extra, extra_sets});
  }

  fmt::print("## Closed loop: the thesis' 8 experiments (bench_closed_loop)\n\n");
  fmt::print(
      "Each experiment of diagrams/experiments/thesis_experiments.yaml (the shipped diagrams with "
      "the study's overrides, sensor noise on), {} s simulated, no log, the plant and any "
      "continuous beliefs integrated by CVODE BDF (rtol 1e-6, atol 1e-8, the diagrams' own "
      "settings). The controller either runs its 500 Hz forward Euler loop "
      "(tuning/loop_500hz.yaml, the thesis' setting and the diagrams' default) or has continuous "
      "beliefs integrated together with the plant (tuning/loop_continuous.yaml). The 500 Hz loop "
      "also runs with the plant under `time.solver: rosenbrock2, time.step: 0.0005` (the "
      "fixed-step "
      "Rosenbrock-W method: no restarts at the hits; its logs agree with CVODE's to 0.25 % of "
      "each signal's range on these diagrams, see docs/engine.md). Median of {} "
      "runs; RTF = simulated time / CPU time of this process (one core); wall in brackets. "
      "Solver counters of one run: restarts, steps, RHS evaluations, Jacobians (time.jacobian: "
      "{}; assembled from the blocks' own, which costs no RHS evaluation, or with difference "
      "one RHS evaluation per state, counted), LU factorisations.\n\n",
      duration, repetitions, jacobian);
  fmt::print(
      "| experiment | loop | CPU [s] | RTF CPU (wall) | restarts | steps | RHS evals | Jacobians "
      "| LU |\n");
  fmt::print("|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  double worst = 1e300;
  std::string worst_case;
  for (const Loop& loop : loops) {
    for (const Experiment& e : experiments) {
      std::vector<Override> overrides;
      for (const auto& o : e.overrides) overrides.push_back(parse_override(o));
      for (const auto& layer : e.layers)
        overrides.push_back(parse_override(layer + ".include=" + loop.include));
      if (!loop.solver.empty()) {
        overrides.push_back(parse_override("time.solver=" + loop.solver));
        overrides.push_back(parse_override("time.step=0.0005"));
      }
      for (const auto& o : loop.sets) overrides.push_back(parse_override(o));
      overrides.push_back(parse_override("time.jacobian=" + jacobian));
      overrides.push_back(parse_override(fmt::format("time.duration={}", duration)));
      std::vector<double> walls, cpus;
      RunStats stats;
      for (int r = 0; r < repetitions; ++r) {
        LoadedDiagram d = load_diagram_file((diagrams / e.diagram).string(), registry, overrides);
        Simulator sim(*d.diagram, d.time);
        sim.set_log(nullptr, LogSpec{});
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_seconds();
        stats = sim.run();
        cpus.push_back(cpu_seconds() - c0);
        walls.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      const double cpu = median(cpus), wall = median(walls);
      if (duration / cpu < worst) {
        worst = duration / cpu;
        worst_case = e.name + ", " + loop.name;
      }
      fmt::print("| {} | {} | {:.3f} | {:.0f} ({:.0f}) | {} | {} | {} | {} | {} |\n", e.name,
                 loop.name, cpu, duration / cpu, duration / wall, stats.solver_restarts,
                 stats.solver_steps, stats.rhs_evals, stats.jacobians, stats.linear_setups);
    }
  }
  fmt::print("\nSlowest: {}, {:.0f}x real time on one core (target: at least 50x).\n\n", worst_case,
             worst);
  return 0;
}
