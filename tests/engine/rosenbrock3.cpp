// The error-controlled Rosenbrock-W solver rosenbrock3 (ROS34PW2) on systems
// with known solutions: its order, its error control, its landing on the stop
// times and its Jacobian reuse.
#include <fmt/format.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "engine/loader.hpp"
#include "engine/simulator.hpp"
#include "tests/support/sim_helpers.hpp"

using aidrive::test::run_yaml;

namespace {
using Exact = std::function<std::vector<double>(double)>;

// A linear damped oscillator, a nonlinear rotation (angular speed r^2 = 1.25)
// beside x' = -x^2, and a stiff Prothero-Robinson problem driven by time.
struct Problem {
  const char* name;
  const char* blocks;
  Exact exact;
};
const Problem problems[] = {
    {"linear",
     R"y(sys: {type: expression, inputs: [], dx: ["x[1]", "-4 * x[0] - 0.4 * x[1]"], x0: [1, 0.5], y: ["x[0]", "x[1]"]})y",
     [](double t) {
       // x = e^(-0.2 t) (cos(w t) + (0.5 + 0.2) / w sin(w t)), w = sqrt(3.96)
       const double w = std::sqrt(3.96), e = std::exp(-0.2 * t), c = 0.7 / w;
       const double x = e * (std::cos(w * t) + c * std::sin(w * t));
       const double v = e * ((-0.2 + c * w) * std::cos(w * t) + (-0.2 * c - w) * std::sin(w * t));
       return std::vector<double>{x, v};
     }},
    {"nonlinear",
     R"y(sys: {type: expression, inputs: [], dx: ["-x[1] * (x[0]^2 + x[1]^2)", "x[0] * (x[0]^2 + x[1]^2)", "-x[2]^2"], x0: [1, 0.5, 1], y: ["x[0]", "x[1]", "x[2]"]})y",
     [](double t) {
       const double a = 1.25 * t;
       return std::vector<double>{std::cos(a) - 0.5 * std::sin(a), std::sin(a) + 0.5 * std::cos(a),
                                  1 / (1 + t)};
     }},
    {"stiff, time-dependent",
     R"y(sys: {type: expression, inputs: [], dx: ["-1.0e4 * (x[0] - sin(t)) + cos(t)"], x0: [0], y: ["x[0]"]})y",
     [](double t) { return std::vector<double>{std::sin(t)}; }},
};

struct Outcome {
  double error;  // largest absolute error over the logged rows
  aidrive::RunStats stats;
};

// `from`: the error over the rows at t >= from only.
Outcome solve(const Problem& p, const std::string& time, double from = 0.0) {
  auto r = run_yaml(fmt::format(R"(
time: {{duration: 2.0, solver: rosenbrock3, {}}}
blocks:
  {}
log: {{rate: 10, signals: [sys.y]}}
)",
                                time, p.blocks));
  double worst = 0;
  for (std::size_t k = 0; k < r.log.rows(); ++k) {
    if (r.log.t()[k] < from) continue;
    const auto exact = p.exact(r.log.t()[k]);
    for (std::size_t i = 0; i < exact.size(); ++i)
      worst = std::max(worst, std::abs(r.log.column(fmt::format("sys.y[{}]", i))[k] - exact[i]));
  }
  return {worst, r.stats};
}
}  // namespace

TEST_CASE("rosenbrock3 converges with order 3 on a linear and a nonlinear problem",
          "[engine][solver]") {
  // Tolerances so loose that every step is max_step: the method's own order shows.
  for (const Problem& p : {problems[0], problems[1]}) {
    INFO(p.name);
    std::vector<double> e;
    for (double h : {0.02, 0.01, 0.005})
      e.push_back(solve(p, fmt::format("rtol: 1.0, atol: 1.0, max_step: {}", h)).error);
    INFO("errors " << e[0] << " " << e[1] << " " << e[2]);
    // Halving the step divides the error by 2^3 = 8 (measured 7.6-8.1); a method
    // of order 2 would give 4.
    CHECK(e[0] / e[1] == Approx(8).margin(1.5));
    CHECK(e[1] / e[2] == Approx(8).margin(1.5));
  }
}

