// The exact integer time base: coinciding hits of different rates happen at
// the same instant and a long run does not drift.
#include <catch2/catch.hpp>

#include "engine/errors.hpp"
#include "engine/rational.hpp"
#include "tests/support/sim_helpers.hpp"

using aidrive::test::run_yaml;

TEST_CASE("zoh at 20, 70 and 500 Hz logged at 10 Hz for one simulated hour hold the log time",
          "[engine][time]") {
  auto r = run_yaml(R"(
time: {duration: 3600}
blocks:
  clk:  {type: clock}
  z20:  {type: zoh, rate: 20}
  z70:  {type: zoh, rate: 70}
  z500: {type: zoh, rate: 500}
wires: [clk.out -> z20.in, clk.out -> z70.in, clk.out -> z500.in]
log: {rate: 10, signals: [z20.out, z70.out, z500.out]}
)");
  REQUIRE(r.log.rows() == 36001);
  const auto& t = r.log.t();
  std::size_t bad = 0;
  for (const char* c : {"z20.out[0]", "z70.out[0]", "z500.out[0]"}) {
    const auto& v = r.log.column(c);
    for (std::size_t k = 0; k < t.size(); ++k) bad += v[k] != t[k];
  }
  CHECK(bad == 0);
  CHECK(t.back() == 3600.0);
  CHECK(t[12345] == 1234.5);  // no accumulated float error
  CHECK(r.stats.sample_hits == 3600L * (20 + 70 + 500) + 3);
}

TEST_CASE("a zoh between its hits holds the last sample", "[engine][time]") {
  auto r = run_yaml(R"(
time: {duration: 1}
blocks:
  clk: {type: clock}
  z:   {type: zoh, rate: 4}
wires: [clk.out -> z.in]
log: {rate: 20, signals: [z.out]}
)");
  const auto& v = r.log.column("z.out[0]");
  for (std::size_t k = 0; k < r.log.rows(); ++k)
    CHECK(v[k] == std::floor(r.log.t()[k] * 4 + 1e-9) / 4);
}

TEST_CASE("rates become exact rationals on one common tick", "[engine][time]") {
  aidrive::TimeBase tb({20, 70, 500, 0.5}, {0, 0, 0, 0.25}, {"a", "b", "c", "d"});
  CHECK(tb.ticks_per_second() == 3500);  // lcm(20, 70, 500, 1/2 Hz, 1/4 s)
  const auto& s = tb.schedules();
  CHECK(tb.seconds(s[0].period) == 0.05);
  CHECK(tb.seconds(s[3].period) == 2.0);
  CHECK(tb.seconds(s[3].offset) == 0.25);
  CHECK(s[3].next_after(0) == s[3].offset);
  CHECK(s[1].next_after(s[1].period * 3) == s[1].period * 4);
  CHECK_THROWS_AS(aidrive::TimeBase({1414.2135623730951, 1732.0508075688772}, {0, 0}, {"a", "b"}),
                  aidrive::InputError);
}
