// Unit tests of the math blocks: gain, sum, saturation, selector, mux.
#include "blocks/generic/gain.hpp"
#include "blocks/generic/mux.hpp"
#include "blocks/generic/saturation.hpp"
#include "blocks/generic/selector.hpp"
#include "blocks/generic/sum.hpp"
#include "tests/blocks/harness.hpp"
#include "tests/support/jacobian_check.hpp"

using namespace aidrive;
using namespace aidrive::test;
using Catch::Matchers::Contains;

TEST_CASE("gain with a scalar k takes its size from either side and scales") {
  const Params p = params("gain", {{"k", num(-2.5)}});
  auto from_in = Harness::of<Gain>(p, {3});
  CHECK(from_in.out_sizes() == std::vector<int>{3});
  from_in.u[0] = v({1, -2, 4});
  CHECK(from_in.output(0.0) == v({-2.5, 5, -10}));

  // Only the output size known (a downstream block declared it): the input follows.
  Gain g(p);
  std::vector<int> in{-1}, out{4};
  g.infer_sizes(in, out);
  CHECK(in == std::vector<int>{4});
  CHECK(g.feedthrough(0, 0));
}

TEST_CASE("gain with a list k is element-wise and sized by k") {
  auto h = Harness::of<Gain>(params("gain", {{"k", vec({1, 2, 3})}}));
  CHECK(h.in_sizes() == std::vector<int>{3});
  CHECK(h.out_sizes() == std::vector<int>{3});
  h.u[0] = v({4, 5, 6});
  CHECK(h.output(0.0) == v({4, 10, 18}));

  const std::string msg = input_error([] {
    Harness::of<Gain>(params("gain", {{"k", vec({1, 2, 3})}}), {2});
  });
  CHECK_THAT(msg, Contains("'b'") && Contains("'in'") && Contains("size 2") && Contains("size 3"));
}

TEST_CASE("gain with a matrix k computes K in, sized by K") {
  auto h = Harness::of<Gain>(params("gain", {{"k", mat({{1, 2, 3}, {0, -1, 0.5}})}}));
  CHECK(h.in_sizes() == std::vector<int>{3});
  CHECK(h.out_sizes() == std::vector<int>{2});
  h.u[0] = v({1, 1, 2});
  CHECK(h.output(0.0) == v({9, 0}));
}

TEST_CASE("gain with a matrix k names the block, the port and both sizes on a bad wire") {
  const Params p = params("gain", {{"k", mat({{1, 2, 3}, {4, 5, 6}})}});
  const std::string msg = input_error([&] { Harness::of<Gain>(p, {2}); });
  CHECK_THAT(msg, Contains("block 'b' (gain)") && Contains("input 'in'") && Contains("size 2") &&
                      Contains("2x3") && Contains("size 3"));
  // The output side too: a downstream port of size 3 for a 2-row K.
  Gain g(p);
  CHECK_THAT(input_error([&] { g.configure({3}, {3}); }),
             Contains("output 'out'") && Contains("size 3") && Contains("size 2"));
}

TEST_CASE("gain rejects a k that is not numeric") {
  CHECK_THAT(input_error([] {
               Gain g(params("gain", {{"k", Value::string("two")}}));
             }),
             Contains("'k'") && Contains("two"));
  CHECK_THAT(input_error([] { Gain g(params("gain")); }), Contains("'k'") && Contains("missing"));
}

TEST_CASE("sum adds and subtracts one input per sign") {
  auto h = Harness::of<Sum>(params("sum", {{"signs", Value::string("+-+")}}), {2, 2, 2});
  REQUIRE(h.block().inputs().size() == 3);
  CHECK(h.block().inputs()[0].name == "in1");
  CHECK(h.block().inputs()[2].name == "in3");
  h.u = {v({1, 2}), v({10, 20}), v({100, 200})};
  CHECK(h.output(0.0) == v({91, 182}));
  CHECK(h.block().feedthrough(0, 1));
}

TEST_CASE("sum defaults to two positive inputs and infers every size from one wire") {
  auto h = Harness::of<Sum>(params("sum"), {-1, 3});
  CHECK(h.in_sizes() == std::vector<int>{3, 3});
  CHECK(h.out_sizes() == std::vector<int>{3});
  h.u = {v({1, 2, 3}), v({0.5, 0.5, 0.5})};
  CHECK(h.output(0.0) == v({1.5, 2.5, 3.5}));

  // Known only from the output side.
  Sum s(params("sum"));
  std::vector<int> in{-1, -1}, out{4};
  s.infer_sizes(in, out);
  CHECK(in == std::vector<int>{4, 4});
}

