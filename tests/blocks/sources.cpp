// Unit tests of the source blocks: constant, clock, step, sine, samples.
#include <cmath>
#include <limits>
#include <numbers>

#include "blocks/generic/clock.hpp"
#include "blocks/generic/constant.hpp"
#include "blocks/generic/samples.hpp"
#include "blocks/generic/sine.hpp"
#include "blocks/generic/step.hpp"
#include "tests/blocks/harness.hpp"

using namespace aidrive;
using namespace aidrive::test;
using Catch::Matchers::Contains;

TEST_CASE("constant outputs its value at every time, sized by the value") {
  auto h = Harness::of<Constant>(params("constant", {{"value", vec({1.5, -2, 0.25})}}));
  REQUIRE(h.block().inputs().empty());
  REQUIRE(h.out_sizes() == std::vector<int>{3});
  CHECK(h.output(0.0) == v({1.5, -2, 0.25}));
  CHECK(h.output(123.4) == v({1.5, -2, 0.25}));

  auto scalar = Harness::of<Constant>(params("constant", {{"value", num(7)}}));
  CHECK(scalar.out_sizes() == std::vector<int>{1});
  CHECK(scalar.output(1.0)[0] == 7.0);
}

TEST_CASE("constant rejects a missing, empty or matrix value") {
  CHECK_THAT(input_error([] { Constant c(params("constant")); }), Contains("'value'"));
  CHECK_THAT(input_error([] {
               Constant c(params("constant", {{"value", Value::vector(Vector())}}));
             }),
             Contains("empty"));
  CHECK_THAT(input_error([] {
               Constant c(params("constant", {{"value", mat({{1, 2}, {3, 4}})}}));
             }),
             Contains("2x2"));
}

TEST_CASE("clock outputs the time") {
  auto h = Harness::of<Clock>(params("clock"));
  CHECK(h.out_sizes() == std::vector<int>{1});
  CHECK(h.output(0.0)[0] == 0.0);
  CHECK(h.output(2.75)[0] == 2.75);
}

TEST_CASE("step switches from before to after at its time, inclusive") {
  auto h = Harness::of<Step>(params(
      "step", {{"time", num(1.0)}, {"before", vec({0, 0, 0})}, {"after", vec({0.2, 0, 0.4})}}));
  CHECK(h.out_sizes() == std::vector<int>{3});
  CHECK(h.output(0.0) == v({0, 0, 0}));
  CHECK(h.output(std::nextafter(1.0, 0.0)) == v({0, 0, 0}));
  CHECK(h.output(1.0) == v({0.2, 0, 0.4}));
  CHECK(h.output(5.0) == v({0.2, 0, 0.4}));
}

TEST_CASE("step holds the side of its jump decided at the last major step through the stages") {
  Step s(params("step", {{"time", num(1.0)}, {"before", num(0)}, {"after", num(1)}}));
  std::vector<Vector> y{Vector::Zero(1)};
  Context stage;
  stage.t = 1.0;  // the last stage of a step that began at 0.999 and ends at the event
  stage.t_major = 0.999;
  s.output(stage, y);
  CHECK(y[0][0] == 0.0);
  stage.t = 1.0005;  // the first step after the event began there
  stage.t_major = 1.0;
  s.output(stage, y);
  CHECK(y[0][0] == 1.0);
}

TEST_CASE("step's next event is its time until it has passed") {
  Step s(params("step", {{"time", num(2.5)}}));
  CHECK(s.next_event(0.0) == 2.5);
  CHECK(s.next_event(std::nextafter(2.5, 0.0)) == 2.5);
  CHECK(std::isinf(s.next_event(2.5)));
  CHECK(std::isinf(s.next_event(3.0)));
}

TEST_CASE("step defaults to a unit step at t = 1 and broadcasts a scalar side") {
  auto unit = Harness::of<Step>(params("step"));
  CHECK(unit.output(0.999)[0] == 0.0);
  CHECK(unit.output(1.0)[0] == 1.0);
  CHECK(unit.block().next_event(0.0) == 1.0);

  auto h = Harness::of<Step>(params("step", {{"time", num(0.5)}, {"after", vec({2, 3})}}));
  CHECK(h.out_sizes() == std::vector<int>{2});
  CHECK(h.output(0.0) == v({0, 0}));
  CHECK(h.output(0.5) == v({2, 3}));
}

TEST_CASE("step rejects before/after of different sizes and a non-finite time") {
  const std::string msg = input_error([] {
    Step s(params("step", {{"before", vec({0, 0})}, {"after", vec({1, 2, 3})}}));
  });
  CHECK_THAT(msg, Contains("'b'") && Contains("after") && Contains("size 3") && Contains("size 2"));
  CHECK_THAT(input_error([] {
               Step s(params("step", {{"time", num(std::numeric_limits<double>::infinity())}}));
             }),
             Contains("'time'"));
}

