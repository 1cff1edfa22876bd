#include "blocks/ai/layer_model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>
#include <type_traits>

#include "blocks/ai/kinematic_map.hpp"
#include "blocks/ai/layer_equations.hpp"
#include "engine/errors.hpp"
#include "expr/parameters.hpp"

namespace aidrive {

namespace {

const std::map<std::string, ParamDoc>& catalogue() {
  static const std::map<std::string, ParamDoc> docs = [] {
    const std::vector<ParamDoc> list = {
        {"n_x", "", "number of hidden states mu_x (order 0 components)"},
        {"order", "", "embedding order p, 0..6: generalized vectors carry orders 0..p"},
        {"tau", "1", "time constant of the attractor f(mu_x) = (eta - mu_x)/tau (eq. 4.1, 2.12)"},
        {"kappa_x", "1", "learning rate of the hidden states (eq. 2.13, 5.5)"},
        {"pi_x", "1",
         "PRECISIONS Pi_x (inverse variances) of eps_x: a number for every order, a list of "
         "order+1 numbers (one per order), or a list of n_x*(order+1) (the full diagonal, "
         "order-major); at most one of pi_x, sigma_x"},
        {"sigma_x", "none (pi_x is used)",
         "VARIANCES Sigma_x = Pi_x^-1 (eq. 2.17), same forms as pi_x; the thesis tunes higher "
         "orders away with large variances"},
        {"n_y", "rows of G_y; none = no observations",
         "number of observations y (order 0 components); giving n_y, G_y or G_y_kinematics "
         "adds observations and the input y"},
        {"G_y", "identity if n_y = n_x", "n_y x n_x matrix of g_y(mu_x) = G_y mu_x (eq. 2.10)"},
        {"G_y_kinematics", "none",
         "instead of G_y: wheels_to_body or body_to_wheels, the kinematic_map matrix with this "
         "block's r, b, alpha (eq. 4.2 / 4.6)"},
        {"pi_y", "1", "precisions of eps_y, same forms as pi_x (n = n_y)"},
        {"sigma_y", "none (pi_y is used)", "variances of eps_y, same forms as pi_x (n = n_y)"},
        {"n_v", "rows of G_v; none = no causal states",
         "number of causal states mu_v; giving n_v, G_v or G_v_kinematics adds causal states, "
         "the input below and the outputs mu_v and down"},
        {"G_v", "identity if n_v = n_x",
         "n_v x n_x matrix of g_v(mu_x) = G_v mu_x (eq. 5.2, 5.15)"},
        {"G_v_kinematics", "none",
         "instead of G_v: wheels_to_body or body_to_wheels, e.g. body_to_wheels gives eq. 5.15 "
         "from r, b, alpha"},
        {"pi_v", "1", "precisions of eps_v, same forms as pi_x (n = n_v)"},
        {"sigma_v", "none (pi_v is used)", "variances of eps_v, same forms as pi_x (n = n_v)"},
        {"kappa_v", "1", "learning rate of the causal states (eq. 5.4)"},
        {"c", "1",
         "weight of the message from below in the causal state update (eq. 6.1); 1 = the plain "
         "gradient of F_h + F_{h-1}, the thesis chose 0.05"},
        {"dy_dv", "none (omitted, as in the thesis)",
         "optional n_y x n_v sign model of how mu_v moves y (eq. 5.18), applied on every order; "
         "adds (dy_dv)^T Pi_y eps_y to dF/dmu_v"},
        {"n_a", "columns of dy_da; none = no actions",
         "number of actions a (needs observations); giving n_a or dy_da adds the output action"},
        {"dy_da", "identity if n_a = n_y",
         "n_y x n_a forward model (eq. 2.16; a sign model in the thesis, eq. 5.17), order 0 only"},
        {"kappa_a", "1", "learning rate of the actions (eq. 2.14)"},
        {"a_min", "-inf", "lower action bound: a number or a list of n_a (the state is clamped)"},
        {"a_max", "inf", "upper action bound: a number or a list of n_a (the state is clamped)"},
        {"r", "none; required by *_kinematics", "wheel radius for *_kinematics, m"},
        {"b", "none; required by *_kinematics", "virtual width for *_kinematics, m"},
        {"alpha", "1", "slip parameter for *_kinematics"},
        {"mu_x0", "0", "initial mu_x: n_x numbers (order 0, higher orders 0) or n_x*(order+1)"},
        {"mu_v0", "0", "initial mu_v: n_v numbers (order 0) or n_v*(order+1)"},
        {"a0", "0", "initial action: a number or a list of n_a"},
        {"f", "none (f = (eta - mu_x)/tau)",
         "nonlinear dynamics f(mu, eta): n_x expressions of mu[i] (mu_x^(0)), eta[i] (the "
         "prior) and the diagram's params:, e.g. [\"(eta[0] - mu[0]) / T\", \"mu[2] * "
         "cos(mu[1])\"]; replaces tau (docs/active_inference.md, Nonlinear models)"},
        {"g_y", "none (G_y)",
         "nonlinear observation map g_y(mu): one expression of mu[i] and params: per "
         "observation; instead of G_y / G_y_kinematics"},
        {"g_v", "none (G_v)",
         "nonlinear causal map g_v(mu): one expression of mu[i] and params: per causal state; "
         "instead of G_v / G_v_kinematics"},
        {"external_causes", "false",
         "true: the layer feeds causal_state blocks (a branching hierarchy, thesis ch. 8); adds "
         "the input causes, their summed grad_mu_x, added to dF/dmu_x (eq. 5.5)"},
        {"rate", "none (continuous)",
         "Hz; without it the state is continuous (integrated by the solver), with it the block "
         "is discrete and updates its state by forward Euler at this rate (the thesis: 500)"},
    };
    std::map<std::string, ParamDoc> m;
    for (const auto& d : list) m.emplace(d.name, d);
    return m;
  }();
  return docs;
}

}  // namespace

int parse_count(const Params& p, const std::string& name) {
  const int n = p.integer(name);
  p.require(n >= 1, name, "must be at least 1");
  return n;
}

int parse_order(const Params& p) {
  const int order = p.integer("order");
  p.require(order >= 0 && order <= max_embedding_order, "order",
            fmt::format("must be 0..{}", max_embedding_order));
  return order;
}

double parse_tau(const Params& p) {
  const double tau = p.number("tau", 1.0);
  p.require(tau > 0 && std::isfinite(tau), "tau", "must be positive");
  return tau;
}

// A number for all, or a list of n.
Eigen::VectorXd per_component(const Params& p, const std::string& name, int n, double fallback) {
  if (!p.has(name)) return Eigen::VectorXd::Constant(n, fallback);
  const Eigen::VectorXd v = p.vector(name);
  if (p.broadcasts(name)) return Eigen::VectorXd::Constant(n, v[0]);
  p.require(v.size() == n, name,
            fmt::format("expected a number or a list of {}, got a list of {}", n, v.size()));
  return v;
}

// Order 0 (n numbers, higher orders zero) or the whole generalized vector.
Eigen::VectorXd generalized_initial(const Params& p, const std::string& name, int n, int order) {
  const int len = n * (order + 1);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(len);
  if (!p.has(name)) return x;
  const Eigen::VectorXd v = p.vector(name);
  p.require(
      v.size() == n || v.size() == len, name,
      fmt::format("expected a list of {} (order 0) or {} (all orders), got {}", n, len, v.size()));
  x.head(v.size()) = v;
  return x;
}

// The diagonal of a precision matrix from pi_* (precisions) or sigma_* (variances).
Eigen::VectorXd parse_precision(const Params& p, const std::string& pi_name,
                                const std::string& sigma_name, int n, int order) {
  const int len = n * (order + 1);
  const bool has_pi = p.has(pi_name), has_sigma = p.has(sigma_name);
  if (!has_pi && !has_sigma) return Eigen::VectorXd::Ones(len);
  p.require(
      !(has_pi && has_sigma), sigma_name,
      fmt::format("give either {} (precisions) or {} (variances), not both", pi_name, sigma_name));
  const std::string& name = has_pi ? pi_name : sigma_name;
  const Eigen::VectorXd v = p.vector(name);
  Eigen::VectorXd d(len);
  if (p.broadcasts(name)) {
    d.setConstant(v[0]);
  } else if (v.size() == order + 1) {
    for (int k = 0; k <= order; ++k) d.segment(k * n, n).setConstant(v[k]);  // eq. 2.19
  } else if (v.size() == len) {
    d = v;
  } else {
    p.fail(name, fmt::format("expected a number, a list of {} (one per order) or a list of {} "
                             "(the full diagonal), got a list of {}",
                             order + 1, len, v.size()));
  }
  if (has_pi) {
    p.require((d.array() >= 0).all() && d.allFinite(), name,
              "precisions must be finite and not negative");
    return d;
  }
  p.require((d.array() > 0).all(), name, "variances must be positive");
  return d.cwiseInverse();  // Pi = Sigma^-1, eq. 2.17
}

// Number of outputs of a mapping G_<x> (from n_<x>, G_<x> or G_<x>_kinematics), 0 if absent.
int parse_mapping(const Params& p, const std::string& n_name, const std::string& G_name, int n_x,
                  Eigen::MatrixXd& G) {
  const std::string kin = G_name + "_kinematics";
  const bool has_n = p.has(n_name), has_G = p.has(G_name), has_k = p.has(kin);
  if (!has_n && !has_G && !has_k) return 0;
  p.require(!(has_G && has_k), kin, fmt::format("give either {} or {}, not both", G_name, kin));
  if (has_G) G = p.matrix(G_name);
  if (has_k) G = kinematic_matrix_param(p, kin);
  const int n = has_n ? p.integer(n_name) : static_cast<int>(G.rows());
  p.require(n >= 1, n_name, "must be at least 1");
  if (!has_G && !has_k) {
    p.require(n == n_x, G_name,
              fmt::format("is required when {} ({}) differs from n_x ({}); the default is the "
                          "identity",
                          n_name, n, n_x));
    G = Eigen::MatrixXd::Identity(n, n_x);
  }
  p.require(
      G.rows() == n && G.cols() == n_x, has_k ? kin : G_name,
      fmt::format("must be {} x {} ({} x n_x), got {} x {}", n, n_x, n_name, G.rows(), G.cols()));
  p.require(G.allFinite(), G_name, "must be finite");
  return n;
}

int parse_forward_model(const Params& p, int n_y, Eigen::MatrixXd& dy_da) {
  if (!p.has("n_a") && !p.has("dy_da")) return 0;
  if (p.has("dy_da")) dy_da = p.matrix("dy_da");
  const int n_a = p.has("n_a") ? p.integer("n_a") : static_cast<int>(dy_da.cols());
  p.require(n_a >= 1, "n_a", "must be at least 1");
  if (!p.has("dy_da")) {
    p.require(n_a == n_y, "dy_da",
              fmt::format("is required when n_a ({}) differs from n_y ({}); the default is the "
                          "identity",
                          n_a, n_y));
    dy_da = Eigen::MatrixXd::Identity(n_y, n_a);
  }
  p.require(dy_da.rows() == n_y && dy_da.cols() == n_a, "dy_da",
            fmt::format("must be {} x {} (n_y x n_a), got {} x {}", n_y, n_a, dy_da.rows(),
                        dy_da.cols()));
  p.require(dy_da.allFinite(), "dy_da", "must be finite");
  return n_a;
}

namespace {

void unused_without(const Params& p, bool present, const std::vector<std::string>& names,
                    const std::string& what) {
  if (present) return;
  for (const auto& name : names) p.require(!p.has(name), name, "has no effect without " + what);
}

}  // namespace

std::vector<ParamDoc> model_param_docs(const std::vector<std::string>& names) {
  std::vector<ParamDoc> out;
  for (const auto& n : names) out.push_back(catalogue().at(n));
  return out;
}

// An expression map (g_y, g_v) instead of a matrix: its number of expressions,
// checked against n_<x> when given; 0 when the map is linear.
int parse_expression_map(const Params& p, const std::string& n_name, const std::string& name,
                         const std::string& G_name, int n_x,
                         std::shared_ptr<const expr::Program>& out) {
  if (!p.has(name)) return 0;
  for (const auto& other : {G_name, G_name + "_kinematics"})
    p.require(!p.has(other), other, fmt::format("give either {} or {}, not both", name, other));
  const int n = static_cast<int>(expr::expressions(p, name).size());
  if (p.has(n_name))
    p.require(p.integer(n_name) == n, n_name,
              fmt::format("is {} but {} has {} expressions", p.integer(n_name), name, n));
  out = expr::compile_parameter(p, name, expr::symbols(p, {{"mu", n_x}}));
  return n;
}

int parse_map(const Params& p, const std::string& n_name, const std::string& expr_name,
              const std::string& G_name, int n_x, Eigen::MatrixXd& G,
              std::shared_ptr<const expr::Program>& g) {
  const int n = parse_expression_map(p, n_name, expr_name, G_name, n_x, g);
  return n > 0 ? n : parse_mapping(p, n_name, G_name, n_x, G);
}

std::shared_ptr<const expr::Program> parse_dynamics(const Params& p, int n_x) {
  if (!p.has("f")) return nullptr;
  p.require(!p.has("tau"), "tau", "has no effect with f (write the time constant into f)");
  auto f = expr::compile_parameter(p, "f", expr::symbols(p, {{"mu", n_x}, {"eta", n_x}}));
  p.require(f->outputs() == n_x, "f",
            fmt::format("needs n_x = {} expressions, got {}", n_x, f->outputs()));
  return f;
}

LayerModel parse_model_base(const Params& p) {
  LayerModel m;
  m.n_x = parse_count(p, "n_x");
  m.order = parse_order(p);
  return m;
}

void parse_flow(const Params& p, LayerModel& m, bool weighted) {
  m.f = parse_dynamics(p, m.n_x);  // f(mu, eta) replaces the attractor (eta - mu)/tau
  m.tau = parse_tau(p);
  m.pi_x = weighted ? parse_precision(p, "pi_x", "sigma_x", m.n_x, m.order)
                    : Eigen::VectorXd::Ones(m.len(m.n_x));
}

namespace {

// One of the layer's maps with its precision: `n_<x>` with `G_<x>`, `G_<x>_kinematics`
// or the expressions `g_<x>`, and pi_<x> from `pi_<x>`/`sigma_<x>` if `weighted`, else
// ones; `required`: its absence is an error. Returns n_<x> (0 when absent).
int parse_weighted_map(const Params& p, const LayerModel& m, const std::string& x, bool weighted,
                       bool required, Eigen::MatrixXd& G, std::shared_ptr<const expr::Program>& g,
                       Eigen::VectorXd& pi) {
  const std::string n_name = "n_" + x, G_name = "G_" + x;
  const int n = parse_map(p, n_name, "g_" + x, G_name, m.n_x, G, g);
  if (required)
    p.require(n > 0, n_name,
              fmt::format("give {}, {}, {}_kinematics or g_{}", n_name, G_name, G_name, x));
  if (n > 0)
    pi = weighted ? parse_precision(p, "pi_" + x, "sigma_" + x, n, m.order)
                  : Eigen::VectorXd::Ones(m.len(n));
  return n;
}

}  // namespace

void parse_sensory(const Params& p, LayerModel& m, bool weighted, bool required) {
  m.n_y = parse_weighted_map(p, m, "y", weighted, required, m.G_y, m.g_y, m.pi_y);  // eq. 2.2
}

void parse_causal(const Params& p, LayerModel& m, bool weighted, bool required) {
  m.n_v = parse_weighted_map(p, m, "v", weighted, required, m.G_v, m.g_v, m.pi_v);  // eq. 5.2
}

LayerModel parse_layer_model(const Params& p) {
  LayerModel m = parse_model_base(p);
  parse_flow(p, m, true);
  m.kappa_x = p.number("kappa_x", 1.0);
  p.require(m.kappa_x >= 0, "kappa_x", "must not be negative");
  m.mu_x0 = generalized_initial(p, "mu_x0", m.n_x, m.order);

  const bool kinematic = p.has("G_y_kinematics") || p.has("G_v_kinematics");
  unused_without(p, kinematic, {"r", "b", "alpha"}, "G_y_kinematics or G_v_kinematics");

  // Observations (eq. 2.2).
  parse_sensory(p, m, true, false);
  unused_without(p, m.n_y > 0, {"pi_y", "sigma_y", "n_a", "dy_da", "dy_dv"},
                 "observations (n_y, G_y or G_y_kinematics)");

  // Causal states (eq. 5.2-5.4).
  parse_causal(p, m, true, false);
  unused_without(p, m.n_v > 0, {"pi_v", "sigma_v", "kappa_v", "c", "mu_v0", "dy_dv"},
                 "causal states (n_v, G_v or G_v_kinematics)");
  if (m.n_v > 0) {
    m.kappa_v = p.number("kappa_v", 1.0);
    p.require(m.kappa_v >= 0, "kappa_v", "must not be negative");
    m.c = p.number("c", 1.0);
    p.require(std::isfinite(m.c), "c", "must be finite");
    m.mu_v0 = generalized_initial(p, "mu_v0", m.n_v, m.order);
    if (p.has("dy_dv")) {
      m.dy_dv = p.matrix("dy_dv");
      p.require(m.dy_dv.rows() == m.n_y && m.dy_dv.cols() == m.n_v, "dy_dv",
                fmt::format("must be {} x {} (n_y x n_v), got {} x {}", m.n_y, m.n_v,
                            m.dy_dv.rows(), m.dy_dv.cols()));
    }
  }

  // Actions (eq. 2.14-2.16).
  m.n_a = parse_forward_model(p, m.n_y, m.dy_da);
  unused_without(p, m.n_a > 0, {"kappa_a", "a_min", "a_max", "a0"}, "actions (n_a or dy_da)");
  if (m.n_a > 0) {
    m.kappa_a = p.number("kappa_a", 1.0);
    p.require(m.kappa_a >= 0, "kappa_a", "must not be negative");
    const double inf = std::numeric_limits<double>::infinity();
    m.a_min = per_component(p, "a_min", m.n_a, -inf);
    m.a_max = per_component(p, "a_max", m.n_a, inf);
    p.require((m.a_min.array() <= m.a_max.array()).all(), "a_max", "must not be below a_min");
    m.a0 = per_component(p, "a0", m.n_a, 0.0).cwiseMax(m.a_min).cwiseMin(m.a_max);
  }

  if (p.has("rate")) {
    m.rate = p.number("rate");
    p.require(m.rate > 0 && std::isfinite(m.rate), "rate", "must be positive");
  }
  m.external_causes = p.boolean("external_causes", false);
  return m;
}

LayerWork::LayerWork(const LayerModel& m)
    : eps_x(m.len(m.n_x)),
      xi_x(m.len(m.n_x)),
      eps_y(m.len(m.n_y)),
      xi_y(m.len(m.n_y)),
      eps_v(m.len(m.n_v)),
      xi_v(m.len(m.n_v)),
      dF_dmu_x(m.len(m.n_x)),
      dF_dmu_v(m.len(m.n_v)),
      dF_da(m.n_a),
      up(m.n_x) {
  if (m.f) {
    f.emplace(m.f);
    f0.resize(m.n_x);
    J_f.resize(m.n_x, 2 * m.n_x);
  }
  if (m.g_y) {
    g_y.emplace(m.g_y);
    g_y0.resize(m.n_y);
    J_gy.resize(m.n_y, m.n_x);
  }
  if (m.g_v) {
    g_v.emplace(m.g_v);
    g_v0.resize(m.n_v);
    J_gv.resize(m.n_v, m.n_x);
  }
}

// The layer-level equations below are written as loops over orders k and
// components, fused per equation: with the few components and orders of a layer
// (sizes known only at run time) the calls and loop setup of one Eigen
// expression per term cost more than the arithmetic (tests/bench/bench_layer,
// docs/PERFORMANCE.md). The loops of the linear model are in layer_equations.hpp,
// shared with the compile-time-sized kernels of layer_kernel.cpp; here they run with
// the diagram's sizes. Generalized vectors are order-major: element k*n + j is
// order k of component j; matrices are column-major, G(r, j) = G.data()[j*rows + r].

namespace {
using layer_eq::Fixed;

layer_eq::RunTimeSizes sizes(const LayerModel& m) {
  return {m.n_x, m.n_y, m.n_v, m.n_a, m.order};
}

// The products with G_y, G_v, dy_dv are a few rows and columns: `f` gets their sizes
// as compile-time constants (Fixed<1..3>: unrolled loops) when both are 1..3 and as
// run-time ints otherwise; the sizes still come from the diagram.
template <class F>
void with_small_sizes(int r, int c, F&& f) {
  auto cols = [&](auto R) {
    switch (c) {
      case 1:
        return f(R, Fixed<1>{});
      case 2:
        return f(R, Fixed<2>{});
      case 3:
        return f(R, Fixed<3>{});
      default:
        return f(r, c);
    }
  };
  switch (r) {
    case 1:
      return cols(Fixed<1>{});
    case 2:
      return cols(Fixed<2>{});
    case 3:
      return cols(Fixed<3>{});
    default:
      return f(r, c);
  }
}

// out = a~ - (I ⊗ G) x~ for orders k = 0..p (eq. 2.7) and xi = Pi out.
void minus_per_order(const Eigen::MatrixXd& G, const double* a, const double* x, const double* pi,
                     int orders, double* out, double* xi) {
  with_small_sizes(static_cast<int>(G.rows()), static_cast<int>(G.cols()), [&](auto r, auto c) {
    layer_eq::minus_per_order(r, c, orders, G.data(), a, x, pi, out, xi);
  });
}

// out -= (I ⊗ G)^T z~ for orders k = 0..p.
void sub_per_order_transpose(const Eigen::MatrixXd& G, const double* z, int orders, double* out) {
  with_small_sizes(static_cast<int>(G.rows()), static_cast<int>(G.cols()), [&](auto r, auto c) {
    layer_eq::sub_per_order_transpose(r, c, orders, G.data(), z, out);
  });
}
}  // namespace

namespace {
// Value g(mu_x^(0)) and Jacobian J of an expression map of mu, into `value`, `J`.
void evaluate_map(expr::Evaluator& e, const double* mu0, int n_x, Eigen::VectorXd& value,
                  Eigen::MatrixXd& J) {
  e.set_input(0, mu0, n_x);
  e.jacobian(value.data(), J.data(), static_cast<int>(J.rows()));
}

// f(mu_x^(0), eta) and J_f = [df/dmu | df/deta] into w.f0, w.J_f.
void evaluate_f(const LayerModel& m, const double* mx, const double* eta, LayerWork& w) {
  const int nx = m.n_x;
  w.f->set_input(0, mx, nx);
  w.f->set_input(nx, eta, nx);
  w.f->jacobian(w.f0.data(), w.J_f.data(), nx);
}

// eps_x~ of a nonlinear f, local-linear on the higher orders (docs/active_inference.md):
// eps_x^(0) = mu_x^(1) - f(mu_x^(0), eta), eps_x^(k) = mu_x^(k+1) - (df/dmu) mu_x^(k), k >= 1,
// with mu_x^(p+1) = 0 (eq. 2.3, 4.9 with f in place of (eta - mu_x)/tau).
void nonlinear_eps_x(const LayerModel& m, const double* mx, const double* eta, LayerWork& w) {
  const int nx = m.n_x, p = m.order;
  evaluate_f(m, mx, eta, w);
  const double* A = w.J_f.data();  // df/dmu: the first n_x columns
  double* ex = w.eps_x.data();
  for (int i = 0; i < nx; ++i) ex[i] = (p > 0 ? mx[nx + i] : 0.0) - w.f0[i];
  for (int k = 1; k <= p; ++k)
    for (int i = 0; i < nx; ++i) {
      double s = 0.0;
      for (int j = 0; j < nx; ++j) s += A[j * nx + i] * mx[k * nx + j];
      ex[k * nx + i] = (k < p ? mx[(k + 1) * nx + i] : 0.0) - s;
    }
}

// eps~ = a~ - g~(mu_x~) and xi = Pi eps: (I ⊗ G) on every order for a linear map,
// eps^(0) = a^(0) - g(mu_x^(0)), eps^(k) = a^(k) - (dg/dmu) mu_x^(k) for an
// expression map (eq. 2.2, 5.2; local-linear, eq. 2.7-2.9).
void map_errors(expr::Evaluator* e, const Eigen::MatrixXd& G, Eigen::VectorXd& g0,
                Eigen::MatrixXd& J, const double* mx, int n_x, int orders, const double* a,
                const Eigen::VectorXd& pi, Eigen::VectorXd& eps, Eigen::VectorXd& xi) {
  if (!e) return minus_per_order(G, a, mx, pi.data(), orders, eps.data(), xi.data());
  evaluate_map(*e, mx, n_x, g0, J);
  minus_per_order(J, a, mx, pi.data(), orders, eps.data(), xi.data());
  for (Eigen::Index i = 0; i < g0.size(); ++i) {
    eps[i] = a[i] - g0[i];
    xi[i] = pi[i] * eps[i];
  }
}
}  // namespace

void state_errors(const LayerModel& m, const double* mu_x, const double* eta, LayerWork& w) {
  if (!m.f) {  // eps_x^(k) = mu_x^(k+1) + mu_x^(k)/tau, - eta/tau on order 0 (eq. 4.9)
    layer_eq::state_errors(sizes(m), m.tau, mu_x, eta, m.pi_x.data(), w.eps_x.data(),
                           w.xi_x.data());
    return;
  }
  nonlinear_eps_x(m, mu_x, eta, w);
  const int lx = m.len(m.n_x);
  for (int i = 0; i < lx; ++i) w.xi_x[i] = m.pi_x[i] * w.eps_x[i];  // xi = Pi eps
}

void sensory_errors(const LayerModel& m, const double* mu_x, const double* y, LayerWork& w) {
  // eps_y^(k) = y^(k) - G_y mu_x^(k) (eq. 2.2, 4.8, 2.10), or g_y local-linear
  map_errors(w.g_y ? &*w.g_y : nullptr, m.G_y, w.g_y0, w.J_gy, mu_x, m.n_x, m.order + 1, y,
             m.pi_y, w.eps_y, w.xi_y);
}

void causal_errors(const LayerModel& m, const double* mu_x, const double* mu_v, LayerWork& w) {
  // eps_v^(k) = mu_v^(k) - G_v mu_x^(k) (eq. 5.2), or g_v local-linear
  map_errors(w.g_v ? &*w.g_v : nullptr, m.G_v, w.g_v0, w.J_gv, mu_x, m.n_x, m.order + 1, mu_v,
             m.pi_v, w.eps_v, w.xi_v);
}

void model_jacobians(const LayerModel& m, const double* mu_x, const double* eta, LayerWork& w) {
  if (w.f) evaluate_f(m, mu_x, eta, w);
  if (w.g_y) evaluate_map(*w.g_y, mu_x, m.n_x, w.g_y0, w.J_gy);
  if (w.g_v) evaluate_map(*w.g_v, mu_x, m.n_x, w.g_v0, w.J_gv);
}

void layer_errors(const LayerModel& m, const gc::CRef& mu_x, const gc::CRef& mu_v,
                  const gc::CRef& eta, const gc::CRef& y, LayerWork& w) {
  const double* mx = mu_x.data();
  state_errors(m, mx, eta.data(), w);                     // eq. 4.9
  if (m.n_y > 0) sensory_errors(m, mx, y.data(), w);      // eq. 4.8
  if (m.n_v > 0) causal_errors(m, mx, mu_v.data(), w);    // eq. 5.2
}

namespace {
double half_weighted_square(const Eigen::VectorXd& eps, const Eigen::VectorXd& xi) {
  return layer_eq::half_weighted_square(static_cast<int>(eps.size()), eps.data(), xi.data());
}
}  // namespace

double layer_free_energy(const LayerModel& m, const LayerWork& w) {
  double F = half_weighted_square(w.eps_x, w.xi_x);  // eq. 5.1
  if (m.n_y > 0) F += half_weighted_square(w.eps_y, w.xi_y);
  if (m.n_v > 0) F += half_weighted_square(w.eps_v, w.xi_v);
  return F;
}

void layer_dF_dmu_x(const LayerModel& m, const LayerWork& w, gc::Ref out) {
  const int nx = m.n_x, orders = m.order + 1;
  const double* xx = w.xi_x.data();
  double* g = out.data();
  if (m.f) {
    // (D - I⊗df/dmu)^T xi_x: D^T moves order k-1 up to k (eq. 4.14 with df/dmu for -I/tau)
    const double* A = w.J_f.data();
    for (int k = 0; k < orders; ++k)
      for (int j = 0; j < nx; ++j) {
        double s = k > 0 ? xx[(k - 1) * nx + j] : 0.0;
        for (int i = 0; i < nx; ++i) s -= A[j * nx + i] * xx[k * nx + i];
        g[k * nx + j] = s;
      }
  } else {
    // (D + I/tau)^T xi_x: D^T moves order k-1 up to k, plus xi_x/tau (eq. 4.14)
    layer_eq::state_dF_dmu_x(sizes(m), m.tau, xx, g);
  }
  // d eps_y/d mu_x = -G_y (or -dg_y/dmu), eq. 4.14; -G_v (or -dg_v/dmu), eq. 5.5
  if (m.n_y > 0) sub_per_order_transpose(m.g_y ? w.J_gy : m.G_y, w.xi_y.data(), orders, g);
  if (m.n_v > 0) causal_dF_dmu_x(m, w, g);
}

void causal_dF_dmu_x(const LayerModel& m, const LayerWork& w, double* out) {
  sub_per_order_transpose(m.g_v ? w.J_gv : m.G_v, w.xi_v.data(), m.order + 1, out);  // eq. 5.5
}

void layer_dF_dmu_v(const LayerModel& m, const LayerWork& w, const gc::CRef& below, gc::Ref out) {
  layer_eq::dF_dmu_v(sizes(m), m.c, m.has_dy_dv() ? m.dy_dv.data() : nullptr, w.xi_v.data(),
                     w.xi_y.data(), below.data(), out.data());  // eq. 5.2, 5.18, 6.1
}

void layer_dF_da(const LayerModel& m, const LayerWork& w, gc::Ref out) {
  layer_eq::dF_da(sizes(m), m.dy_da.data(), w.xi_y.data(), out.data());  // eq. 2.14, 4.15
}

void layer_up(const LayerModel& m, const LayerWork& w, gc::Ref out) {
  if (m.f) {  // -(df/deta)^T xi_x^(0): d eps_x^(0)/d eta = -df/deta (eq. 5.4)
    const int nx = m.n_x;
    const double* B = w.J_f.data() + nx * nx;  // the last n_x columns
    for (int j = 0; j < nx; ++j) {
      double s = 0.0;
      for (int i = 0; i < nx; ++i) s -= B[j * nx + i] * w.xi_x[i];
      out[j] = s;
    }
    return;
  }
  layer_eq::up(sizes(m), m.tau, w.xi_x.data(), out.data());  // d eps_x^(0)/d eta = -I/tau, eq. 5.4
}

void layer_flow(const LayerModel& m, const LayerWork& w, const gc::CRef& mu_x, const gc::CRef& mu_v,
                const gc::CRef& a, gc::Ref dmu_x, gc::Ref dmu_v, gc::Ref da) {
  // mu_x~' = D mu_x~ - kappa_x dF/dmu_x~ (eq. 2.13, 5.5); mu_v~' likewise (eq. 5.4, 6.1)
  layer_eq::belief_flow(m.n_x, m.len(m.n_x), m.kappa_x, mu_x.data(), w.dF_dmu_x.data(),
                        dmu_x.data());
  if (m.n_v > 0)
    layer_eq::belief_flow(m.n_v, m.len(m.n_v), m.kappa_v, mu_v.data(), w.dF_dmu_v.data(),
                          dmu_v.data());
  layer_eq::action_flow(m.n_a, m.kappa_a, w.dF_da.data(), a.data(), m.a_min.data(),
                        m.a_max.data(), da.data());  // eq. 2.14, held on a bound
}

void layer_rhs_from_errors(const LayerModel& m, const gc::CRef& x, const gc::CRef& below,
                           LayerWork& w, gc::Ref dx, const double* causes) {
  const int lx = m.len(m.n_x), lv = m.len(m.n_v);
  const auto mu_x = x.segment(0, lx);
  const auto mu_v = x.segment(lx, lv);
  const auto a = x.segment(lx + lv, m.n_a);
  layer_dF_dmu_x(m, w, w.dF_dmu_x);
  if (causes)  // + dF_v/dmu_x~ of the causal_state blocks this layer feeds (eq. 5.5)
    for (int i = 0; i < lx; ++i) w.dF_dmu_x[i] += causes[i];
  if (m.n_v > 0) layer_dF_dmu_v(m, w, below, w.dF_dmu_v);
  if (m.n_a > 0) layer_dF_da(m, w, w.dF_da);
  layer_flow(m, w, mu_x, mu_v, a, dx.segment(0, lx), dx.segment(lx, lv),
             dx.segment(lx + lv, m.n_a));
}

void layer_rhs(const LayerModel& m, const gc::CRef& x, const gc::CRef& eta, const gc::CRef& y,
               const gc::CRef& below, LayerWork& w, gc::Ref dx, const double* causes) {
  const int lx = m.len(m.n_x), lv = m.len(m.n_v);
  layer_errors(m, x.segment(0, lx), x.segment(lx, lv), eta, y, w);
  layer_rhs_from_errors(m, x, below, w, dx, causes);
}

}  // namespace aidrive
