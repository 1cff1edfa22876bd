// Engine overhead: the cost of one simulation step of a diagram of generic
// blocks against a hand-written loop of exactly the same math.
//   bench_engine [repeats (default 15)] [steps (default 200000)] [discrete|continuous [n]]
// The third argument runs one case only (the fourth: one size n) (for callgrind: the instruction count of
// Simulator::run and of the hand-written loop, scripts/engine_instructions.sh).
// Prints a Markdown section (scripts/bench.sh assembles docs/PERFORMANCE.md).
//
// Two cases, each at several signal sizes n:
// - discrete loop: a PI-like loop at 1 kHz, every block discrete or direct
//   (constant -> sum -> gain -> discrete integrator -> unit_delay -> sum),
//   so each step is one sample hit: outputs, updates, finiteness checks;
// - continuous plant: an n-state state_space (n/2 damped oscillators) driven
//   by a constant, integrated by the fixed-step euler solver at 1 ms, so each
//   step is one right-hand-side evaluation and one Euler update.
// The hand-written loop computes the same values (checked against the
// diagram's final output), with Eigen and preallocated vectors.
#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "blocks/generic/register.hpp"
#include "engine/loader.hpp"
#include "engine/simulator.hpp"

namespace {

using namespace aidrive;
using Clock = std::chrono::steady_clock;

constexpr double rate = 1000.0;  // Hz: discrete loop rate and 1 / euler step
constexpr double gain = 0.5;     // loop gain of the discrete case

struct Spread {
  double median, min, max;
};

Spread spread(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back()};
}

std::string yaml_vector(const Eigen::VectorXd& v) {
  std::vector<double> e(v.data(), v.data() + v.size());
  return fmt::format("[{}]", fmt::join(e, ", "));
}

std::string yaml_matrix(const Eigen::MatrixXd& m) {
  std::vector<std::string> rows;
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(yaml_vector(m.row(i).transpose()));
  return fmt::format("[{}]", fmt::join(rows, ", "));
}

Eigen::VectorXd reference(int n) {
  return Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
}

// n/2 damped oscillators (n even), each x'' = -4 x - 0.4 x' + u.
Eigen::MatrixXd oscillators(int n) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; i += 2) {
    a(i, i + 1) = 1.0;
    a(i + 1, i) = -4.0;
    a(i + 1, i + 1) = -0.4;
  }
  return a;
}

std::string discrete_yaml(int n, double duration) {
  return fmt::format(R"(
time: {{duration: {}}}
blocks:
  ref: {{type: constant, value: {}}}
  err: {{type: sum, signs: "+-"}}
  ctrl: {{type: gain, k: {}}}
  acc: {{type: integrator, rate: {}}}
  plant: {{type: unit_delay, rate: {}}}
wires: [ref.out -> err.in1, plant.out -> err.in2, err.out -> ctrl.in, ctrl.out -> acc.in,
        acc.out -> plant.in]
)",
                     duration, yaml_vector(reference(n)), gain, rate, rate);
}

std::string continuous_yaml(int n, double duration) {
  return fmt::format(R"(
time: {{duration: {}, solver: euler, step: {}}}
blocks:
  u: {{type: constant, value: 1}}
  plant: {{type: state_space, A: {}, B: {}, C: {}, initial: 0.1}}
wires: [u.out -> plant.in]
)",
                     duration, 1.0 / rate, yaml_matrix(oscillators(n)),
                     yaml_matrix(Eigen::MatrixXd::Ones(n, 1)),
                     yaml_matrix(Eigen::MatrixXd::Identity(n, n)));
}

// One engine run; returns wall seconds and stores the final output of `probe`.
double run_engine(const std::string& yaml, const Registry& registry, const std::string& probe,
                  Eigen::VectorXd& result) {
  LoadedDiagram d = load_diagram_string(yaml, registry);
  Simulator sim(*d.diagram, d.time);
  sim.set_log(nullptr, LogSpec{10.0, {}});  // a 10 Hz log schedule, no sink
  const auto t0 = Clock::now();
  sim.run();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  result = sim.output(probe);
  return wall;
}

// The discrete loop by hand. Per hit k: outputs (err = ref - p_k, u = k err,
// acc.out = x_k, plant.out = p_k), then updates x_{k+1} = x_k + h u, p_{k+1} = x_k.
double run_discrete_by_hand(int n, long steps, Eigen::VectorXd& plant_out) {
  const Eigen::VectorXd ref = reference(n);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), p = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd err(n), u(n), x_next(n);
  const double h = 1.0 / rate;
  const auto t0 = Clock::now();
  for (long k = 0; k <= steps; ++k) {
    err = ref - p;
    u = gain * err;
    if (k == steps) break;  // the last hit computes outputs only
    x_next = x + h * u;
    p = x;
    x.swap(x_next);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  plant_out = p;
  return wall;
}