TEST_CASE("rosenbrock3 steps over a stiff mode driven by time at 200 times its time constant",
          "[engine][solver]") {
  // x' = -1e4 (x - sin t) + cos t at h lambda = 200: L-stable at a repeated
  // step, the error stays O(h^2 / lambda) (Prothero and Robinson's order
  // reduction of one-step methods in the stiff limit: measured 2.2e-9, 5.5e-10
  // and 1.3e-10, as the method computed with the exact f_t gives). From 0.5 s:
  // while the first steps grow, the LU of an earlier step serves them (|R(-inf)|
  // up to 0.34 instead of 0, 2e-5 at 0.1 s at 20 ms).
  std::vector<double> e;
  for (double h : {0.02, 0.01, 0.005})
    e.push_back(
        solve(problems[2], fmt::format("rtol: 1.0, atol: 1.0, max_step: {}", h), 0.5).error);
  INFO("errors " << e[0] << " " << e[1] << " " << e[2]);
  CHECK(e[0] < 1e-8);
  CHECK(e[0] / e[1] == Approx(4).margin(1));
  CHECK(e[1] / e[2] == Approx(4).margin(1));
  // Under error control the whole run is within the tolerance's reach.
  const Outcome controlled = solve(problems[2], "rtol: 1.0e-6, atol: 1.0e-8");
  INFO("error-controlled: " << controlled.error << " in " << controlled.stats.solver_steps
                            << " steps");
  CHECK(controlled.error < 1e-6);
  CHECK(controlled.stats.solver_steps < 200);  // ~ the smooth solution's steps, not 1 / lambda
}

TEST_CASE("rosenbrock3's error follows its tolerance", "[engine][solver]") {
  for (const Problem& p : {problems[0], problems[1]}) {
    INFO(p.name);
    double previous = 1.0;
    long previous_steps = 0;
    for (double rtol : {1e-4, 1e-6, 1e-8}) {
      INFO("rtol " << rtol);
      const Outcome o = solve(p, fmt::format("rtol: {}, atol: {}", rtol, rtol * 1e-2));
      UNSCOPED_INFO(p.name << " rtol " << rtol << ": error " << o.error << ", steps "
                           << o.stats.solver_steps);
      CHECK(o.error < 100 * rtol);     // the global error of a 2 s run: tens of rtol
      CHECK(o.error < previous / 10);  // 100x tighter: clearly smaller
      CHECK(o.stats.solver_steps > previous_steps);
      previous = o.error;
      previous_steps = o.stats.solver_steps;
    }
  }
}

TEST_CASE("rosenbrock3 lands on every stop time exactly, with steps longer than the intervals",
          "[engine][solver]") {
  // x' = t: x = t^2 / 2, a polynomial an order-3 method integrates exactly, so
  // the only error left would be a step that ends off a logged instant (1/3 s apart).
  auto r = run_yaml(R"(
time: {duration: 2.0, solver: rosenbrock3}
blocks:
  sys: {type: expression, inputs: [], dx: ["t"], x0: [0], y: ["x[0]"]}
log: {rate: 3, signals: [sys.y]}
)");
  REQUIRE(r.log.rows() == 7);
  for (std::size_t k = 0; k < r.log.rows(); ++k) {
    const double t = r.log.t()[k];
    CHECK(r.log.column("sys.y[0]")[k] == Approx(t * t / 2).margin(1e-13));
  }
  CHECK(r.stats.solver_steps <= 20);  // the first steps grow to the interval, then one each
}

TEST_CASE("rosenbrock3 keeps its Jacobian and step across hits and counts its work",
          "[engine][solver]") {
  // x' = -x + u, u a 20 Hz hold of a sine: a reset at every hit (u changes),
  // the system linear: a Jacobian is formed at the start and after a rejected
  // step only, never because of a reset.
  auto r = run_yaml(R"(
time: {duration: 1.0, solver: rosenbrock3, rtol: 1.0e-6, atol: 1.0e-8}
blocks:
  src: {type: sine, amplitude: 1, frequency: 1}
  u:   {type: zoh, rate: 20}
  sys: {type: state_space, A: [[-1]], B: [[1]], C: [[1]], initial: [0]}
wires: [src.out -> u.in, u.out -> sys.in]
log: {rate: 20, signals: [sys.out, u.out]}
)");
  const auto& s = r.stats;
  INFO("steps " << s.solver_steps << ", restarts " << s.solver_restarts << ", jacobians "
                << s.jacobians << ", LUs " << s.linear_setups << ", rejections "
                << s.error_test_fails << ", rhs " << s.rhs_evals);
  CHECK(s.solver_restarts >= 19);
  CHECK(s.solver_steps >= 20);  // at least one per 50 ms interval
  CHECK(s.jacobians <= 1 + s.error_test_fails);
  CHECK(s.jacobians < s.solver_restarts / 2);
  CHECK(s.linear_setups < s.solver_steps);  // an LU serves several steps
  // 4 RHS per attempted step, 2 per Jacobian (f and its time difference), 1 for the first step.
  CHECK(s.rhs_evals == 4 * (s.solver_steps + s.error_test_fails) + 2 * s.jacobians + 1);
  // The exact solution: over each hold interval x relaxes to the held u.
  const auto& x = r.log.column("sys.out[0]");
  const auto& u = r.log.column("u.out[0]");
  double exact = 0, worst = 0;
  for (std::size_t k = 1; k < x.size(); ++k) {
    exact = u[k - 1] + (exact - u[k - 1]) * std::exp(-0.05);
    worst = std::max(worst, std::abs(x[k] - exact));
  }
  CHECK(worst < 1e-5);
}

