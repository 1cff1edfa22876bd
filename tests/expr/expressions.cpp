// The expression compiler (expr/expr.hpp): values, exact Jacobians against finite
// differences at random points, precedence, parse errors with their positions
// and suggestions, and evaluation without allocation.
#include "expr/expr.hpp"

#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "tests/support/alloc_counter.hpp"

using namespace aidrive;
using namespace aidrive::expr;

namespace {

Symbols xyz() {
  return {{{"x", 3}, {"u", 2}, {"t", 1, true}}, {{"tau", 0.5}, {"g", 9.81}}};
}

std::shared_ptr<const Program> compile(const std::vector<std::string>& e,
                                       const Symbols& s = xyz()) {
  return std::make_shared<const Program>(Program::compile(e, s));
}

double value_of(const std::string& e) {
  Evaluator ev(compile({e}));
  double y = 0.0;
  ev.values(&y);
  return y;
}

// The error an expression gives: its position and message.
ParseError error_of(const std::string& e) {
  try {
    Program::compile({e}, xyz());
  } catch (const ParseError& err) {
    return err;
  }
  FAIL("no parse error for \"" << e << "\"");
  throw std::logic_error("unreachable");
}

}  // namespace

TEST_CASE("expressions give the values of the same C++ formulas", "[expr]") {
  Evaluator e(compile({"(u[0] - x[0]) / tau", "x[2] * cos(x[1])", "-x[0]^2 + max(u[1], 0)",
                       "g * sin(x[1]) - 2.5e-1 * t", "pow(x[2], 1.5) + atan2(x[1], x[0])"}));
  const double x[3] = {0.3, -1.2, 2.0}, u[2] = {1.5, -0.7}, t = 4.0;
  double* z = e.input();
  std::copy(x, x + 3, z);
  std::copy(u, u + 2, z + 3);
  z[5] = t;
  double y[5];
  e.values(y);
  CHECK(y[0] == Approx((u[0] - x[0]) / 0.5).epsilon(1e-15));
  CHECK(y[1] == Approx(x[2] * std::cos(x[1])).epsilon(1e-15));
  CHECK(y[2] == Approx(-x[0] * x[0] + 0.0).epsilon(1e-15));
  CHECK(y[3] == Approx(9.81 * std::sin(x[1]) - 0.25 * t).epsilon(1e-15));
  CHECK(y[4] == Approx(std::pow(x[2], 1.5) + std::atan2(x[1], x[0])).epsilon(1e-15));
}

TEST_CASE("operators follow the usual precedence: ^ over unary minus, right associative",
          "[expr]") {
  CHECK(value_of("-2^2") == -4.0);
  CHECK(value_of("2^3^2") == 512.0);
  CHECK(value_of("1 - 2 - 3") == -4.0);
  CHECK(value_of("8 / 2 / 2") == 2.0);
  CHECK(value_of("2 + 3 * 4") == 14.0);
  CHECK(value_of("(2 + 3) * 4") == 20.0);
  CHECK(value_of("2^-1") == 0.5);
  CHECK(value_of("--3") == 3.0);
  CHECK(value_of("min(3, -1) + abs(-2)") == 1.0);
}

