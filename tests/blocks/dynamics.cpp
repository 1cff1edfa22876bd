// Unit tests of the blocks with state: integrator, zoh, unit_delay, state_space.
#include <limits>

#include "blocks/generic/integrator.hpp"
#include "blocks/generic/state_space.hpp"
#include "blocks/generic/unit_delay.hpp"
#include "blocks/generic/zoh.hpp"
#include "tests/blocks/harness.hpp"
#include "tests/support/jacobian_check.hpp"

using namespace aidrive;
using namespace aidrive::test;
using Catch::Matchers::Contains;

TEST_CASE("continuous integrator: state from initial, dx = in, out = x, no feedthrough") {
  auto h = Harness::of<Integrator>(params("integrator", {{"initial", vec({1, -2})}}));
  const Block& b = h.block();
  CHECK_FALSE(b.sample_time().is_discrete());
  CHECK(b.continuous_state_size() == 2);
  CHECK(b.discrete_state_size() == 0);
  CHECK_FALSE(b.feedthrough(0, 0));
  CHECK(h.xc == v({1, -2}));

  h.u[0] = v({3, 4});
  CHECK(h.derivatives(0.0) == v({3, 4}));
  h.xc = v({5, 6});
  CHECK(h.output(0.7) == v({5, 6}));  // the state, whatever the input
}

TEST_CASE("continuous integrator broadcasts a scalar initial to the wired size") {
  auto h = Harness::of<Integrator>(params("integrator", {{"initial", num(0.5)}}), {3});
  CHECK(h.block().continuous_state_size() == 3);
  CHECK(h.xc == v({0.5, 0.5, 0.5}));
  auto zero = Harness::of<Integrator>(params("integrator"), {2});
  CHECK(zero.xc == v({0, 0}));
}

TEST_CASE("integrator rejects a wire that does not match its initial state") {
  CHECK_THAT(input_error([] {
               Harness::of<Integrator>(params("integrator", {{"initial", vec({1, 2, 3})}}), {2});
             }),
             Contains("block 'b' (integrator)") && Contains("input 'in'") && Contains("size 2") &&
                 Contains("size 3"));
}

TEST_CASE("discrete integrator outputs x_k at a hit, then steps x_k+1 = x_k + u_k / rate") {
  auto h =
      Harness::of<Integrator>(params("integrator", {{"initial", vec({1, 0})}, {"rate", num(4)}}));
  const Block& b = h.block();
  REQUIRE(b.sample_time().is_discrete());
  CHECK(b.sample_time().rate == 4.0);
  CHECK(b.continuous_state_size() == 0);
  CHECK(b.discrete_state_size() == 2);
  CHECK_FALSE(b.feedthrough(0, 0));

  h.u[0] = v({2, -1});
  CHECK(h.hit(0.0) == v({1, 0}));  // x_0: the update comes after the output
  CHECK(h.xd == v({1.5, -0.25}));  // x_1 = x_0 + 0.25 u_0
  CHECK(h.hit(0.25) == v({1.5, -0.25}));
  h.u[0] = v({-4, 0});
  CHECK(h.hit(0.5) == v({2, -0.5}));
  CHECK(h.xd == v({1, -0.5}));
}

TEST_CASE("a rate must be positive and finite") {
  for (double bad : {0.0, -10.0, std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::quiet_NaN()}) {
    CHECK_THAT(input_error([&] {
                 Integrator i(params("integrator", {{"rate", num(bad)}}));
               }),
               Contains("'rate'") && Contains("positive"));
    CHECK_THAT(input_error([&] {
                 Zoh z(params("zoh", {{"rate", num(bad)}}));
               }),
               Contains("'rate'"));
    CHECK_THAT(input_error([&] {
                 UnitDelay d(params("unit_delay", {{"rate", num(bad)}}));
               }),
               Contains("'rate'"));
  }
  CHECK_THAT(input_error([] { Zoh z(params("zoh")); }), Contains("'rate'") && Contains("missing"));
}

TEST_CASE("zoh is discrete with direct feedthrough and outputs its input at the hit") {
  auto h = Harness::of<Zoh>(params("zoh", {{"rate", num(20)}}), {2});
  const Block& b = h.block();
  REQUIRE(b.sample_time().is_discrete());
  CHECK(b.sample_time().rate == 20.0);
  CHECK(b.feedthrough(0, 0));
  CHECK(b.continuous_state_size() == 0);
  CHECK(h.out_sizes() == std::vector<int>{2});
  h.u[0] = v({3, 4});
  CHECK(h.hit(0.0) == v({3, 4}));
  h.u[0] = v({-1, 5});
  CHECK(h.hit(0.05) == v({-1, 5}));
}

TEST_CASE("unit_delay outputs initial first, then the input of the previous hit") {
  auto h =
      Harness::of<UnitDelay>(params("unit_delay", {{"rate", num(10)}, {"initial", num(-1)}}), {2});
  const Block& b = h.block();
  REQUIRE(b.sample_time().is_discrete());
  CHECK_FALSE(b.feedthrough(0, 0));
  CHECK(b.discrete_state_size() == 2);
  h.u[0] = v({1, 2});
  CHECK(h.hit(0.0) == v({-1, -1}));
  h.u[0] = v({3, 4});
  CHECK(h.hit(0.1) == v({1, 2}));
  h.u[0] = v({5, 6});
  CHECK(h.hit(0.2) == v({3, 4}));
}

