// Benchmark: a nonlinear model written as expressions (expr/expr.hpp, evaluated
// from its tape) against the same model hand-written in C++: values alone, and
// values with the exact Jacobian (forward-mode AD on the tape against the
// hand-derived Jacobian). Then one layer step (output + derivatives) of the
// thesis' top layer with its linear model written as expressions against the
// built-in linear layer.
//
//   build-*/tests/bench/bench_expression [repeats (default 15)] [calls (default 400000)]
// Prints a Markdown section (scripts/bench.sh assembles docs/PERFORMANCE.md).
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <vector>

#include "blocks/ai/layer.hpp"
#include "expr/expr.hpp"
#include "tests/bench/bench_clock.hpp"

using namespace aidrive;

namespace {

// The unicycle in a belief: state [v, omega, heading, x, y], prior eta = [v, omega] targets.
const std::vector<std::string> model = {
    "(eta[0] - mu[0]) / T", "(eta[1] - mu[1]) / T", "mu[1]", "mu[0] * cos(mu[2])",
    "mu[0] * sin(mu[2])"};
constexpr double T = 0.2;

// Out of line, as a block's output() is, and written as one would by hand (one
// sincos for the rotation): inlined into the timing loop, the compiler would fold the
// inputs the loop keeps constant and drop the outputs it does not read, leaving one
// sincos and one product of the five outputs to compare against.
[[gnu::noinline]] void hand_values(const double* mu, const double* eta, double* f) {
  const double v = mu[0], c = std::cos(mu[2]), s = std::sin(mu[2]);
  f[0] = (eta[0] - v) / T;
  f[1] = (eta[1] - mu[1]) / T;
  f[2] = mu[1];
  f[3] = v * c;
  f[4] = v * s;
}

// J = df/d[mu; eta], 5 x 7, column-major, with the values, from the same sincos.
[[gnu::noinline]] void hand_jacobian(const double* mu, const double* eta, double* f, double* J) {
  const double v = mu[0], c = std::cos(mu[2]), s = std::sin(mu[2]);
  f[0] = (eta[0] - v) / T;
  f[1] = (eta[1] - mu[1]) / T;
  f[2] = mu[1];
  f[3] = v * c;
  f[4] = v * s;
  for (int i = 0; i < 35; ++i) J[i] = 0.0;
  J[0 + 5 * 0] = -1 / T;
  J[1 + 5 * 1] = -1 / T;
  J[2 + 5 * 1] = 1;
  J[3 + 5 * 0] = c;
  J[3 + 5 * 2] = -v * s;
  J[4 + 5 * 0] = s;
  J[4 + 5 * 2] = v * c;
  J[0 + 5 * 5] = 1 / T;
  J[1 + 5 * 6] = 1 / T;
}

volatile double sink = 0.0;

// Out of line so that a profiler (valgrind --tool=callgrind) counts each measurement
// on its own: its inclusive cost over `calls` is the instructions per call.
template <class F>
[[gnu::noinline]] double ns_per_call(int repeats, long calls, F&& f) {
  std::vector<double> samples;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = bench::cpu_seconds();
    for (long i = 0; i < calls; ++i) f(i);
    samples.push_back((bench::cpu_seconds() - t0) / static_cast<double>(calls) * 1e9);
  }
  return bench::median(samples);
}

Params top(int order, bool as_expressions) {
  Params p("top", "layer");
  p.set("n_x", Value::number(3));
  p.set("order", Value::number(order));
  p.set("sigma_y", Value::number(0.1));
  p.set("kappa_v", Value::number(4.0));
  p.set("c", Value::number(0.05));
  if (as_expressions) {
    p.set("f", Value::strings({"(eta[0] - mu[0]) / 0.2", "(eta[1] - mu[1]) / 0.2",
                               "(eta[2] - mu[2]) / 0.2"}));
    p.set("g_y", Value::strings({"mu[2]"}));
    p.set("g_v", Value::strings({"(mu[0] - 0.28105 * mu[2]) / 0.098",
                                 "(mu[0] + 0.28105 * mu[2]) / 0.098"}));
  } else {
    p.set("tau", Value::number(0.2));
    p.set("G_y", Value::matrix(Eigen::RowVector3d(0, 0, 1)));
    Eigen::MatrixXd G(2, 3);
    G << 1 / 0.098, 0, -0.28105 / 0.098, 1 / 0.098, 0, 0.28105 / 0.098;
    p.set("G_v", Value::matrix(G));
  }
  return p;
}

