// aidrive stability (analysis/stability.*): eigenvalues and Floquet multipliers
// against closed forms, and the engine's snapshot it rests on.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "analysis/stability.hpp"
#include "analysis/study.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;
using aidrive::test::all_blocks;

namespace {

StabilityResult analyse(const std::string& yaml, double at,
                        const std::vector<Override>& overrides = {}) {
  LoadedDiagram d = load_diagram_string(yaml, all_blocks(), overrides);
  StabilityOptions o;
  o.at = at;
  return analyse_stability(d, o);
}

// x' = A x with the example's oscillator: omega^2 = 4, damping 0.4.
const char* const kOscillator = R"(
diagram: oscillator
time: {duration: 1.0}
blocks:
  force: {type: step, time: 0.5, before: 0, after: 1}
  plant: {type: state_space, A: [[0, 1], [-4, -0.4]], B: [[0], [1]], C: [[1, 0]], initial: [1, 0]}
wires: [force.out -> plant.in]
)";

// x_{k+1} = x_k + h u_k with u = -k x: the multiplier 1 - k h (h = 0.1 s).
std::string integrator_loop(double k) {
  return R"(
diagram: integrator_loop
time: {duration: 1.0}
blocks:
  x: {type: integrator, rate: 10, initial: [1]}
  k: {type: gain, k: )" +
         std::to_string(-k) + R"(}
wires: [x.out -> k.in, k.out -> x.in]
)";
}

// x' = -x + u under u = -K x sampled and held at 10 Hz.
std::string zoh_loop(double K) {
  return R"(
diagram: zoh_loop
time: {duration: 1.0}
blocks:
  plant: {type: state_space, A: [[-1]], B: [[1]], C: [[1]], initial: [1]}
  sample: {type: zoh, rate: 10}
  control: {type: gain, k: )" +
         std::to_string(-K) + R"(}
wires: [plant.out -> sample.in, sample.out -> control.in, control.out -> plant.in]
)";
}

// x' = a x + u; z integrates -x at 20 Hz (discrete integrator); u = K z held at 10 Hz.
const char* const kTwoRate = R"(
diagram: two_rate
time: {duration: 1.0}
blocks:
  plant: {type: state_space, A: [[-0.5]], B: [[1]], C: [[1]], initial: [1]}
  minus: {type: gain, k: -1}
  z: {type: integrator, rate: 20, initial: 0}
  K: {type: gain, k: 2}
  hold: {type: zoh, rate: 10}
wires: [plant.out -> minus.in, minus.out -> z.in, z.out -> K.in, K.out -> hold.in, hold.out -> plant.in]
)";

}  // namespace

TEST_CASE("the eigenvalues of a damped oscillator are -0.2 +- 1.99i, named by its states") {
  const StabilityResult r = analyse(kOscillator, 1.0);
  CHECK(r.period == 0.0);
  REQUIRE(r.modes.size() == 1);  // one complex pair, listed once
  const double omega_d = std::sqrt(4 - 0.04);
  CHECK(r.modes[0].growth_rate == Approx(-0.2).epsilon(1e-6));
  CHECK(r.modes[0].frequency_hz == Approx(omega_d / (2 * std::numbers::pi)).epsilon(1e-6));
  CHECK(r.modes[0].damping_ratio == Approx(0.1).epsilon(1e-5));
  CHECK(r.stable);
  CHECK(r.frozen_sources == std::vector<std::string>{"force"});
  CHECK_FALSE(r.fixed_point);  // released from x = 1 at t = 1 s, it still swings
  REQUIRE(r.modes[0].states.size() == 2);
  CHECK((r.modes[0].states[0].name == "plant.xc[0]" || r.modes[0].states[0].name == "plant.xc[1]"));
}