TEST_CASE("sum rejects bad signs and inputs of different sizes") {
  CHECK_THAT(input_error([] {
               Sum s(params("sum", {{"signs", Value::string("+*")}}));
             }),
             Contains("'signs'") && Contains("+*"));
  CHECK_THAT(input_error([] {
               Sum s(params("sum", {{"signs", Value::string("")}}));
             }),
             Contains("'signs'"));
  const std::string msg = input_error([] { Harness::of<Sum>(params("sum"), {2, 3}); });
  CHECK_THAT(msg, Contains("block 'b' (sum)") && Contains("input 'in2'") && Contains("size 3") &&
                      Contains("size 2"));
}

TEST_CASE("saturation clamps each element, with scalar bounds broadcast to the wire") {
  auto h =
      Harness::of<Saturation>(params("saturation", {{"lower", num(-1)}, {"upper", num(2)}}), {4});
  CHECK(h.out_sizes() == std::vector<int>{4});
  h.u[0] = v({-5, -1, 0.5, 7});
  CHECK(h.output(0.0) == v({-1, -1, 0.5, 2}));
}

TEST_CASE("saturation takes per-element bounds and sizes its ports from them") {
  auto h = Harness::of<Saturation>(
      params("saturation", {{"lower", vec({0, -1, -10})}, {"upper", vec({1, 1, 10})}}));
  CHECK(h.in_sizes() == std::vector<int>{3});
  h.u[0] = v({2, -2, 3});
  CHECK(h.output(0.0) == v({1, -1, 3}));

  CHECK_THAT(input_error([] {
               Harness::of<Saturation>(
                   params("saturation", {{"lower", vec({0, 0})}, {"upper", num(1)}}), {3});
             }),
             Contains("input 'in'") && Contains("size 3") && Contains("size 2"));
}

TEST_CASE("saturation rejects lower > upper and bounds of different sizes") {
  CHECK_THAT(input_error([] {
               Saturation s(params("saturation", {{"lower", vec({0, 2})}, {"upper", num(1)}}));
             }),
             Contains("'lower'") && Contains("lower[1] = 2"));
  CHECK_THAT(
      input_error([] {
        Saturation s(params("saturation", {{"lower", vec({0, 0})}, {"upper", vec({1, 1, 1})}}));
      }),
      Contains("'upper'") && Contains("size 3"));
}

TEST_CASE("selector picks, reorders and repeats elements by 0-based index") {
  auto h = Harness::of<Selector>(params("selector", {{"indices", vec({2, 0, 2})}}), {4});
  CHECK(h.out_sizes() == std::vector<int>{3});
  h.u[0] = v({10, 11, 12, 13});
  CHECK(h.output(0.0) == v({12, 10, 12}));
}

TEST_CASE("selector rejects an index beyond the wired input size in configure") {
  Selector s(params("selector", {{"indices", vec({0, 3})}}));
  CHECK_NOTHROW(s.configure({4}, {2}));
  CHECK_THAT(input_error([&] { s.configure({3}, {2}); }),
             Contains("'b'") && Contains("'indices'") && Contains("index 3") &&
                 Contains("size 3") && Contains("test.yaml:1:1"));
}

TEST_CASE("selector rejects negative, fractional and empty index lists") {
  for (const Value& bad : {vec({0, -1}), vec({1.5}), Value::vector(Vector())})
    CHECK_THAT(input_error([&] {
                 Selector s(params("selector", {{"indices", bad}}));
               }),
               Contains("'indices'"));
}

TEST_CASE("mux concatenates inputs of the given sizes") {
  auto h = Harness::of<Mux>(params("mux", {{"sizes", vec({2, 1, 3})}}));
  CHECK(h.in_sizes() == std::vector<int>{2, 1, 3});
  CHECK(h.out_sizes() == std::vector<int>{6});
  CHECK(h.block().inputs()[1].name == "in2");
  h.u = {v({1, 2}), v({3}), v({4, 5, 6})};
  CHECK(h.output(0.0) == v({1, 2, 3, 4, 5, 6}));
}

TEST_CASE("mux rejects non-positive sizes and a wire of another size") {
  CHECK_THAT(input_error([] {
               Mux m(params("mux", {{"sizes", vec({2, 0})}}));
             }),
             Contains("'sizes'"));
  CHECK_THAT(input_error([] {
               Harness::of<Mux>(params("mux", {{"sizes", vec({2, 2})}}), {2, 3});
             }),
             Contains("input 'in2'") && Contains("size 3") && Contains("size 2"));
}

TEST_CASE("gain and sum: their Jacobians match central differences", "[jacobian]") {
  auto scalar = Harness::of<Gain>(params("gain", {{"k", num(-1.5)}}), {3});
  worst_jacobian_error(scalar);
  auto elementwise = Harness::of<Gain>(params("gain", {{"k", vec({1, 2, 3})}}));
  worst_jacobian_error(elementwise);
  auto matrix = Harness::of<Gain>(params("gain", {{"k", mat({{1, 2, 3}, {0, -1, 0.5}})}}));
  worst_jacobian_error(matrix);
  auto sum = Harness::of<Sum>(params("sum", {{"signs", Value::string("+-+")}}), {2, 2, 2});
  worst_jacobian_error(sum);
}
