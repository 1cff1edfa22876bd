// Simulator::freeze_sources (the stability analysis' tool): a source without
// inputs or state holds the output it had at the instant it was frozen, at every
// later instant, and the blocks that sample it see that value.
#include <catch2/catch.hpp>

#include "tests/support/sim_helpers.hpp"

TEST_CASE("a frozen clock holds its value at every later instant and a sampler reads it",
          "[engine]") {
  auto d = aidrive::load_diagram_string(
      "time: {duration: 2}\nblocks:\n  c: {type: clock}\n  z: {type: zoh, rate: 10}\n"
      "wires: [c.out -> z.in]\n",
      aidrive::test::all_blocks());
  aidrive::Simulator sim(*d.diagram, d.time);
  sim.begin();
  sim.advance(0.5);
  sim.freeze_sources();
  CHECK(sim.frozen_sources() == std::vector<std::string>{"c"});
  const double held = sim.output("c.out")[0];
  CHECK(held == Approx(0.5));
  sim.advance(0.55);  // past the hits at 0.5 ... 1.0
  CHECK(sim.output("c.out")[0] == held);
  CHECK(sim.output("z.out")[0] == held);
}