TEST_CASE("sine evaluates bias + amplitude sin(2 pi f t + phase)") {
  // 1 + 2 sin(2 pi 0.5 (1/3) + pi/6) = 1 + 2 sin(pi/2) = 3
  auto h = Harness::of<Sine>(params("sine", {{"amplitude", num(2)},
                                             {"frequency", num(0.5)},
                                             {"phase", num(std::numbers::pi / 6)},
                                             {"bias", num(1)}}));
  CHECK(h.out_sizes() == std::vector<int>{1});
  CHECK(h.output(1.0 / 3.0)[0] == Approx(3.0).epsilon(1e-14));
  // half a period later the sine is at its minimum: 1 - 2
  CHECK(h.output(1.0 / 3.0 + 1.0)[0] == Approx(-1.0).epsilon(1e-14));
}

TEST_CASE("sine defaults to a unit 1 Hz sine without phase or bias") {
  auto h = Harness::of<Sine>(params("sine"));
  CHECK(h.output(0.0)[0] == Approx(0.0).margin(1e-15));
  CHECK(h.output(0.25)[0] == Approx(1.0).epsilon(1e-15));
  CHECK(h.output(0.75)[0] == Approx(-1.0).epsilon(1e-15));
}

TEST_CASE("sine broadcasts scalar parameters to the size of its vector ones") {
  auto h = Harness::of<Sine>(
      params("sine", {{"amplitude", vec({1, 2, 3})}, {"frequency", num(0.25)}, {"bias", num(10)}}));
  REQUIRE(h.out_sizes() == std::vector<int>{3});
  // t = 1: sin(2 pi 0.25) = 1 for every element
  CHECK(h.output(1.0).isApprox(v({11, 12, 13}), 1e-14));

  auto phases = Harness::of<Sine>(params("sine", {{"phase", vec({0, std::numbers::pi / 2})}}));
  REQUIRE(phases.out_sizes() == std::vector<int>{2});
  CHECK((phases.output(0.0) - v({0, 1})).norm() < 1e-15);
}

TEST_CASE("sine rejects vector parameters of different sizes") {
  const std::string msg = input_error([] {
    Sine s(params("sine", {{"amplitude", vec({1, 2})}, {"bias", vec({0, 0, 0})}}));
  });
  CHECK_THAT(msg, Contains("'bias'") && Contains("size 3") && Contains("'amplitude'"));
}

TEST_CASE("samples interpolates linearly between its samples and holds the first and last") {
  auto h = Harness::of<Samples>(params(
      "samples", {{"times", vec({0, 1, 3})}, {"values", mat({{0, 10}, {2, 20}, {-2, 0}})}}));
  CHECK(h.out_sizes() == std::vector<int>{2});
  CHECK(h.output(-1.0) == v({0, 10}));
  CHECK(h.output(0.5) == v({1, 15}));
  CHECK(h.output(1.0) == v({2, 20}));
  CHECK(h.output(2.5) == v({-1, 5}));
  CHECK(h.output(9.0) == v({-2, 0}));
  CHECK(h.block().next_event(0.5) == std::numeric_limits<double>::infinity());
  // A list of numbers is one value per sample.
  auto flat = Harness::of<Samples>(params("samples", {{"times", vec({0, 2})}, {"values", vec({4, 8})}}));
  CHECK(flat.out_sizes() == std::vector<int>{1});
  CHECK(flat.output(1.0)[0] == 6.0);
}

TEST_CASE("samples with hold: true holds the latest sample and stops the solver at each") {
  auto h = Harness::of<Samples>(params("samples", {{"times", vec({0, 1, 3})},
                                                   {"values", mat({{0}, {2}, {-2}})},
                                                   {"hold", Value::boolean(true)}}));
  CHECK(h.output(0.5)[0] == 0.0);
  CHECK(h.output(std::nextafter(1.0, 0.0))[0] == 0.0);
  CHECK(h.output(1.0)[0] == 2.0);
  CHECK(h.output(2.9)[0] == 2.0);
  CHECK(h.block().next_event(0.5) == 1.0);
  CHECK(h.block().next_event(1.0) == 3.0);
  CHECK(h.block().next_event(3.0) == std::numeric_limits<double>::infinity());
}

TEST_CASE("samples rejects times out of order and values of another length") {
  CHECK_THAT(input_error([] {
               Samples s(params("samples", {{"times", vec({0, 2, 1})}, {"values", vec({1, 2, 3})}}));
             }),
             Contains("ascending"));
  CHECK_THAT(input_error([] {
               Samples s(params("samples", {{"times", vec({0, 1, 2})}, {"values", mat({{1}, {2}})}}));
             }),
             Contains("3 rows"));
}
