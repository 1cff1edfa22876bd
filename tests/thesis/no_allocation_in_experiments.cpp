// Issue: no heap allocation in any simulation step after the build, checked with
// a counting allocator over whole thesis experiments: both shipped controllers,
// on the ground (pivot, with sensor noise), with the 500 Hz loop under CVODE,
// rosenbrock2, arkode and rosenbrock3 and with continuous beliefs under CVODE and
// rosenbrock3, each for its full 6 s.
#include <catch2/catch.hpp>

#include "engine/loader.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;

TEST_CASE("the thesis experiments allocate nothing on the heap after start-up",
          "[thesis][allocation]") {
  if (!test::allocation_counting_available())
    return test::allocation_counting_unavailable("thesis experiments");
  struct Case {
    const char* file;
    std::vector<const char*> layers;
  };
  for (const Case& c : {Case{"diagrams/hierarchical.yaml", {"top", "bottom"}},
                        Case{"diagrams/nonhierarchical.yaml", {"aic"}}}) {
    for (const char* loop : {"500hz-cvode", "500hz-rosenbrock2", "500hz-arkode",
                             "500hz-rosenbrock3", "continuous-cvode", "continuous-rosenbrock3"}) {
      INFO(c.file << ", loop " << loop);
      std::vector<Override> sets = {parse_override("cmd.after=[0,0,0.4]")};
      const bool continuous = std::string(loop).starts_with("continuous");
      const std::string include = continuous ? "continuous" : "500hz";
      for (const char* layer : c.layers)
        sets.push_back(
            parse_override(std::string(layer) + ".include=tuning/loop_" + include + ".yaml"));
      if (std::string(loop) == "500hz-rosenbrock2") {
        sets.push_back(parse_override("time.solver=rosenbrock2"));
        sets.push_back(parse_override("time.step=0.0005"));
      }
      if (std::string(loop).ends_with("-cvode"))
        sets.push_back(parse_override("time.solver=cvode-bdf"));
      if (std::string(loop) == "500hz-arkode") sets.push_back(parse_override("time.solver=arkode"));
      if (std::string(loop).ends_with("-rosenbrock3"))
        sets.push_back(parse_override("time.solver=rosenbrock3"));
      LoadedDiagram d = load_diagram_file(test::source_path(c.file), test::all_blocks(), sets);
      test::AllocationCountingSink sink;
      Simulator sim(*d.diagram, d.time);
      sim.set_log(&sink, d.log);
      const RunStats stats = sim.run();
      CHECK(stats.completed);
      CHECK(sink.rows() > 1000);
      CHECK(sink.allocations() == 0);
      if (continuous) {
        // The layers' states feed the plant's derivatives but not back (the sensors are
        // sampled): the Newton (CVODE) or W (rosenbrock3) matrix is factored as two blocks.
        CHECK(stats.linear_setups > 100);
        CHECK(stats.blocked_setups == stats.linear_setups);
      }
    }
  }
}