TEST_CASE("Jacobians are exact: every function against central differences at random points",
          "[expr]") {
  // Domains: x in [0.2, 0.9] (asin, acos, log, sqrt, pow defined), u in [-1, 1].
  const std::vector<std::string> e = {
      "(u[0] - x[0]) / tau",        "x[2] * cos(x[1])",         "sin(x[0]) * tan(x[1])",
      "asin(x[0]) + acos(x[1]) + atan(u[0])", "exp(u[1]) * log(x[2])",
      "sqrt(x[0] + x[1]) / x[2]",   "tanh(u[0] * x[1])",        "abs(u[0]) + abs(u[1] - 2)",
      "pow(x[0], u[1]) + x[1]^3",   "atan2(u[0], x[2]) - x[0]^-0.5",
      "min(x[0], x[1]) * max(u[0], u[1])", "-x[2]^2 * t + g"};
  Evaluator ev(compile(e));
  const int n = ev.program().inputs(), m = ev.program().outputs();
  REQUIRE(n == 6);
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> in_x(0.2, 0.9), in_u(-1.0, 1.0);
  Eigen::MatrixXd J(m, n);
  Eigen::VectorXd y(m), yp(m), ym(m);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd z(n);
    z << in_x(rng), in_x(rng), in_x(rng), in_u(rng), in_u(rng), in_u(rng);
    std::copy(z.data(), z.data() + n, ev.input());
    ev.jacobian(y.data(), J.data(), m);
    for (int k = 0; k < n; ++k) {
      const double h = 1e-6;
      Eigen::VectorXd zp = z, zm = z;
      zp[k] += h;
      zm[k] -= h;
      std::copy(zp.data(), zp.data() + n, ev.input());
      ev.values(yp.data());
      std::copy(zm.data(), zm.data() + n, ev.input());
      ev.values(ym.data());
      const Eigen::VectorXd fd = (yp - ym) / (2 * h);
      for (int r = 0; r < m; ++r) {
        INFO("expression " << e[static_cast<std::size_t>(r)] << ", input " << k << ", z = "
                           << z.transpose());
        CHECK(J(r, k) == Approx(fd[r]).margin(1e-6).epsilon(1e-6));
      }
    }
    // jacobian() gives the same values as values()
    std::copy(z.data(), z.data() + n, ev.input());
    ev.values(yp.data());
    CHECK((y - yp).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("which variables an expression uses is known structurally", "[expr]") {
  const auto p = compile({"x[0] * 0 + 1", "u[1] + t", "tau"});
  CHECK(p->uses(0, 0));
  CHECK_FALSE(p->uses(0, 1));
  CHECK(p->uses(1, 1));
  CHECK(p->uses(1, 2));
  CHECK_FALSE(p->uses(2, 0));
  CHECK_FALSE(p->uses(2, 1));
}

TEST_CASE("parameters and constant subexpressions are folded out of the tape, repeated ones shared",
          "[expr]") {
  CHECK(compile({"2 * g * tau + sin(0) + 1"})->tape_size() == 0);
  CHECK(compile({"x[0] * (2 * g)"})->tape_size() == 1);
  // and a repeated subexpression is computed once
  CHECK(compile({"x[0] * cos(x[2])", "x[1] * cos(x[2])", "cos(x[2])"})->tape_size() == 3);
}

TEST_CASE("sin and cos of one operand are one instruction, with the values and Jacobians of both",
          "[expr]") {
  // cos first, a use of it before the sin, then the sin: fused at the cos (sincos).
  const std::vector<std::string> e = {"x[0] * cos(x[2] + u[0])", "x[1] - cos(x[2] + u[0])",
                                      "x[0] * sin(x[2] + u[0])", "u[1]"};
  const auto p = compile(e);
  // add, cos, mul, sub, sin, mul -> add, sincos, mul, sub, mul
  CHECK(p->tape_size() == 5);
  CHECK(compile({"cos(x[1])", "tan(x[1])", "sin(x[2])"})->tape_size() == 3);  // nothing to fuse
  Evaluator ev(p);
  const double z[6] = {0.7, -0.3, 0.4, 0.25, -1.2, 0.0};
  std::copy(z, z + 6, ev.input());
  const int ld = 6;  // a leading dimension larger than the outputs
  Eigen::MatrixXd J = Eigen::MatrixXd::Constant(ld, 6, std::nan(""));
  double y[4];
  ev.jacobian(y, J.data(), ld);
  const double a = z[2] + z[3], c = std::cos(a), s = std::sin(a);
  CHECK(y[0] == z[0] * c);
  CHECK(y[1] == z[1] - c);
  CHECK(y[2] == z[0] * s);
  CHECK(y[3] == z[4]);
  Eigen::MatrixXd expect = Eigen::MatrixXd::Zero(4, 6);  // d/d[x0 x1 x2 u0 u1 t]
  expect.row(0) << c, 0, -z[0] * s, -z[0] * s, 0, 0;
  expect.row(1) << 0, 1, s, s, 0, 0;
  expect.row(2) << s, 0, z[0] * c, z[0] * c, 0, 0;
  expect.row(3) << 0, 0, 0, 0, 1, 0;
  CHECK((J.topRows(4) - expect).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(J.bottomRows(2).array().isNaN().all());  // rows past the outputs are not written
  double v[4];
  ev.values(v);
  for (int r = 0; r < 4; ++r) CHECK(v[r] == y[r]);
}

TEST_CASE("the Jacobian's instructions fold constants, share the values' and fuse a sin with "
          "its derivative's cos",
          "[expr]") {
  const double z[6] = {0.7, -0.3, 0.4, 1.25, -1.2, 0.0};
  const auto jacobian = [&](const std::shared_ptr<const Program>& p) {
    Evaluator ev(p);
    std::copy(z, z + 6, ev.input());
    Eigen::MatrixXd J = Eigen::MatrixXd::Constant(p->outputs(), 6, std::nan(""));
    std::vector<double> y(static_cast<std::size_t>(p->outputs()));
    ev.jacobian(y.data(), J.data(), p->outputs());
    return J;
  };
  // d ((u0 - x0) / tau) is -1/tau and 1/tau: constants, no instruction
  const auto linear = compile({"(u[0] - x[0]) / tau"});
  CHECK(linear->tape_size() == 2);
  CHECK(linear->jacobian_tape_size() == 2);
  const Eigen::MatrixXd Jl = jacobian(linear);
  CHECK(Jl(0, 0) == -2.0);
  CHECK(Jl(0, 3) == 2.0);
  CHECK(Jl(0, 1) == 0.0);
  // d sin(x2) = cos(x2): the sin becomes one sincos that gives both
  const auto sine = compile({"sin(x[2])"});
  CHECK(sine->tape_size() == 1);
  CHECK(sine->jacobian_tape_size() == 1);
  CHECK(jacobian(sine)(0, 2) == Approx(std::cos(z[2])).epsilon(1e-15));
  // d (x0 cos x2)/d x0 is the cos on the tape, d (x0 sin x2)/d x2 = x0 cos x2 is output 0,
  // d (x0 cos x2)/d x2 = x0 (-sin x2) = -(x0 sin x2) the negation of output 1: 3 + 1
  const auto rotation = compile({"x[0] * cos(x[2])", "x[0] * sin(x[2])"});
  CHECK(rotation->tape_size() == 3);
  CHECK(rotation->jacobian_tape_size() == 4);
  const Eigen::MatrixXd Jr = jacobian(rotation);
  const double c = std::cos(z[2]), s = std::sin(z[2]);
  CHECK(Jr(0, 0) == Approx(c).epsilon(1e-15));
  CHECK(Jr(1, 0) == Approx(s).epsilon(1e-15));
  CHECK(Jr(0, 2) == Approx(-z[0] * s).epsilon(1e-15));
  CHECK(Jr(1, 2) == Approx(z[0] * c).epsilon(1e-15));
  for (int k : {1, 3, 4, 5}) CHECK(Jr.col(k).isZero(0.0));
}

TEST_CASE("outputs that are inputs, constants or another output's value, and constant "
          "Jacobian entries, are all written on every call",
          "[expr]") {
  const std::vector<std::string> e = {"u[1]", "3", "x[0] * x[1]", "x[0] * x[1]",
                                      "2 * x[2] - u[0]"};
  Evaluator ev(compile(e));
  for (int ld : {5, 7}) {
    for (double shift : {0.0, 0.5}) {  // a second call at another point
      const double z[6] = {0.7 + shift, -0.3, 0.4, 1.25, -1.2 - shift, 0.0};
      std::copy(z, z + 6, ev.input());
      Eigen::MatrixXd J = Eigen::MatrixXd::Constant(ld, 6, std::nan(""));
      double y[5], v[5];
      ev.values(v);
      ev.jacobian(y, J.data(), ld);
      const double expect[5] = {z[4], 3.0, z[0] * z[1], z[0] * z[1], 2 * z[2] - z[3]};
      Eigen::MatrixXd dJ = Eigen::MatrixXd::Zero(5, 6);  // d/d[x0 x1 x2 u0 u1 t]
      dJ(0, 4) = 1;
      dJ(2, 0) = dJ(3, 0) = z[1];
      dJ(2, 1) = dJ(3, 1) = z[0];
      dJ(4, 2) = 2;
      dJ(4, 3) = -1;
      for (int r = 0; r < 5; ++r) {
        CHECK(y[r] == expect[r]);
        CHECK(v[r] == expect[r]);
      }
      CHECK(J.topRows(5) == dJ);
      if (ld > 5) CHECK(J.bottomRows(ld - 5).array().isNaN().all());
    }
  }
}

TEST_CASE("the value pass's fused pairs (a op b) op c give the numbers of the two operations, "
          "for every pair of + - * /",
          "[expr]") {
  // Each expression is two arithmetic instructions, the first used only by the second
  // (a constant of its own keeps it from being shared with the others), which values()
  // runs as one superinstruction and jacobian() as two.
  const char ops[] = {'+', '-', '*', '/'};
  const auto apply = [](char op, double a, double b) {
    return op == '+' ? a + b : op == '-' ? a - b : op == '*' ? a * b : a / b;
  };
  std::vector<std::string> e;
  for (char op1 : ops)
    for (char op2 : ops)
      e.push_back(fmt::format("(x[0] {} {}) {} u[0]", op1, 2 + e.size(), op2));
  e.push_back("(x[2] - x[1]) * u[1]");  // shared with the next: used twice, not fused
  e.push_back("(x[2] - x[1]) / tau");
  Evaluator ev(compile(e));
  const double z[6] = {0.7, -0.3, 0.4, 1.25, -1.2, 0.0};
  std::copy(z, z + 6, ev.input());
  std::vector<double> v(e.size()), y(e.size());
  Eigen::MatrixXd J(e.size(), 6);
  ev.values(v.data());
  ev.jacobian(y.data(), J.data(), static_cast<int>(e.size()));
  for (int i = 0; i < 16; ++i) {
    INFO(e[static_cast<std::size_t>(i)]);
    const double expect = apply(ops[i % 4], apply(ops[i / 4], z[0], 2.0 + i), z[3]);
    CHECK(v[static_cast<std::size_t>(i)] == expect);
    CHECK(y[static_cast<std::size_t>(i)] == expect);
  }
  CHECK(v[16] == (z[2] - z[1]) * z[4]);
  CHECK(v[17] == (z[2] - z[1]) / 0.5);
  CHECK(y[17] == v[17]);
  // and the Jacobian of the pair is the chain rule through both
  CHECK(J(7, 0) == Approx(1.0 / z[3]).epsilon(1e-15));  // (x0 - 9) / u0
  CHECK(J(7, 1) == 0.0);
  CHECK(J(7, 3) == Approx(-(z[0] - 9.0) / (z[3] * z[3])).epsilon(1e-15));
  CHECK(J(17, 2) == Approx(2.0).epsilon(1e-15));
}

TEST_CASE("parse errors name the position in the expression", "[expr]") {
  struct Case {
    std::string expression;
    int position;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"x[0] +", 6, "expected a number, a name or '(', found the end"},
      {"(x[0] + 1", 9, "expected ')' to close '('"},
      {"x[0] + 1)", 8, "unmatched ')'"},
      {"x[0] 2", 5, "after a complete expression"},
      {"x[3]", 0, "'x[3]' is out of range: 'x' has 3 elements (0..2)"},
      {"x + 1", 0, "'x' is a vector of 3: write 'x[i]'"},
      {"x[i]", 2, "the index of 'x' must be a whole number"},
      {"t[0]", 1, "'t' is a scalar"},
      {"tau[1]", 3, "'tau' is a parameter (a number), not a vector"},
      {"2 * sin(x[0], 1)", 4, "'sin' takes 1 argument, got 2"},
      {"cos + 1", 0, "'cos' is a function: write cos(...)"},
      {"x[0] $ 2", 5, "after a complete expression"},
      {"# 2", 0, "unexpected '#'"},
      {"1e+", 1, "the exponent of a number needs digits"},
      {"   ", 0, "empty expression"},
      {"1 + 1e999", 4, "number out of range"},
  };
  for (const auto& c : cases) {
    INFO(c.expression);
    const ParseError e = error_of(c.expression);
    CHECK(e.position() == c.position);
    CHECK_THAT(e.message(), Catch::Contains(c.message));
    CHECK(e.item() == 0);
  }
}

TEST_CASE("deep nesting is an error, not a stack overflow", "[expr]") {
  const ParseError e = error_of(std::string(100000, '(') + "1");
  CHECK_THAT(e.message(), Catch::Contains("nests deeper than 200 levels"));
  CHECK(e.position() == 200);  // at the 201st "("
  CHECK_THAT(error_of(std::string(100000, '-') + "1").message(), Catch::Contains("nests deeper"));
  CHECK(value_of(std::string(150, '(') + "1" + std::string(150, ')')) == 1.0);
}

TEST_CASE("an unknown name or function is an error with the nearest known name", "[expr]") {
  const ParseError name = error_of("(u[0] - x[0]) / tua");
  CHECK(name.position() == 16);
  CHECK_THAT(name.message(), Catch::Contains("unknown name 'tua'; did you mean 'tau'?"));
  CHECK_THAT(name.message(), Catch::Contains("(variables: x[i], u[i], t; parameters: g, tau)"));
  const ParseError fn = error_of("x[0] * coss(x[1])");
  CHECK(fn.position() == 7);
  CHECK_THAT(fn.message(), Catch::Contains("unknown function 'coss'; did you mean 'cos'?"));
  // The item of a list of expressions is named.
  try {
    Program::compile({"x[0]", "x[1] +* 2"}, xyz());
    FAIL("no error");
  } catch (const ParseError& e) {
    CHECK(e.item() == 1);
    CHECK(e.position() == 6);
  }
}

TEST_CASE("check() accepts variables of unknown size and still finds names and syntax",
          "[expr]") {
  Symbols s = xyz();
  s.variables[0].size = -1;
  CHECK_NOTHROW(Program::check({"x[41] + u[1]"}, s));
  CHECK_THROWS_AS(Program::check({"x[0] + w[0]"}, s), ParseError);
  CHECK_THROWS_AS(Program::check({"u[2]"}, s), ParseError);
}

TEST_CASE("evaluating values and Jacobians allocates nothing", "[expr]") {
  if (!test::allocation_counting_available()) {
    test::allocation_counting_unavailable("expression evaluation");
    return;
  }
  Evaluator e(compile({"x[2] * cos(x[1]) + u[0]^2", "exp(-t / tau) * x[0]"}));
  double y[2], J[12];
  test::AllocationCounter count;
  for (int i = 0; i < 100; ++i) {
    e.input()[5] = i * 0.01;
    e.values(y);
    e.jacobian(y, J, 2);
  }
  CHECK(count.count() == 0);
}
