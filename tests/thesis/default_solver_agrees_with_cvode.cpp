// The accuracy target of the default solver (docs/engine.md, "The default
// solver"): on all 8 thesis experiments (diagrams/experiments/
// thesis_experiments.yaml), with the 500 Hz loop and with continuous beliefs,
// the solver the default rule picks (the diagrams' own time.solver deleted) at
// the diagrams' tolerances logs within 0.5 % of each signal's range of CVODE
// at rtol 1e-10. Sensor noise off; 0.3 s with the command stepping at 0.05 s.
#include <catch2/catch.hpp>

#include "engine/csv_log.hpp"
#include "engine/loader.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;

namespace {
struct Experiment {
  const char* name;
  const char* file;
  std::vector<const char*> layers;
  std::vector<std::string> overrides;  // as in thesis_experiments.yaml
};

const std::string pivot = "cmd.after=[0,0,0.4]", box = "plant.on_box=true";
const std::vector<Experiment> experiments = {
    {"nh-1 pivot, box", "diagrams/nonhierarchical.yaml", {"aic"}, {pivot, box}},
    {"nh-2 circle, box", "diagrams/nonhierarchical.yaml", {"aic"}, {box}},
    {"nh-3 pivot, ground", "diagrams/nonhierarchical.yaml", {"aic"}, {pivot}},
    {"nh-4 circle, ground", "diagrams/nonhierarchical.yaml", {"aic"}, {}},
    {"h-1 pivot, box", "diagrams/hierarchical.yaml", {"top", "bottom"}, {pivot, box}},
    {"h-2 circle, box", "diagrams/hierarchical.yaml", {"top", "bottom"}, {box}},
    {"h-3 pivot, ground", "diagrams/hierarchical.yaml", {"top", "bottom"}, {pivot}},
    {"h-4 circle, ground", "diagrams/hierarchical.yaml", {"top", "bottom"}, {}},
};
}  // namespace

TEST_CASE("the default solver logs all 8 thesis experiments within 0.5 % of CVODE at rtol 1e-10",
          "[thesis][solver]") {
  const std::vector<std::string> quiet = {"plant.encoder_noise=0", "plant.gyro_noise=0",
                                          "plant.accel_noise=0", "cmd.time=0.05",
                                          "time.duration=0.3"};
  for (const char* loop : {"500hz", "continuous"}) {
    for (const Experiment& e : experiments) {
      INFO(e.name << ", loop " << loop);
      auto base = test::plus(e.overrides, quiet);
      for (const char* layer : e.layers)
        base.push_back(std::string(layer) + ".include=tuning/loop_" + loop + ".yaml");
      const auto by_rule = test::plus(base, {"time.solver=~"});
      std::vector<Override> sets;
      for (const auto& s : by_rule) sets.push_back(parse_override(s));
      const LoadedDiagram d =
          load_diagram_file(test::source_path(e.file), test::all_blocks(), sets);
      INFO("default solver " << d.time.solver << " (" << d.time.solver_why << ")");
      const auto reference = test::run_file(
          e.file,
          test::plus(base, {"time.solver=cvode-bdf", "time.rtol=1e-10", "time.atol=1e-12"}));
      const auto chosen = test::run_file(e.file, by_rule);
      const test::LogDifference diff = test::largest_difference(reference.log, chosen.log);
      INFO(diff.column << " differs by " << diff.relative << " of its range");
      CHECK(diff.relative <= 0.005);
    }
  }
}