TEST_CASE("rosenbrock3 honours time.max_step", "[engine][solver]") {
  const Problem& p = problems[0];
  const Outcome free = solve(p, "rtol: 1.0e-3, atol: 1.0e-5");
  const Outcome capped = solve(p, "rtol: 1.0e-3, atol: 1.0e-5, max_step: 0.001");
  CHECK(free.stats.solver_steps < 1000);
  CHECK(capped.stats.solver_steps >= 2000);  // 2 s at most 1 ms a step
}

TEST_CASE("under rosenbrock3 a restored state integrates alike whatever ran before",
          "[engine][solver]") {
  // A damped pendulum (its Jacobian moves with the angle) under a 10 Hz held
  // controller: the step size, the Jacobian and the LU belong to the trajectory
  // that formed them, so a restored snapshot starts afresh (Solver::restart).
  auto d = aidrive::load_diagram_string(R"y(
time: {duration: 1.0, solver: rosenbrock3}
blocks:
  pend: {type: expression, dx: ["x[1]", "-4 * sin(x[0]) - 0.5 * x[1] + u[0]"], x0: [1, 0], y: ["x[0]"]}
  sample: {type: zoh, rate: 10}
  control: {type: gain, k: -1}
wires: [pend.y -> sample.in, sample.out -> control.in, control.out -> pend.u]
)y",
                                        aidrive::test::all_blocks());
  aidrive::Simulator sim(*d.diagram, d.time);
  sim.begin();
  sim.advance(0.3);
  const aidrive::Snapshot s = sim.snapshot();
  sim.restore(s);
  sim.advance(0.2);
  const aidrive::Vector first = sim.state_vector();
  sim.restore(s);
  sim.advance(0.47);  // wander off: other steps, another Jacobian, then come back
  sim.restore(s);
  sim.advance(0.2);
  CHECK((sim.state_vector() - first).cwiseAbs().maxCoeff() == 0.0);
  sim.end();
}

namespace {
// x' = 100 (u - x), u = 5 + a 50 Hz hold of +-1 + a 100 Hz hold of +-0.01: every
// hit restarts the solver, every other one with a jump 100x the size (as where a
// 500 Hz controller and a 1 kHz PID both change the motors' PWM). x stays near 5,
// far from 0, so that the error weights do not change along the run.
aidrive::RunStats two_rate_run() {
  return run_yaml(R"(
time: {duration: 1.0, solver: rosenbrock3, rtol: 1.0e-6, atol: 1.0e-8}
blocks:
  big:   {type: sine, bias: 5, amplitude: 1, frequency: 25, phase: 1.5707963267948966}
  small: {type: sine, amplitude: 0.01, frequency: 50, phase: 1.5707963267948966}
  slow:  {type: zoh, rate: 50}
  fast:  {type: zoh, rate: 100}
  u:     {type: sum, signs: "++"}
  sys:   {type: state_space, A: [[-100]], B: [[100]], C: [[1]], initial: [5]}
wires: [big.out -> slow.in, small.out -> fast.in, slow.out -> u.in1, fast.out -> u.in2, u.out -> sys.in]
)")
      .stats;
}
}  // namespace

TEST_CASE("rosenbrock3 starts the intervals of hits of two rates without rejected steps",
          "[engine][solver]") {
  // The step that suited the last interval's start (a small jump's) is too long
  // after a large jump: 49 rejected steps and 50 Jacobians in 100 hits when
  // the solver started with it. The smaller of the last two intervals' start
  // steps suits both: 1 rejection.
  const aidrive::RunStats s = two_rate_run();
  INFO("steps " << s.solver_steps << ", restarts " << s.solver_restarts << ", jacobians "
                << s.jacobians << ", LUs " << s.linear_setups << ", rejections "
                << s.error_test_fails);
  CHECK(s.solver_restarts >= 99);
  CHECK(s.error_test_fails <= 5);
  CHECK(s.jacobians <= 5);
}

TEST_CASE("rosenbrock3 factors W once for steps growing up to 1.5 times its step",
          "[engine][solver]") {
  // After each hit the steps grow as the transient decays; one LU serves the
  // steps from h_f / 1.2 to 1.5 h_f (factored_for: |R(-inf)| <= 0.34 there).
  // Measured: 142 LU factorisations in 2069 steps; 214 in 2093 when it served
  // only steps within 20 % of h_f.
  const aidrive::RunStats s = two_rate_run();
  INFO("steps " << s.solver_steps << ", LUs " << s.linear_setups);
  CHECK(s.linear_setups * 12 < s.solver_steps);
}
