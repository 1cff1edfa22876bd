// Inputs at the edges of what the engine can represent are rejected as bad
// input that names the problem, instead of silently giving a wrong run or
// escaping as some other exception (found while fuzzing and reviewing the
// loader and the simulator; each case failed before its fix).
#include <catch2/catch.hpp>
#include <filesystem>

#include "engine/errors.hpp"
#include "tests/support/sim_helpers.hpp"

using aidrive::InputError;
using Catch::Matchers::Contains;

namespace {
aidrive::LoadedDiagram load(const std::string& yaml) {
  return aidrive::load_diagram_string(yaml, aidrive::test::all_blocks(), {}, "d.yaml");
}
}  // namespace

TEST_CASE("a duration beyond the integer time base is rejected, not run as zero seconds",
          "[hardening][input]") {
  // 1e300 s at a 1 kHz zoh used to overflow the tick count (undefined behaviour)
  // and "complete" at once, reporting 1e300 simulated seconds.
  for (const char* duration : {"1.0e300", "1.0e16"}) {
    INFO(duration);
    auto d = load(std::string("time: {duration: ") + duration +
                  "}\nblocks:\n  c: {type: clock}\n  z: {type: zoh, rate: 1000}\n"
                  "wires: [c.out -> z.in]\n");
    CHECK_THROWS_WITH(aidrive::Simulator(*d.diagram, d.time),
                      Contains("time.duration") && Contains("too long for the exact time base"));
  }
  // The log rate refines the tick too: 1e7 s is fine at 1 kHz, too long with a 1e12/s tick.
  auto d = load("time: {duration: 1.0e7}\nblocks:\n  c: {type: clock}\n");
  aidrive::Simulator sim(*d.diagram, d.time);
  CHECK_NOTHROW(sim.set_log(nullptr, aidrive::LogSpec{1000, {}}));
  CHECK_THROWS_WITH(sim.set_log(nullptr, aidrive::LogSpec{999999.999999, {}}),
                    Contains("too long for the exact time base"));
}

TEST_CASE("an euler step too small for the duration is rejected", "[hardening][input]") {
  auto d = load(
      "time: {duration: 10, solver: euler, step: 1.0e-300}\n"
      "blocks:\n  u: {type: constant, value: 1}\n  x: {type: integrator}\n"
      "wires: [u.out -> x.in]\n");
  CHECK_THROWS_AS(aidrive::Simulator(*d.diagram, d.time), InputError);
  CHECK_THROWS_WITH(aidrive::Simulator(*d.diagram, d.time), Contains("time.step = 1e-300 s"));
}

TEST_CASE("an include that names a directory is bad input at its place", "[hardening][input]") {
  const std::string dir = std::filesystem::temp_directory_path().string();
  try {
    load("blocks:\n  c: {type: constant, include: " + dir + "}\n");
    FAIL("the include of a directory was accepted");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains("d.yaml:2:") && Contains("not a regular file"));
  }
}

TEST_CASE("a logged or plotted element index is checked when the diagram is loaded",
          "[hardening][input]") {
  // `aidrive check` used to accept these; only `run` rejected them.
  const std::string base = "blocks:\n  c: {type: constant, value: [1, 2]}\n";
  CHECK_NOTHROW(load(base + "log: {signals: ['c.out[1]']}\n"));
  for (const char* bad :
       {"c.out[2]", "c.out[99999999999999]", "c.out[-1]", "c.out[1x]", "c.out[]", "c.out[1"}) {
    INFO(bad);
    CHECK_THROWS_WITH(load(base + "log: {signals: ['" + bad + "']}\n"),
                      Contains("d.yaml:3:") && Contains("0 <= i < 2"));
  }
  CHECK_THROWS_WITH(load(base + "plot: [{signals: ['c.out[5]']}]\n"), Contains("0 <= i < 2"));
}
