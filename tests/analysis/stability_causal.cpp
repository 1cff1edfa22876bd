// aidrive stability on the thesis' causal-state tuning (docs/results/tuning_causal.md):
// the hierarchical controller on the box, no sensor noise, the top's c and kappa_v
// varied. The 500 Hz Euler loop diverged from kappa_v = 10 with c = 1 and from 80
// with c = 0.1; continuous beliefs never did. The analysis must say so from the
// operating point at rest, before the command step at 1 s. The whole thesis diagram,
// analysed twice per case: not in the sanitized build (12-24 s each there), where
// tests/analysis/stability.cpp runs the same analysis on small diagrams.
#include <catch2/catch.hpp>

#include "analysis/stability.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;

namespace {

StabilityResult causal(double c, double kappa_v, bool continuous, double at = 0.5) {
  std::vector<Override> o{{"plant.on_box", "true"},
                          {"top.c", std::to_string(c)},
                          {"top.kappa_v", std::to_string(kappa_v)}};
  if (continuous) {
    o.push_back({"top.include", "tuning/loop_continuous.yaml"});
    o.push_back({"bottom.include", "tuning/loop_continuous.yaml"});
  }
  StabilityOptions opt;
  opt.at = at;
  return analyse_stability(aidrive::test::source_path("diagrams/hierarchical.yaml"),
                           aidrive::test::all_blocks(), o, opt);
}

}  // namespace

TEST_CASE("the 500 Hz loop with c = 1 is stable at kappa_v = 9 and unstable at 10", "[no-asan]") {
  const StabilityResult nine = causal(1, 9, false), ten = causal(1, 10, false);
  CHECK(nine.period == Approx(0.1));  // 20, 70, 500 Hz
  CHECK(nine.stable);
  CHECK_FALSE(ten.stable);
  // The noise was turned off and the command frozen at rest.
  CHECK(std::find(ten.noise_off.begin(), ten.noise_off.end(), "plant.gyro_noise") !=
        ten.noise_off.end());
  CHECK(ten.frozen_sources == std::vector<std::string>{"cmd"});
  CHECK(ten.fixed_point);
}

TEST_CASE("continuous beliefs with c = 1 are stable even at kappa_v = 1000", "[no-asan]") {
  const StabilityResult r = causal(1, 1000, true);
  CHECK(r.period == Approx(0.1));  // the sensors and generalizers still sample at 20 and 70 Hz
  CHECK(r.stable);
}

TEST_CASE("the predicted growth rate of the kappa_v = 10 loop matches a long simulated run to 20 %", "[no-asan]") {
  const std::vector<Override> o{{"plant.on_box", "true"}, {"top.c", "1"}, {"top.kappa_v", "10"}};
  const std::string path = aidrive::test::source_path("diagrams/hierarchical.yaml");
  StabilityOptions opt;
  opt.at = 0.5;
  const StabilityResult r = analyse_stability(path, aidrive::test::all_blocks(), o, opt);
  REQUIRE(r.growth_rate > 1);
  // The same operating point (noise off, the command frozen at rest), nudged and
  // simulated for 0.25 s without any linearisation: the deviation's growth.
  std::vector<Override> quiet = o;
  for (const auto& p : r.noise_off) quiet.push_back({p, "0"});
  LoadedDiagram d = load_diagram_file(path, aidrive::test::all_blocks(), quiet);
  Simulator sim(*d.diagram, d.time);
  sim.begin();
  sim.advance(0.5);
  sim.freeze_sources();
  const Vector rest = sim.state_vector();
  Vector nudged = rest;
  const auto layout = sim.state_layout();
  for (std::size_t i = 0; i < layout.size(); ++i)
    if (layout[i].name == "top.mu_v[1]") nudged[static_cast<Eigen::Index>(i)] += 1e-12;
  sim.set_state_vector(nudged);
  // The deviation of the blocks' states from rest (the held outputs, which the state
  // vector holds only for blocks that do not hit at that instant, left out).
  const auto deviation = [&] {
    const Vector x = sim.state_vector();
    const auto now = sim.state_layout();
    double sum = 0;
    for (std::size_t i = 0; i < now.size(); ++i) {
      if (now[i].kind == StateElement::Kind::held) continue;
      for (std::size_t j = 0; j < layout.size(); ++j)
        if (layout[j].name == now[i].name) {
          const double d = x[static_cast<Eigen::Index>(i)] - rest[static_cast<Eigen::Index>(j)];
          sum += d * d;
        }
    }
    return std::sqrt(sum);
  };
  sim.advance(0.1);  // the fastest mode takes over
  const double a1 = deviation();
  sim.advance(0.15);
  const double a2 = deviation();
  const double measured = std::log(a2 / a1) / 0.15;
  INFO("predicted " << r.growth_rate << " 1/s, measured " << measured << " 1/s");
  CHECK(a2 < 1e-2);  // still small: a linear regime
  CHECK(measured == Approx(r.growth_rate).epsilon(0.2));
}

// The end-to-end search, eight analyses of the 63-state loop (about 15 s here, some
// 45 s under ASan): tagged [no-asan], so the sanitizer build does not discover it
// (tests/CMakeLists.txt); the search logic itself is tested on a closed form in
// tests/analysis/stability.cpp in both builds. The brackets are chosen so that the
// bisection tries the study's values: with c = 1, 8 and 12, then 10 and 9; with
// c = 0.1, 60 and 100, then 80 and 70.
TEST_CASE("the threshold search on kappa_v lands between the stable and the diverging value, "
          "with c = 1 and with c = 0.1", "[no-asan]") {
  const std::string path = aidrive::test::source_path("diagrams/hierarchical.yaml");
  StabilityOptions opt;
  opt.at = 0.5;
  auto growth_at = [](const ThresholdResult& t, double value) {
    for (const auto& s : t.samples)
      if (s.value == value) return s.growth_rate;
    FAIL("value " << value << " not analysed");
    return 0.0;
  };
  const ThresholdResult c1 =
      find_threshold(path, aidrive::test::all_blocks(), {{"plant.on_box", "true"}, {"top.c", "1"}},
                     "top.kappa_v", 8, 12, 1, opt);
  CHECK(c1.samples.size() == 4);
  CHECK(c1.stable_at == 9);  // stable below, unstable above
  CHECK(c1.unstable_at == 10);
  CHECK(growth_at(c1, 9) <= opt.neutral_growth);
  CHECK(growth_at(c1, 10) > opt.neutral_growth);
  const ThresholdResult c01 =
      find_threshold(path, aidrive::test::all_blocks(), {{"plant.on_box", "true"}, {"top.c", "0.1"}},
                     "top.kappa_v", 60, 100, 10, opt);
  CHECK(c01.samples.size() == 4);
  CHECK(c01.stable_at == 70);
  CHECK(c01.unstable_at == 80);
  CHECK(growth_at(c01, 70) <= opt.neutral_growth);
  CHECK(growth_at(c01, 80) > opt.neutral_growth);
}