// The continuous plant by hand: y = C x, dx = A x + B u, x += h dx.
double run_continuous_by_hand(int n, long steps, Eigen::VectorXd& y) {
  const Eigen::MatrixXd a = oscillators(n), b = Eigen::MatrixXd::Ones(n, 1),
                        c = Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd u = Eigen::VectorXd::Ones(1);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(n, 0.1), dx(n);
  y.resize(n);
  const double h = 1.0 / rate;
  const auto t0 = Clock::now();
  for (long k = 0; k < steps; ++k) {
    y.noalias() = c * x;
    dx.noalias() = a * x;
    dx.noalias() += b * u;
    x += h * dx;
  }
  y.noalias() = c * x;
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  return wall;
}

struct Row {
  std::string name;
  int n;
  Spread engine, hand;  // ns per step
  double max_difference;
};

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 15;
  const long steps = argc > 2 ? std::max(10L, std::atol(argv[2])) : 200000;
  const std::string only = argc > 3 ? argv[3] : "";
  const int only_n = argc > 4 ? std::atoi(argv[4]) : 0;
  const double duration = static_cast<double>(steps) / rate;
  Registry registry;
  register_generic_blocks(registry);

  std::vector<Row> rows;
  auto measure = [&](const std::string& name, int n, const std::string& yaml,
                     const std::string& probe, auto by_hand) {
    if (only_n > 0 && n != only_n) return;
    std::vector<double> engine_ns, hand_ns;
    double max_difference = 0.0;
    for (int r = 0; r < repeats; ++r) {
      Eigen::VectorXd e, h;
      engine_ns.push_back(run_engine(yaml, registry, probe, e) * 1e9 / static_cast<double>(steps));
      hand_ns.push_back(by_hand(n, steps, h) * 1e9 / static_cast<double>(steps));
      if (e.size() != h.size()) {
        fmt::print(stderr, "bench_engine: {} n = {}: sizes differ\n", name, n);
        std::exit(1);
      }
      max_difference = std::max(max_difference, (e - h).cwiseAbs().maxCoeff());
    }
    rows.push_back({name, n, spread(engine_ns), spread(hand_ns), max_difference});
  };
  for (int n : {1, 3, 12, 48}) {
    if (only == "continuous") break;
    measure("discrete loop, 5 blocks", n, discrete_yaml(n, duration), "plant.out",
            run_discrete_by_hand);
  }
  for (int n : {2, 6, 12, 48}) {
    if (only == "discrete") break;
    measure("continuous plant, euler", n, continuous_yaml(n, duration), "plant.out",
            run_continuous_by_hand);
  }

  fmt::print("## Engine overhead per simulation step (bench_engine)\n\n");
  fmt::print(
      "One step of a diagram of generic blocks against a hand-written Eigen loop of the same "
      "math, {} steps per run, {} runs per row: median ns per step [min, max]. "
      "*discrete loop*: constant, sum, gain, discrete integrator and unit_delay at {} Hz, one "
      "sample hit per step. *continuous plant*: an n-state state_space (n/2 damped oscillators) "
      "under the euler solver, step {} ms, one right-hand side and one Euler update per step. "
      "Both simulations keep a 10 Hz log schedule without a sink. "
      "*max |diff|* is the largest difference between the diagram's final output and the "
      "loop's.\n\n",
      steps, repeats, rate, 1e3 / rate);
  fmt::print(
      "| case | n | engine [ns/step] | hand loop [ns/step] | overhead [ns/step] | ratio | "
      "max \\|diff\\| |\n");
  fmt::print("|---|---:|---:|---:|---:|---:|---:|\n");
  bool agree = true;
  for (const Row& r : rows) {
    fmt::print(
        "| {} | {} | {:.0f} [{:.0f}, {:.0f}] | {:.1f} [{:.1f}, {:.1f}] | {:.0f} | {:.1f} | "
        "{:.1e} |\n",
        r.name, r.n, r.engine.median, r.engine.min, r.engine.max, r.hand.median, r.hand.min,
        r.hand.max, r.engine.median - r.hand.median, r.engine.median / r.hand.median,
        r.max_difference);
    agree = agree && r.max_difference <= 1e-9;
  }
  fmt::print("\n");
  if (!agree) {
    fmt::print(stderr, "bench_engine: the diagram and the hand-written loop disagree\n");
    return 1;
  }
  return 0;
}
