// Integration accuracy of the engine's solvers on systems with known solutions.
#include <fmt/format.h>

#include <algorithm>

#include <catch2/catch.hpp>
#include <unsupported/Eigen/MatrixFunctions>

#include "engine/csv_log.hpp"
#include "engine/errors.hpp"
#include "engine/loader.hpp"
#include "engine/simulator.hpp"
#include "engine/solvers/solver.hpp"
#include "tests/support/jacobian_check.hpp"
#include "tests/support/sim_helpers.hpp"

using aidrive::test::run_yaml;

namespace {
const char* damped = R"(
diagram: damped
time: {duration: 5.0, solver: SOLVER, rtol: 1.0e-10, atol: 1.0e-12}
blocks:
  u:   {type: constant, value: 0}
  sys: {type: state_space, A: [[0, 1], [-4, -0.4]], B: [[0], [1]], C: [[1, 0], [0, 1]], initial: [1, 0.5]}
wires: [u.out -> sys.in]
log: {rate: 20, signals: [sys.out]}
)";

std::string with_solver(const std::string& solver) {
  std::string s = damped;
  s.replace(s.find("SOLVER"), 6, solver);
  return s;
}
}  // namespace

TEST_CASE("CVODE matches the matrix exponential of a damped 2-state system", "[engine][solver]") {
  Eigen::Matrix2d A;
  A << 0, 1, -4, -0.4;
  const Eigen::Vector2d x0(1, 0.5);
  for (const char* solver : {"cvode-bdf", "cvode-adams"}) {
    INFO(solver);
    auto r = run_yaml(with_solver(solver));
    REQUIRE(r.log.rows() == 101);
    double worst = 0;
    for (std::size_t k = 0; k < r.log.rows(); ++k) {
      const double t = r.log.t()[k];
      Eigen::Matrix2d At = A * t;
      Eigen::Vector2d exact = At.exp() * x0;
      Eigen::Vector2d got(r.log.column("sys.out[0]")[k], r.log.column("sys.out[1]")[k]);
      worst = std::max(worst, (got - exact).norm() / std::max(exact.norm(), 1e-3));
    }
    // CVODE's local error test at rtol 1e-10 keeps the global error of 5 s of this
    // oscillator at tens of rtol (observed 6e-9 BDF, 3e-9 Adams); 1e-7 = 1000 rtol, which a
    // solver that ignored its tolerance (rtol 1e-8 gives 6e-7) or lost an order exceeds.
    CHECK(worst < 1e-7);
  }
}

TEST_CASE("euler reproduces the hand-computed forward Euler recurrence exactly",
          "[engine][solver]") {
  auto r = run_yaml(R"(
time: {duration: 2.0, solver: euler, step: 0.1}
blocks:
  u:   {type: constant, value: 0.5}
  sys: {type: state_space, A: [[-1.5]], B: [[2]], C: [[1]], initial: [3]}
wires: [u.out -> sys.in]
log: {rate: 10, signals: [sys.out]}
)");
  const auto& y = r.log.column("sys.out[0]");
  REQUIRE(y.size() == 21);
  double x = 3, h = 0.1;
  for (std::size_t k = 0; k < y.size(); ++k) {
    CHECK(y[k] == x);  // bit-exact
    x = x + h * (-1.5 * x + 2 * 0.5);
  }
}

TEST_CASE("euler substeps a log interval longer than its step", "[engine][solver]") {
  auto r = run_yaml(R"(
time: {duration: 1.0, solver: euler, step: 0.025}
blocks:
  u:   {type: constant, value: 0}
  sys: {type: state_space, A: [[-2]], B: [[0]], C: [[1]], initial: [1]}
wires: [u.out -> sys.in]
log: {rate: 10, signals: [sys.out]}
)");
  // 4 Euler steps of 0.025 per logged row of 0.1 s.
  const auto& y = r.log.column("sys.out[0]");
  REQUIRE(y.size() == 11);
  CHECK(y[10] == Approx(std::pow(1 - 2 * 0.025, 40)).epsilon(1e-12));
}

TEST_CASE("a step's jump is hit exactly by the solver, not smeared over a step",
          "[engine][solver]") {
  // dx = step(t - 0.3333): x(1) = 1 - 0.3333 exactly, whatever the solver's steps.
  auto r = run_yaml(R"(
time: {duration: 1.0, solver: cvode-adams, rtol: 1.0e-10, atol: 1.0e-12}
blocks:
  s: {type: step, time: 0.3333, before: 0, after: 1}
  x: {type: integrator, initial: 0}
wires: [s.out -> x.in]
log: {rate: 10, signals: [x.out]}
)");
  CHECK(r.log.column("x.out[0]").back() == Approx(1 - 0.3333).epsilon(1e-9));
}