TEST_CASE("unit_delay sizes itself from a vector initial") {
  auto h =
      Harness::of<UnitDelay>(params("unit_delay", {{"rate", num(1)}, {"initial", vec({7, 8, 9})}}));
  CHECK(h.in_sizes() == std::vector<int>{3});
  CHECK(h.hit(0.0) == v({7, 8, 9}));
  CHECK_THAT(input_error([] {
               Harness::of<UnitDelay>(
                   params("unit_delay", {{"rate", num(1)}, {"initial", vec({7, 8, 9})}}), {1});
             }),
             Contains("input 'in'") && Contains("size 1") && Contains("size 3"));
}

namespace {
// A damped oscillator with two inputs and an output of position and velocity.
Params oscillator(bool with_d) {
  Params p = params("state_space", {{"A", mat({{0, 1}, {-4, -0.5}})},
                                    {"B", mat({{0, 0}, {1, 2}})},
                                    {"C", mat({{1, 0}, {0, 1}, {1, 1}})},
                                    {"initial", vec({1, -1})}});
  if (with_d) p.set("D", mat({{0, 0}, {0, 0}, {0, 3}}));
  return p;
}
}  // namespace

TEST_CASE("state_space sizes from its matrices, dx = A x + B u, y = C x + D u") {
  auto h = Harness::of<StateSpace>(oscillator(true));
  CHECK(h.in_sizes() == std::vector<int>{2});
  CHECK(h.out_sizes() == std::vector<int>{3});
  CHECK(h.block().continuous_state_size() == 2);
  CHECK(h.xc == v({1, -1}));

  h.xc = v({2, 3});
  h.u[0] = v({1, -1});
  // dx = [3; -4*2 - 0.5*3 + 1 - 2] = [3; -10.5]
  CHECK(h.derivatives(0.0) == v({3, -10.5}));
  // y = [2; 3; 5] + [0; 0; -3]
  CHECK(h.output(0.0) == v({2, 3, 2}));
}

TEST_CASE("state_space has feedthrough only with a nonzero D") {
  CHECK(StateSpace(oscillator(true)).feedthrough(0, 0));
  CHECK_FALSE(StateSpace(oscillator(false)).feedthrough(0, 0));
  Params zero_d = oscillator(false);
  zero_d.set("D", mat({{0, 0}, {0, 0}, {0, 0}}));
  CHECK_FALSE(StateSpace(zero_d).feedthrough(0, 0));

  auto h = Harness::of<StateSpace>(oscillator(false));
  h.xc = v({2, 3});
  h.u[0] = v({100, 100});
  CHECK(h.output(0.0) == v({2, 3, 5}));
}

TEST_CASE("state_space defaults its initial state to zero and broadcasts a scalar") {
  Params p = oscillator(false);
  CHECK(Harness::of<StateSpace>(
            params("state_space",
                   {{"A", mat({{0, 1}, {-1, 0}})}, {"B", mat({{0}, {1}})}, {"C", vec({1, 0})}}))
            .xc == v({0, 0}));
  p.set("initial", num(2));
  CHECK(Harness::of<StateSpace>(p).xc == v({2, 2}));
}

TEST_CASE("state_space rejects inconsistent matrix shapes, naming the matrix") {
  auto error_with = [](const std::string& name, Value value) {
    Params p = oscillator(false);
    p.set(name, std::move(value));
    return input_error([&] { StateSpace s(p); });
  };
  CHECK_THAT(error_with("A", mat({{0, 1, 2}, {3, 4, 5}})), Contains("'A'") && Contains("2x3"));
  CHECK_THAT(error_with("B", mat({{1, 2, 3}})), Contains("'B'") && Contains("1x3"));
  CHECK_THAT(error_with("C", mat({{1, 0, 0}})), Contains("'C'") && Contains("1x3"));
  CHECK_THAT(error_with("D", mat({{1, 0}, {0, 1}})), Contains("'D'") && Contains("3x2"));
  CHECK_THAT(error_with("initial", vec({1, 2, 3})), Contains("'initial'") && Contains("size 2"));
}

TEST_CASE("state_space rejects a wire that does not match B") {
  CHECK_THAT(input_error([] { Harness::of<StateSpace>(oscillator(false), {3}); }),
             Contains("block 'b' (state_space)") && Contains("input 'in'") && Contains("size 3") &&
                 Contains("size 2"));
}

TEST_CASE("state_space and integrator: their Jacobians match central differences", "[jacobian]") {
  for (bool with_d : {false, true}) {
    auto h = Harness::of<StateSpace>(oscillator(with_d));
    worst_jacobian_error(h);
  }
  auto i = Harness::of<Integrator>(params("integrator", {{"initial", vec({1, 2, 3})}}));
  worst_jacobian_error(i);
}
