// The Jackal examples load from their files (include paths relative to the
// example) and run; a short run keeps them from rotting.
#include <catch2/catch.hpp>

#include "engine/csv_log.hpp"
#include "engine/loader.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;
using namespace aidrive::test;

TEST_CASE("jackal examples: the PWM drive and the velocity circle load and run", "[plant]") {
  for (const char* file :
       {"examples/jackal_pwm_drive.yaml", "examples/jackal_velocity_circle.yaml"}) {
    CAPTURE(file);
    LoadedDiagram d =
        load_diagram_file(source_path(file), all_blocks(), {{"time.duration", "2.0"}});
    CHECK_FALSE(d.plot.empty());
    MemoryLog log;
    Simulator sim(*d.diagram, d.time);
    sim.set_log(&log, d.log);
    const RunStats stats = sim.run();
    CHECK(stats.completed);
    // Both drive off: after 2 s the robot has moved forward.
    CHECK(log.column("plant.truth[5]").back() > 0.1);
  }
}