namespace {
// Largest error of rosenbrock2 at `step` against the matrix exponential on the damped system.
double rosenbrock2_error(double step) {
  std::string yaml = with_solver("rosenbrock2");
  yaml.replace(yaml.find("rtol"), 0, fmt::format("step: {}, ", step));
  auto r = run_yaml(yaml);
  Eigen::Matrix2d A;
  A << 0, 1, -4, -0.4;
  const Eigen::Vector2d x0(1, 0.5);
  double worst = 0;
  for (std::size_t k = 0; k < r.log.rows(); ++k) {
    Eigen::Matrix2d At = A * r.log.t()[k];
    Eigen::Vector2d exact = At.exp() * x0;
    Eigen::Vector2d got(r.log.column("sys.out[0]")[k], r.log.column("sys.out[1]")[k]);
    worst = std::max(worst, (got - exact).norm());
  }
  return worst;
}
}  // namespace

TEST_CASE("rosenbrock2 converges with order 2 on the damped 2-state system", "[engine][solver]") {
  const double e1 = rosenbrock2_error(0.01), e2 = rosenbrock2_error(0.005),
               e3 = rosenbrock2_error(0.0025);
  INFO("errors " << e1 << " " << e2 << " " << e3);
  CHECK(e1 < 1e-2);
  CHECK(e1 / e2 == Approx(4).margin(0.6));  // halving the step quarters the error
  CHECK(e2 / e3 == Approx(4).margin(0.6));
}

TEST_CASE("rosenbrock2 steps over a stiff mode that forward Euler cannot", "[engine][solver]") {
  // x' = -1e5 (x - u), u a slow sine: the stiff mode decays 100 times faster
  // than a 1 ms step; an explicit method at that step explodes.
  const char* stiff = R"(
time: {duration: 2.0, solver: SOLVER, step: 0.001}
blocks:
  u:   {type: sine, amplitude: 1, frequency: 0.5}
  sys: {type: state_space, A: [[-1.0e5]], B: [[1.0e5]], C: [[1]], initial: [0]}
wires: [u.out -> sys.in]
log: {rate: 10, signals: [sys.out, u.out]}
)";
  std::string yaml = stiff;
  yaml.replace(yaml.find("SOLVER"), 6, "rosenbrock2");
  auto r = run_yaml(yaml);
  REQUIRE(r.log.rows() == 21);
  for (std::size_t k = 1; k < r.log.rows(); ++k)  // x tracks u within the lag 1e-5 s
    CHECK(r.log.column("sys.out[0]")[k] == Approx(r.log.column("u.out[0]")[k]).margin(1e-3));
  std::string explicit_yaml = stiff;
  explicit_yaml.replace(explicit_yaml.find("SOLVER"), 6, "euler");
  CHECK_THROWS_WITH(run_yaml(explicit_yaml), Catch::Contains("diverged"));
}

TEST_CASE("every registered solver is found by its name and an unknown one lists them all",
          "[engine][solver]") {
  const auto& all = aidrive::solvers();
  REQUIRE(all.size() >= 4);
  CHECK(std::string(all.front()->name) == aidrive::SimOptions{}.solver);  // the default first
  std::string unknown;
  try {
    aidrive::find_solver("rk4");
  } catch (const aidrive::InputError& e) {
    unknown = e.what();
  }
  for (const aidrive::SolverInfo* s : all) {
    INFO(s->name);
    CHECK(&aidrive::find_solver(s->name) == s);
    CHECK_THAT(unknown, Catch::Contains(s->name));
    auto r = run_yaml(with_solver(s->name));  // each one runs the damped system
    CHECK(r.log.rows() == 101);
  }
  CHECK_THAT(unknown, Catch::StartsWith("unknown solver 'rk4'; expected cvode-bdf, "));
}

TEST_CASE("the old solver name ros2 runs rosenbrock2 and says that it is deprecated",
          "[engine][solver]") {
  std::string note;
  CHECK(std::string(aidrive::find_solver("ros2", &note).name) == "rosenbrock2");
  CHECK_THAT(note, Catch::Contains("'ros2' is deprecated") && Catch::Contains("'rosenbrock2'"));
  note.clear();
  aidrive::find_solver("rosenbrock2", &note);
  CHECK(note.empty());
  const auto loaded =
      aidrive::load_diagram_string(with_solver("ros2"), aidrive::test::all_blocks());
  CHECK(loaded.time.solver == "rosenbrock2");  // records and `aidrive check` say the new name
  const auto old_name = run_yaml(with_solver("ros2"));
  const auto new_name = run_yaml(with_solver("rosenbrock2"));
  CHECK(old_name.log.column("sys.out[0]") == new_name.log.column("sys.out[0]"));
}