TEST_CASE("a discrete integrator loop has the multiplier 1 - k h") {
  const StabilityResult stable = analyse(integrator_loop(5), 0.3);
  CHECK(stable.period == Approx(0.1));
  REQUIRE(stable.modes.size() == 1);
  CHECK(stable.modes[0].eigenvalue.real() == Approx(0.5).epsilon(1e-7));
  CHECK(stable.modes[0].growth_rate == Approx(std::log(0.5) / 0.1).epsilon(1e-6));
  CHECK(stable.stable);
  CHECK(stable.modes[0].states[0].name == "x.xd[0]");

  const StabilityResult unstable = analyse(integrator_loop(25), 0.3);  // mu = -1.5
  REQUIRE(unstable.modes.size() == 1);
  CHECK(unstable.modes[0].eigenvalue.real() == Approx(-1.5).epsilon(1e-7));
  CHECK(unstable.growth_rate == Approx(std::log(1.5) / 0.1).epsilon(1e-6));
  CHECK(unstable.modes[0].frequency_hz == Approx(5.0));  // sign flip each sample: Nyquist
  CHECK_FALSE(unstable.stable);
}

TEST_CASE("a continuous plant under a held discrete controller has the exact discretisation's multiplier") {
  const double h = 0.1, phi = std::exp(-h), gamma = 1 - std::exp(-h);
  for (double K : {5.0, 30.0}) {
    const StabilityResult r = analyse(zoh_loop(K), 0.5);
    REQUIRE(r.modes.size() == 1);
    CHECK(r.modes[0].eigenvalue.real() == Approx(phi - gamma * K).epsilon(1e-6));
    CHECK(r.stable == (std::abs(phi - gamma * K) < 1));
  }
}

TEST_CASE("a two-rate loop's multipliers are those of its period map composed by hand") {
  const StabilityResult r = analyse(kTwoRate, 0.4);
  CHECK(r.period == Approx(0.1));  // 20 and 10 Hz
  // Over 0.1 s: u = K z0 held; z steps twice at h1 = 0.05 on x(0) and x(0.05).
  const double a = -0.5, K = 2, h1 = 0.05;
  const double phi = std::exp(a * h1), gamma = (phi - 1) / a;
  Eigen::Matrix2d M;
  M << phi * phi, gamma * K * (phi + 1),  // x(0.1)
      -h1 * (1 + phi), 1 - h1 * gamma * K;  // z(0.1)
  Eigen::EigenSolver<Eigen::Matrix2d> es(M);
  std::vector<double> expected{std::abs(es.eigenvalues()[0]), std::abs(es.eigenvalues()[1])};
  std::sort(expected.begin(), expected.end());
  std::vector<double> got;
  for (const auto& m : r.modes) {
    got.push_back(std::abs(m.eigenvalue));
    if (m.eigenvalue.imag() != 0) got.push_back(std::abs(m.eigenvalue));
  }
  std::sort(got.begin(), got.end());
  REQUIRE(got.size() == 2);
  CHECK(got[0] == Approx(expected[0]).epsilon(1e-6));
  CHECK(got[1] == Approx(expected[1]).epsilon(1e-6));
  CHECK(r.modes[0].eigenvalue.imag() == Approx(std::abs(es.eigenvalues()[0].imag())).margin(1e-6));
}

namespace {

// The damped oscillator with a chain of two integrators nothing else reads: x3' = x1
// (its "position"), x4' = x3. Both have eigenvalue 0 (a Jordan block); x3 is read by
// x4, so it is left out only once x4 is.
const char* const kOscillatorWithIntegrators = R"(
diagram: oscillator_integrated
time: {duration: 1.0}
blocks:
  force: {type: step, time: 0.5, before: 0, after: 1}
  plant: {type: state_space, A: [[0, 1, 0, 0], [-4, -0.4, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0]],
          B: [[0], [1], [0], [0]], C: [[1, 0, 0, 0]], initial: [1, 0, 0, 0]}
wires: [force.out -> plant.in]
)";

// The discrete integrator loop x_{k+1} = (1 - k h) x_k and a discrete integrator of x
// that nothing reads (multiplier 1).
std::string integrator_loop_with_position(double k) {
  return R"(
diagram: integrator_loop_position
time: {duration: 1.0}
blocks:
  x: {type: integrator, rate: 10, initial: [1]}
  k: {type: gain, k: )" +
         std::to_string(-k) + R"(}
  position: {type: integrator, rate: 10, initial: [0]}
wires: [x.out -> k.in, k.out -> x.in, x.out -> position.in]
)";
}

}  // namespace

