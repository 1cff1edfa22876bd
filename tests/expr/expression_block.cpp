// The `expression` block: feedthrough outputs, a continuous state (dx), exact
// feedthrough flags, its Jacobians, and errors at the diagram's line and column.
#include "blocks/generic/expression.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "engine/errors.hpp"
#include "engine/simulator.hpp"
#include "tests/support/jacobian_check.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;
using namespace aidrive::test;

namespace {

std::string error_of(const std::string& yaml, std::string* where = nullptr) {
  try {
    load_diagram_string(yaml, all_blocks());
  } catch (const InputError& e) {
    if (where) *where = e.where();
    return e.message();
  }
  return "no error";
}

}  // namespace

TEST_CASE("an expression block computes its outputs from its inputs, time and params",
          "[expr][block]") {
  const RunResult r = run_yaml(R"(
params: {k: 3}
time: {duration: 1}
blocks:
  a: {type: constant, value: [2, -1]}
  b: {type: constant, value: 0.5}
  e: {type: expression, inputs: [u, w], y: ["k * u[0] + w[0]", "u[1]^2 * t", 7]}
wires: [a.out -> e.u, b.out -> e.w]
log: {rate: 10, signals: [e.y]}
)");
  CHECK(r.log.column("e.y[0]").back() == Approx(6.5));
  CHECK(r.log.column("e.y[1]").back() == Approx(1.0));
  CHECK(r.log.column("e.y[2]").back() == 7.0);
}

TEST_CASE("an expression block with dx integrates its state: the closed form of x' = -a x + u",
          "[expr][block]") {
  const RunResult r = run_yaml(R"(
params: {a: 2}
time: {duration: 2, rtol: 1.0e-9, atol: 1.0e-11}
blocks:
  u: {type: constant, value: 4}
  p: {type: expression, dx: ["-a * x[0] + u[0]", "x[0]"], x0: [1, 0], y: ["x[0]", "x[1]"]}
wires: [u.out -> p.u]
log: {rate: 10, signals: [p.y]}
)");
  // x0 = 2 - e^{-2t}, x1 = 2t + (e^{-2t} - 1)/2
  const double t = 2.0, x0 = 2 - std::exp(-2 * t), x1 = 2 * t + (std::exp(-2 * t) - 1) / 2;
  CHECK(r.log.column("p.y[0]").back() == Approx(x0).epsilon(1e-7));
  CHECK(r.log.column("p.y[1]").back() == Approx(x1).epsilon(1e-7));
}

TEST_CASE("an expression block's output depends at once only on the inputs its y uses",
          "[expr][block]") {
  Params p("e", "expression");
  p.set("inputs", Value::strings({"u", "w"}));
  p.set("dx", Value::strings({"w[0] - x[0]"}));
  p.set("y", Value::strings({"x[0] + 2 * u[1]"}));
  Expression e(p);
  CHECK(e.feedthrough(0, 0));
  CHECK_FALSE(e.feedthrough(0, 1));
  // A loop through w (y does not use it) is therefore not algebraic.
  CHECK_NOTHROW(load_diagram_string(R"(
blocks:
  c: {type: constant, value: [1, 1]}
  e: {type: expression, inputs: [u, w], dx: ["w[0] - x[0]"], y: ["x[0] + 2 * u[1]"]}
wires: [c.out -> e.u, e.y -> e.w]
)",
                                    all_blocks()));
}

TEST_CASE("an expression block's Jacobians are those of its expressions", "[expr][block]") {
  Params p("e", "expression");
  p.set("dx", Value::strings({"x[1]", "-sin(x[0]) + u[0] * x[1]"}));
  p.set("y", Value::strings({"x[0] * u[0]"}));
  Expression e(p);
  e.configure({1}, {1});
  const Vector u = (Vector(1) << 0.3).finished(), x = (Vector(2) << 0.7, -0.2).finished();
  const Vector* inputs[] = {&u};
  Context c;
  c.t = 0.0;
  c.inputs = inputs;
  new (&c.xc) ConstVecMap(x.data(), 2);
  REQUIRE(e.has_jacobian());
  BlockJacobian J;
  J.resize(2, {1}, {1});
  e.jacobian(c, J);
  // dx'/dx, dx'/du
  CHECK(J.dx_dx(0, 0) == 0.0);
  CHECK(J.dx_dx(0, 1) == 1.0);
  CHECK(J.dx_dx(1, 0) == Approx(-std::cos(0.7)));
  CHECK(J.dx_dx(1, 1) == Approx(0.3));
  CHECK(J.dx_du[0](0, 0) == 0.0);
  CHECK(J.dx_du[0](1, 0) == Approx(-0.2));
  // dy/dx, dy/du
  CHECK(J.dy_dx[0](0, 0) == Approx(0.3));
  CHECK(J.dy_dx[0](0, 1) == 0.0);
  CHECK(J.dy_du[0](0, 0) == Approx(0.7));
}