TEST_CASE("only a fixed-step solver demands a positive time.step", "[engine][solver]") {
  for (const aidrive::SolverInfo* s : aidrive::solvers()) {
    INFO(s->name);
    auto loaded = aidrive::load_diagram_string(with_solver(s->name), aidrive::test::all_blocks());
    loaded.time.step = 0;
    if (s->fixed_step)
      CHECK_THROWS_WITH(aidrive::Simulator(*loaded.diagram, loaded.time),
                        Catch::Contains("time.step must be positive"));
    else
      CHECK_NOTHROW(aidrive::Simulator(*loaded.diagram, loaded.time));
  }
  CHECK(aidrive::find_solver("euler").fixed_step);
  CHECK(aidrive::find_solver("rosenbrock2").fixed_step);
  CHECK_FALSE(aidrive::find_solver("cvode-bdf").fixed_step);
}

TEST_CASE("every error-controlled solver follows a held input that jumps at a sample hit",
          "[engine][solver]") {
  // x' = -x + u, u a 20 Hz hold of a step at 0.31 s: u jumps from 0 to 1 at the
  // hit at 0.35 s, where the solver is reset; x = 1 - exp(-(t - 0.35)) after it.
  const char* held = R"(
time: {duration: 1.0, solver: SOLVER, rtol: 1.0e-10, atol: 1.0e-12}
blocks:
  cmd: {type: step, time: 0.31}
  u:   {type: zoh, rate: 20}
  sys: {type: state_space, A: [[-1]], B: [[1]], C: [[1]], initial: [0]}
wires: [cmd.out -> u.in, u.out -> sys.in]
log: {rate: 20, signals: [sys.out]}
)";
  for (const aidrive::SolverInfo* s : aidrive::solvers()) {
    if (s->fixed_step) continue;
    INFO(s->name);
    std::string yaml = held;
    yaml.replace(yaml.find("SOLVER"), 6, s->name);
    auto r = run_yaml(yaml);
    REQUIRE(r.log.rows() == 21);
    CHECK(r.stats.solver_restarts >= 1);
    double worst = 0;
    for (std::size_t k = 0; k < r.log.rows(); ++k) {
      const double t = r.log.t()[k];
      const double exact = t < 0.35 - 1e-12 ? 0.0 : 1.0 - std::exp(-(t - 0.35));
      worst = std::max(worst, std::abs(r.log.column("sys.out[0]")[k] - exact));
    }
    CHECK(worst < 1e-6);  // measured: CVODE 3e-10, arkode 1.1e-7
  }
}

namespace {
struct ThesisRun {
  aidrive::LoadedDiagram d;
  std::unique_ptr<aidrive::Simulator> sim;
  aidrive::MemoryLog log;
};

// The hierarchical thesis diagram, sensor noise off, the command stepping at 0.05 s.
std::unique_ptr<ThesisRun> run_hierarchical(const std::vector<std::string>& more) {
  std::vector<aidrive::Override> overrides;
  for (const char* s : {"plant.encoder_noise=0", "plant.gyro_noise=0", "plant.accel_noise=0",
                        "cmd.time=0.05", "time.duration=0.3"})
    overrides.push_back(aidrive::parse_override(s));
  for (const auto& s : more) overrides.push_back(aidrive::parse_override(s));
  auto r = std::make_unique<ThesisRun>();
  r->d = aidrive::load_diagram_file(aidrive::test::source_path("diagrams/hierarchical.yaml"),
                                    aidrive::test::all_blocks(), overrides);
  r->sim = std::make_unique<aidrive::Simulator>(*r->d.diagram, r->d.time);
  r->sim->set_log(&r->log, r->d.log);
  r->sim->run();
  return r;
}
}  // namespace

TEST_CASE("the assembled diagram Jacobian matches central differences of the thesis diagram",
          "[engine][solver][jacobian]") {
  // Continuous beliefs: both layers' states with the plant's (analytic blocks:
  // layers, motors, drivetrain, contact, chassis; differenced: the plant's small
  // wiring blocks); the 500 Hz loop: the plant's alone.
  for (const std::vector<std::string>& loop :
       {std::vector<std::string>{"top.rate=~", "bottom.rate=~"}, std::vector<std::string>{}}) {
    INFO((loop.empty() ? "500 Hz loop" : "continuous beliefs"));
    auto r = run_hierarchical(loop);
    const Eigen::MatrixXd assembled = r->sim->jacobian();
    const Eigen::MatrixXd difference = r->sim->jacobian(true);
    REQUIRE(assembled.rows() > 0);
    REQUIRE(assembled.rows() == difference.rows());
    CHECK(aidrive::test::worst_entry_difference(assembled, difference) < 1e-4);
  }
}