TEST_CASE("integrators nothing reads are structurally neutral: the growth rate without them "
          "is the oscillator's") {
  const StabilityResult r = analyse(kOscillatorWithIntegrators, 1.0);
  CHECK(std::abs(r.growth_rate) <= 1e-3);  // the integrators' 0 (a Jordan block)
  CHECK(r.neutral_states == std::vector<std::string>{"plant.xc[3]", "plant.xc[2]"});
  CHECK(r.growth_rate_without_neutral == Approx(-0.2).epsilon(1e-6));
  CHECK(stability_text(r).find("without the 2 structurally neutral state(s)") != std::string::npos);
  CHECK(stability_json(r).find("\"neutral_states\": [\"plant.xc[3]\", \"plant.xc[2]\"]") !=
        std::string::npos);
  // Without the integrators nothing is left out, and both rates are the oscillator's.
  const StabilityResult plain = analyse(kOscillator, 1.0);
  CHECK(plain.neutral_states.empty());
  CHECK(plain.growth_rate_without_neutral == Approx(plain.growth_rate));
}

TEST_CASE("a sampled integrator nothing reads has the multiplier 1 and is left out: the loop's "
          "ln(1 - k h) / h remains") {
  const StabilityResult r = analyse(integrator_loop_with_position(5), 0.3);
  CHECK(r.period == Approx(0.1));
  CHECK(r.growth_rate == Approx(0.0).margin(1e-6));  // the position's multiplier 1
  CHECK(r.neutral_states == std::vector<std::string>{"position.xd[0]"});
  CHECK(r.growth_rate_without_neutral == Approx(std::log(0.5) / 0.1).epsilon(1e-6));
}

// A swinging damped pendulum (nonlinear: its Jacobian moves with the angle) under a
// 10 Hz held controller, and its "position" p' = x[1] that nothing reads; the
// fixed-step rosenbrock2 (step 0.03 s: 4 steps per period, a new Jacobian every 10).
const char* const kPendulumWithPosition = R"(
diagram: pendulum
time: {duration: 1.0, solver: rosenbrock2, step: 0.03}
blocks:
  pend: {type: expression, dx: ["x[1]", "-4 * sin(x[0]) - 0.5 * x[1] + u[0]", "x[1]"],
         x0: [1, 0, 0], y: ["x[0]"]}
  sample: {type: zoh, rate: 10}
  control: {type: gain, k: -1}
wires: [pend.y -> sample.in, sample.out -> control.in, control.out -> pend.u]
)";

TEST_CASE("under rosenbrock2 a restored state integrates alike whatever ran before, so the "
          "position of a nonlinear plant is found neutral") {
  // The solver's Jacobian and its age belong to the trajectory that formed them: a
  // restored snapshot starts afresh (Solver::restart), else the perturbed periods of
  // the analysis differ by when each refreshed its Jacobian, not by the perturbation.
  LoadedDiagram d = load_diagram_string(kPendulumWithPosition, all_blocks());
  Simulator sim(*d.diagram, d.time);
  sim.begin();
  sim.advance(0.3);
  const Snapshot s = sim.snapshot();
  sim.advance(0.13);
  sim.restore(s);
  sim.advance(0.2);
  const Vector first = sim.state_vector();
  sim.restore(s);
  sim.advance(0.07);  // wander off: another age of the Jacobian, then come back
  sim.restore(s);
  sim.advance(0.2);
  CHECK((sim.state_vector() - first).cwiseAbs().maxCoeff() == 0.0);
  sim.end();
  const StabilityResult r = analyse(kPendulumWithPosition, 0.5);
  CHECK(r.neutral_states == std::vector<std::string>{"pend.xc[2]"});
  CHECK(r.growth_rate_without_neutral < -0.1);
}

TEST_CASE("a state that feeds back is not neutral, even with a zero eigenvalue elsewhere") {
  // Column j is zero but for the diagonal: neutral. Column 0 reads into 1: not, until 1 goes.
  Eigen::MatrixXd A(3, 3);
  A << -1, 0, 0,  //
      2, 0, 0,    // state 1 integrates state 0; nothing reads it
      0.5, 0, -3;
  CHECK(structurally_neutral_states(A, 0.0, 1e-9) == std::vector<int>{1});
  A(2, 1) = 1e-3;  // now state 2 reads state 1: nothing is neutral
  CHECK(structurally_neutral_states(A, 0.0, 1e-9).empty());
  A(1, 0) = 0;  // state 1 reads nothing (a constant), though state 2 reads it
  CHECK(structurally_neutral_states(A, 0.0, 1e-9) == std::vector<int>{1});
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(2, 2);  // multipliers: the unit column
  M(0, 0) = 0.5;
  M(1, 0) = 0.3;
  CHECK(structurally_neutral_states(M, 0.1, 1e-9) == std::vector<int>{1});
  CHECK(structurally_neutral_states(M, 0.0, 1e-9).empty());  // as a Jacobian: eigenvalue 1
}