TEST_CASE("a diagram with a two-input expression block in a loop has the Jacobian of its differences",
          "[expr][block][jacobian]") {
  // The block's own partials, split by input port and chained through the gain
  // by the engine, against whole-diagram difference quotients.
  const LoadedDiagram d = load_diagram_string(R"(
blocks:
  c: {type: constant, value: [0.5, -1]}
  e:
    type: expression
    inputs: [u, w]
    dx: ["w[0] - x[0] * u[1]", "sin(x[0]) * u[0] - x[1] * w[0]"]
    y: ["x[1] + u[0] * x[0] ^ 2"]
    x0: [0.3, 0.2]
  g: {type: gain, k: 2}
wires: [c.out -> e.u, e.y -> g.in, g.out -> e.w]
time: {duration: 0.5}
)",
                                              all_blocks());
  Simulator sim(*d.diagram, d.time);
  sim.run();
  const Eigen::MatrixXd assembled = sim.jacobian();
  const Eigen::MatrixXd difference = sim.jacobian(true);
  REQUIRE(assembled.rows() == 2);
  REQUIRE(assembled.cols() == 2);
  CHECK(worst_entry_difference(assembled, difference) < 1e-6);
}

TEST_CASE("expression errors name the file, line and column of the offending character",
          "[expr][block]") {
  std::string where;
  const std::string unknown = error_of(R"(params: {gain: 2}
blocks:
  c: {type: constant, value: 1}
  e: {type: expression, y: ["u[0] * gian", 'sin(u[0])']}
wires: [c.out -> e.u]
)",
                                       &where);
  CHECK(where == "<string>:4:37");
  CHECK_THAT(unknown, Catch::Contains("block 'e' (expression): parameter 'y', expression 0: "
                                      "unknown name 'gian'; did you mean 'gain'?"));
  // A plain (unquoted) scalar, the second of a list, an index beyond the wired size.
  error_of(R"(blocks:
  c: {type: constant, value: 1}
  e:
    type: expression
    y:
      - u[0]
      - u[0] +
wires: [c.out -> e.u]
)",
           &where);
  CHECK(where == "<string>:7:15");
  const std::string range = error_of(R"(blocks:
  c: {type: constant, value: [1, 2]}
  e:
    type: expression
    y: ["u[0] + u[2]"]
wires: [c.out -> e.u]
)",
                                     &where);
  CHECK(where == "<string>:5:17");
  CHECK_THAT(range, Catch::Contains("'u[2]' is out of range: 'u' has 2 elements"));
  // An expression given by --set is placed at that --set argument.
  try {
    load_diagram_string(R"(blocks:
  c: {type: constant, value: 1}
  e: {type: expression, y: ["u[0]"]}
wires: [c.out -> e.u]
)",
                        all_blocks(), {{"e.y", R"x(["2 * u[0]", "sinn(u[0])"])x"}});
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.where() == R"x(--set e.y=["2 * u[0]", "sinn(u[0])"])x");
    CHECK_THAT(e.message(), Catch::Contains("unknown function 'sinn'; did you mean 'sin'?"));
    CHECK_THAT(e.message(), Catch::Contains("(at character 1 of \"sinn(u[0])\")"));
  }
  CHECK_THAT(error_of(R"(blocks:
  e: {type: expression, inputs: [u, t], y: ["1"]}
)"),
             Catch::Contains("'t' is the state or the time"));
  CHECK_THAT(error_of(R"(blocks:
  e: {type: expression, y: ["1"], x0: [1]}
)"),
             Catch::Contains("x0"));
}

TEST_CASE("an expression block is listed with its documentation", "[expr][block]") {
  const auto* entry = all_blocks().find("expression");
  REQUIRE(entry);
  CHECK_THAT(entry->doc.summary, Catch::Contains("automatic differentiation"));
}