namespace {
double largest_relative_difference(const aidrive::MemoryLog& other, const aidrive::MemoryLog& reference) {
  return aidrive::test::largest_difference(reference, other).relative;
}
}  // namespace

TEST_CASE("a run with the assembled Jacobian agrees with one that differences the diagram",
          "[engine][solver][jacobian]") {
  // Continuous beliefs: every state's Jacobian is assembled (layers and plant).
  const std::vector<std::string> beliefs = {"top.rate=~", "bottom.rate=~", "time.atol=1e-12"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), beliefs.begin(), beliefs.end());
    return run_hierarchical(more);
  };
  const auto reference = with({"time.solver=cvode-bdf", "time.rtol=1e-10"});
  for (const char* solver : {"cvode-bdf", "arkode"}) {
    INFO(solver);
    const std::string s = std::string("time.solver=") + solver;
    const auto assembled = with({s, "time.rtol=1e-8"});
    const auto difference = with({s, "time.rtol=1e-8", "time.jacobian=difference"});
    CHECK(assembled->sim->stats().jacobians > 0);
    // Both within their tolerance of the same solution (measured: CVODE 3.6e-7
    // assembled, 3.5e-7 differenced; ARKODE 4.7e-6 and 6.2e-7: Newton stops at its
    // own tolerance, so another Jacobian gives other iterates within it).
    CHECK(largest_relative_difference(assembled->log, reference->log) < 1e-5);
    CHECK(largest_relative_difference(difference->log, reference->log) < 1e-5);
  }
  // rosenbrock2 at a fixed step: the same method, so nearly the same numbers.
  const auto assembled = with({"time.solver=rosenbrock2", "time.step=0.0005"});
  const auto difference =
      with({"time.solver=rosenbrock2", "time.step=0.0005", "time.jacobian=difference"});
  CHECK(largest_relative_difference(assembled->log, difference->log) < 1e-5);
}

TEST_CASE("without time.solver the default rule picks the solver and says why",
          "[engine][solver]") {
  const std::string hybrid = R"(
time: {duration: 1.0}
blocks:
  cmd: {type: step, time: 0.31}
  u:   {type: zoh, rate: 20}
  g:   {type: gain, k: 2}
  sys: {type: state_space, A: [[-1]], B: [[1]], C: [[1]]}
wires: [cmd.out -> u.in, u.out -> g.in, g.out -> sys.in]
)";
  const auto& registry = aidrive::test::all_blocks();
  // A discrete output reaches a continuous state through a continuous gain.
  auto d = aidrive::load_diagram_string(hybrid, registry);
  CHECK(aidrive::discrete_output_drives_continuous_state(*d.diagram));
  CHECK(d.time.solver == aidrive::default_solver(*d.diagram).solver->name);
  // The one-step, error-controlled Rosenbrock-W method: nothing lost at a reset
  // (docs/PERFORMANCE.md: faster than CVODE on all 8 thesis experiments).
  CHECK(d.time.solver == "rosenbrock3");
  CHECK_THAT(d.time.solver_why, Catch::Contains("a discrete output drives continuous states"));
  // The same plant driven by the continuous step alone: no discrete output reaches it.
  std::string continuous = hybrid;
  continuous.replace(continuous.find("u.out -> g.in"), 13, "cmd.out -> g.in");
  auto c = aidrive::load_diagram_string(continuous, registry);
  CHECK_FALSE(aidrive::discrete_output_drives_continuous_state(*c.diagram));
  CHECK_THAT(c.time.solver_why, Catch::Contains("no discrete output drives"));
  CHECK(c.time.solver == "cvode-bdf");  // nothing restarts it: BDF keeps its history
  // A discrete block that holds the path (a zoh after a zoh) still drives it; one
  // that only reads the state does not.
  std::string reads = continuous;
  reads.replace(reads.find("wires: ["), 8, "wires: [sys.out -> u2.in, ");
  reads.replace(reads.find("blocks:\n"), 8, "blocks:\n  u2: {type: zoh, rate: 10}\n");
  CHECK_FALSE(aidrive::discrete_output_drives_continuous_state(
      *aidrive::load_diagram_string(reads, registry).diagram));
  // Named: the diagram's own choice, whatever the rule says.
  std::string named = hybrid;
  named.replace(named.find("{duration: 1.0}"), 15, "{duration: 1.0, solver: arkode}");
  auto n = aidrive::load_diagram_string(named, registry);
  CHECK(n.time.solver == "arkode");
  CHECK(n.time.solver_why == "time.solver");
}