TEST_CASE("a run continued from a snapshot follows the run that was not stopped") {
  // Euler: the continuation is exact. A restored, unchanged snapshot continues the same.
  const std::string yaml = std::string(kTwoRate) + "\n";
  LoadedDiagram a = load_diagram_string(yaml, all_blocks(), {{"time.solver", "euler"}, {"time.step", "0.001"}});
  LoadedDiagram b = load_diagram_string(yaml, all_blocks(), {{"time.solver", "euler"}, {"time.step", "0.001"}});
  Simulator straight(*a.diagram, a.time), stopped(*b.diagram, b.time);
  straight.begin();
  straight.advance(0.7);
  stopped.begin();
  stopped.advance(0.35);
  const Snapshot s = stopped.snapshot();
  stopped.advance(0.2);  // wander off, then come back
  stopped.restore(s);
  stopped.advance(0.35);
  CHECK(stopped.time() == straight.time());
  const Vector x = straight.state_vector(), y = stopped.state_vector();
  REQUIRE(x.size() == y.size());
  CHECK((x - y).cwiseAbs().maxCoeff() <= 1e-14 * x.cwiseAbs().maxCoeff());
  straight.end();
  stopped.end();
}

TEST_CASE("state names come from the blocks: the layer's beliefs, the plant's physical states") {
  LoadedDiagram d = load_diagram_file(aidrive::test::source_path("diagrams/hierarchical.yaml"),
                                      all_blocks(), {{"time.duration", "0.1"}});
  Simulator sim(*d.diagram, d.time);
  sim.begin();
  std::vector<std::string> names;
  for (const auto& e : sim.state_layout()) names.push_back(e.name);
  auto has = [&](const std::string& n) {
    return std::find(names.begin(), names.end(), n) != names.end();
  };
  CHECK(has("top.mu_x[5]"));
  CHECK(has("top.mu_v[0]"));
  CHECK(has("bottom.a[1]"));
  CHECK(has("plant/drivetrain.motor_speed[0]"));
  CHECK(has("plant/chassis.omega"));
  CHECK(has("gen_enc.started"));
  for (const auto& e : sim.state_layout())
    if (e.name == "gen_enc.started") CHECK(e.integer);
  sim.end();
}

TEST_CASE("a study's growth_rate metric is the largest growth rate of each run") {
  namespace fs = std::filesystem;
  const fs::path dir = aidrive::test::fresh_dir("stability_study");
  std::ofstream(dir / "loop.yaml") << integrator_loop(5);
  std::ofstream(dir / "study.yaml")
      << "study: growth\nrun_figures: false\nfigures: " << (dir / "fig").string()
      << "\nreport: " << (dir / "R.md").string() << "\nlogs: " << (dir / "logs").string()
      << "\ndefaults: {diagram: " << (dir / "loop.yaml").string() << "}\n"
      << "runs:\n  - {name: k5}\n  - {name: k25, set: [k.k=-25]}\n"
      << "metrics:\n  - {name: growth, kind: growth_rate, at: 0.2}\n"
      << "  - {name: reduced, kind: growth_rate_without_neutral, at: 0.2}\n";
  StudyOptions opt;
  opt.figures = false;
  const auto out = run_study(load_study((dir / "study.yaml").string()), all_blocks(), opt);
  REQUIRE(out.size() == 2);
  REQUIRE(out[0].values.at("growth"));
  CHECK(*out[0].values.at("growth") == Approx(std::log(0.5) / 0.1).epsilon(1e-6));
  REQUIRE(out[1].values.at("growth"));
  CHECK(*out[1].values.at("growth") == Approx(std::log(1.5) / 0.1).epsilon(1e-6));
  REQUIRE(out[1].values.at("reduced"));  // nothing neutral here: the same
  CHECK(*out[1].values.at("reduced") == Approx(std::log(1.5) / 0.1).epsilon(1e-6));
}