// (a template: each layer its own instantiation, for a profiler to tell them apart)
template <bool as_expressions>
double layer_step_ns(int repeats, long calls) {
  Layer l(top(3, as_expressions));
  const int n = l.continuous_state_size();
  Eigen::VectorXd x = Eigen::VectorXd::Constant(n, 0.1), dx(n);
  Vector prior = Vector::Constant(3, 0.2), y = Vector::Constant(4, 0.05),
         below = Vector::Constant(2, 0.01);
  const Vector* inputs[] = {&prior, &y, &below};
  std::vector<Vector> out;
  for (const auto& o : l.outputs()) out.emplace_back(Vector::Zero(o.size));
  return ns_per_call(repeats, calls, [&](long i) {
    Context c;
    c.t = static_cast<double>(i);
    c.inputs = inputs;
    new (&c.xc) ConstVecMap(x.data(), n);
    l.output(c, out);
    l.derivatives(c, VecMap(dx.data(), n));
    x[0] += 1e-12 * dx[0];
  });
}

// ns per call of the hand-written model and of the tape, values and values with the
// Jacobian. `chained`: each call's heading depends on the previous call's output, as
// a solver's next evaluation depends on this one; else the calls are independent and
// the processor overlaps them (throughput rather than latency).
struct Times {
  double hand_v, tape_v, hand_j, tape_j;
};

Times model_times(int repeats, long calls, expr::Evaluator& e, bool chained) {
  double mu[5] = {0.3, 0.2, 0.4, 1.0, -1.0}, eta[2] = {0.5, 0.1}, f[5] = {}, J[35];
  const auto vary = [&](long i) {
    mu[2] = 0.4 + 1e-9 * static_cast<double>(i & 1023) + (chained ? 1e-12 * f[4] : 0.0);
  };
  Times t{};
  t.hand_v = ns_per_call(repeats, calls, [&](long i) {
    vary(i);
    hand_values(mu, eta, f);
    sink = sink + f[4];
  });
  t.tape_v = ns_per_call(repeats, calls, [&](long i) {
    vary(i);
    e.set_input(0, mu, 5);
    e.set_input(5, eta, 2);
    e.values(f);
    sink = sink + f[4];
  });
  t.hand_j = ns_per_call(repeats, calls, [&](long i) {
    vary(i);
    hand_jacobian(mu, eta, f, J);
    sink = sink + J[22];
  });
  t.tape_j = ns_per_call(repeats, calls, [&](long i) {
    vary(i);
    e.set_input(0, mu, 5);
    e.set_input(5, eta, 2);
    e.jacobian(f, J, 5);
    sink = sink + J[22];
  });
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 15;
  const long calls = argc > 2 ? std::atol(argv[2]) : 400000;
  expr::Symbols s{{{"mu", 5}, {"eta", 2}}, {{"T", T}}};
  expr::Evaluator e(std::make_shared<const expr::Program>(expr::Program::compile(model, s)));
  const Times independent = model_times(repeats, calls, e, false);
  const Times chained = model_times(repeats, calls, e, true);
  const double linear = layer_step_ns<false>(repeats, calls / 4);
  const double as_expr = layer_step_ns<true>(repeats, calls / 4);

  fmt::print("## Expressions against hand-written C++ (bench_expression)\n\n");
  fmt::print(
      "A unicycle model in a belief, f(mu, eta) = [(eta_0 - v)/T, (eta_1 - omega)/T, omega, "
      "v cos(heading), v sin(heading)] (5 outputs of 7 inputs, {} instructions on the value tape, {} "
      "on the Jacobian's), "
      "evaluated from its tape (expr/expr.hpp) and hand-written in C++ (out of line, one "
      "sincos); median CPU time of {} repeats of {} calls. Independent calls: the processor "
      "overlaps one call with the next; chained: each call's input depends on the previous "
      "call's output, as in a simulation.\n\n",
      e.program().tape_size(), e.program().jacobian_tape_size(), repeats, calls);
  fmt::print("| what | calls | hand-written C++ | expression tape | ratio |\n"
             "|---|---|---:|---:|---:|\n");
  for (const auto& [name, t] :
       {std::pair{"independent", independent}, std::pair{"chained", chained}}) {
    fmt::print("| values f | {} | {:.1f} ns | {:.1f} ns | {:.2f} |\n", name, t.hand_v, t.tape_v,
               t.tape_v / t.hand_v);
    fmt::print("| values and Jacobian df/d[mu; eta] | {} | {:.1f} ns | {:.1f} ns | {:.2f} |\n",
               name, t.hand_j, t.tape_j, t.tape_j / t.hand_j);
  }
  fmt::print("\n");
  fmt::print(
      "One step (output + derivatives) of the thesis' top layer (n_x = 3, order 3, n_y = 1, "
      "n_v = 2) through the block API:\n\n");
  fmt::print("| layer | ns per step | ratio |\n|---|---:|---:|\n");
  fmt::print("| linear (tau, G_y, G_v) | {:.1f} | 1.00 |\n", linear);
  fmt::print("| the same model as expressions (f, g_y, g_v) | {:.1f} | {:.2f} |\n", as_expr,
             as_expr / linear);
  return 0;
}