namespace {

// The "x y" rows of the data block `name` of a gnuplot script.
std::vector<std::pair<double, double>> data_block_rows(const std::string& script,
                                                       const std::string& name) {
  std::vector<std::pair<double, double>> rows;
  std::istringstream in(script);
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line == name + " << EOD") {
      inside = true;
    } else if (inside && line == "EOD") {
      break;
    } else if (inside) {
      std::istringstream row(line);
      double x = 0, y = 0;
      row >> x >> y;
      rows.emplace_back(x, y);
    }
  }
  return rows;
}

}  // namespace

// The loop's gain g = -k: the multiplier 1 + g h turns unstable below g = -20 (h = 0.1 s).
TEST_CASE("the threshold search brackets the closed-form threshold of the integrator loop, "
          "starting from a coarse scan") {
  namespace fs = std::filesystem;
  const fs::path dir = aidrive::test::fresh_dir("stability_threshold");
  std::ofstream(dir / "loop.yaml") << integrator_loop(5);
  StabilityOptions o;
  o.at = 0.3;
  const ThresholdResult t =
      find_threshold((dir / "loop.yaml").string(), all_blocks(), {}, "k.k", -32, -7, 0.5, o, 6);
  CHECK(t.key == "k.k");
  CHECK(t.stable_at >= -20);
  CHECK(t.unstable_at < -20);
  CHECK(t.stable_at - t.unstable_at <= 0.5);
  // The scan's six points first, then the bisection inside its first change (-22, -17).
  REQUIRE(t.samples.size() == 6 + 4);
  for (int i = 0; i < 6; ++i) {
    CHECK(t.samples[i].scan);
    CHECK(t.samples[i].value == Approx(-32 + 5 * i));
  }
  for (std::size_t i = 6; i < t.samples.size(); ++i) {
    CHECK_FALSE(t.samples[i].scan);
    CHECK(t.samples[i].value > -22);
    CHECK(t.samples[i].value < -17);
  }
  for (const auto& s : t.samples)
    CHECK(s.growth_rate == Approx(std::log(std::abs(1 + 0.1 * s.value)) / 0.1).margin(1e-6));
  // Without a scan the ends must differ in verdict.
  CHECK_THROWS_AS(
      find_threshold((dir / "loop.yaml").string(), all_blocks(), {}, "k.k", -10, -5, 0.5, o),
      InputError);
}

TEST_CASE("the threshold figure draws the growth rate at every value the search analysed") {
  namespace fs = std::filesystem;
  const fs::path dir = aidrive::test::fresh_dir("stability_threshold_figure");
  std::ofstream(dir / "loop.yaml") << integrator_loop(5);
  StabilityOptions o;
  o.at = 0.3;
  const ThresholdResult t =
      find_threshold((dir / "loop.yaml").string(), all_blocks(), {}, "k.k", -30, -5, 1, o, 3);
  const std::string figure = (dir / "growth.svg").string();
  const std::string script = threshold_figure_script(t, figure);
  std::vector<std::pair<double, double>> scan, bisection;
  for (const auto& s : t.samples) (s.scan ? scan : bisection).emplace_back(s.value, s.growth_rate);
  std::sort(scan.begin(), scan.end());
  std::sort(bisection.begin(), bisection.end());
  const auto drawn_scan = data_block_rows(script, "$scan");
  const auto drawn_bisection = data_block_rows(script, "$bisection");
  REQUIRE(drawn_scan.size() == scan.size());
  REQUIRE(drawn_bisection.size() == bisection.size());
  CHECK(scan.size() == 3);
  CHECK_FALSE(bisection.empty());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    CHECK(drawn_scan[i].first == Approx(scan[i].first).epsilon(1e-9));
    CHECK(drawn_scan[i].second == Approx(scan[i].second).epsilon(1e-9));
  }
  for (std::size_t i = 0; i < bisection.size(); ++i) {
    CHECK(drawn_bisection[i].first == Approx(bisection[i].first).epsilon(1e-9));
    CHECK(drawn_bisection[i].second == Approx(bisection[i].second).epsilon(1e-9));
  }
  plot_threshold(t, figure);
  REQUIRE(fs::exists(figure));
  CHECK(fs::file_size(figure) > 0);
}
