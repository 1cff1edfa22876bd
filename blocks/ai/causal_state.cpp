#include "blocks/ai/causal_state.hpp"

#include <fmt/format.h>

#include <cmath>

namespace aidrive {

namespace {

LayerModel parse(const Params& p) {
  LayerModel m = parse_model_base(p);
  parse_causal(p, m, true, true);
  m.kappa_v = p.number("kappa_v", 1.0);
  p.require(m.kappa_v >= 0, "kappa_v", "must not be negative");
  m.mu_v0 = generalized_initial(p, "mu_v0", m.n_v, m.order);
  if (p.has("rate")) {
    m.rate = p.number("rate");
    p.require(m.rate > 0 && std::isfinite(m.rate), "rate", "must be positive");
  }
  return m;
}

// `children`: a number k (k children, each taking all of mu_v^(0)) or rows of
// indices into mu_v^(0), one row per child (a flat list is one child).
std::vector<std::vector<int>> parse_children(const Params& p, int n_v) {
  std::vector<int> all(static_cast<std::size_t>(n_v));
  for (int j = 0; j < n_v; ++j) all[static_cast<std::size_t>(j)] = j;
  if (!p.has("children")) return {all};
  if (std::holds_alternative<double>(p.value("children").data))
    return std::vector<std::vector<int>>(static_cast<std::size_t>(parse_count(p, "children")),
                                         all);
  const Eigen::MatrixXd rows = p.matrix("children");
  std::vector<std::vector<int>> out;
  for (Eigen::Index r = 0; r < rows.rows(); ++r) {
    std::vector<int> share;
    for (Eigen::Index j = 0; j < rows.cols(); ++j) {
      const double i = rows(r, j);
      p.require(i == std::floor(i) && i >= 0 && i < n_v, "children",
                fmt::format("child {}: {} is not an index of mu_v (0..{})", r, i, n_v - 1));
      share.push_back(static_cast<int>(i));
    }
    out.push_back(std::move(share));
  }
  return out;
}

}  // namespace

CausalState::CausalState(const Params& p)
    : m_(parse(p)), w_(m_), children_(parse_children(p, m_.n_v)) {
  const int k = static_cast<int>(children_.size());
  c_ = per_component(p, "c", k, 1.0);
  p.require(c_.allFinite(), "c", "must be finite");
  dx_ = Vector::Zero(m_.len(m_.n_v));
  if (discrete()) set_sample_time(SampleTime::discrete(m_.rate));
  in_mu_x_ = add_input("mu_x", m_.len(m_.n_x));
  for (int i = 0; i < k; ++i)
    in_below_.push_back(
        add_input(fmt::format("below{}", i), static_cast<int>(children_[i].size())));
  out_mu_v_ = add_output("mu_v", m_.len(m_.n_v));
  for (int i = 0; i < k; ++i)
    out_down_.push_back(
        add_output(fmt::format("down{}", i), static_cast<int>(children_[i].size())));
  out_grad_ = add_output("grad_mu_x", m_.len(m_.n_x));
  out_F_ = add_output("free_energy", 1);
}

bool CausalState::feedthrough(int out, int in) const {
  // eps_v holds g_v(mu_x) (eq. 5.2); mu_v and the shares are state; `below` reaches no output.
  return (out == out_grad_ || out == out_F_) && in == in_mu_x_;
}

void CausalState::initial_state(VecMap xc, VecMap xd) const {
  (discrete() ? xd : xc) = m_.mu_v0;
}

// eps_v~ = mu_v~ - g_v~(mu_x~), xi_v = Pi_v eps_v (eq. 5.2).
void CausalState::errors(const Context& c) {
  causal_errors(m_, c.u(in_mu_x_).data(), state(c).data(), w_);
}

void CausalState::output(const Context& c, std::span<Vector> y) {
  const ConstVecMap& mu_v = state(c);
  y[out_mu_v_] = mu_v;
  for (std::size_t i = 0; i < children_.size(); ++i) {  // child i's prior (eq. 5.11)
    Vector& down = y[out_down_[i]];
    for (std::size_t j = 0; j < children_[i].size(); ++j) down[j] = mu_v[children_[i][j]];
  }
  errors(c);
  y[out_grad_].setZero();
  causal_dF_dmu_x(m_, w_, y[out_grad_].data());      // dF_v/dmu_x~ = -(I⊗G_v)^T xi_v (eq. 5.5)
  y[out_F_][0] = 0.5 * w_.eps_v.dot(w_.xi_v);         // F_v, the eps_v term of eq. 5.1
}

// mu_v~' = D mu_v~ - kappa_v (Pi_v eps_v~ + sum_i c_i S_i^T below_i on order 0): the
// gradient of F_v + sum_i c_i F_i, F_i the free energy of child i whose prior is
// S_i mu_v^(0) (eq. 5.4, 6.1; c_i = 1 is the exact gradient).
void CausalState::rhs(const Context& c, double* dx) {
  errors(c);
  const int nv = m_.n_v, lv = m_.len(nv);
  double* grad = w_.dF_dmu_v.data();
  for (int i = 0; i < lv; ++i) grad[i] = w_.xi_v[i];  // d eps_v/d mu_v = I (eq. 5.2)
  for (std::size_t i = 0; i < children_.size(); ++i) {
    const Vector& below = c.u(static_cast<std::size_t>(in_below_[i]));
    for (std::size_t j = 0; j < children_[i].size(); ++j)
      grad[children_[i][j]] += c_[static_cast<Eigen::Index>(i)] * below[j];  // eq. 6.1
  }
  const double* mu = state(c).data();
  const double kappa = m_.kappa_v;
  for (int i = 0; i < lv - nv; ++i) dx[i] = mu[i + nv] - kappa * grad[i];  // D mu_v~ - kappa grad
  for (int i = lv - nv; i < lv; ++i) dx[i] = -kappa * grad[i];               // mu_v^(p+1) = 0
}

void CausalState::derivatives(const Context& c, VecMap dxc) { rhs(c, dxc.data()); }

void CausalState::update(const Context& c, VecMap xd_next) {
  rhs(c, dx_.data());
  xd_next += dx_ / m_.rate;  // forward Euler, h = 1/rate
}

BlockDoc causal_state_doc() {
  BlockDoc doc;
  doc.type = "causal_state";
  doc.summary =
      "Causal states mu_v~ as a block of their own (thesis ch. 8): prior g_v(mu_x) from the "
      "layer above (eq. 5.2), a share of mu_v^(0) as the prior of each child below, each "
      "child's message up weighted by its own c (eq. 5.4, 6.1); one layer feeds several";
  doc.params = model_param_docs({"n_x", "order", "n_v", "G_v", "G_v_kinematics", "g_v", "r", "b",
                                 "alpha", "pi_v", "sigma_v", "kappa_v", "mu_v0", "rate"});
  for (auto& d : doc.params) {
    if (d.name == "n_x") d.doc = "number of hidden states mu_x of the layer above";
    if (d.name == "n_v") {
      d.fallback = "rows of G_v, or the number of g_v expressions";
      d.doc = "number of causal states mu_v (one of n_v, G_v, G_v_kinematics, g_v is required)";
    }
  }
  doc.params.push_back(
      {"children", "1",
       "the layers below: a number k (each takes all of mu_v^(0)) or one row of indices into "
       "mu_v per child, e.g. [[0], [1]]: child 0 takes mu_v[0], child 1 mu_v[1]; adds the ports "
       "down<i> and below<i> per child"});
  doc.params.push_back({"c", "1",
                        "weight of each child's message (eq. 6.1): a number for every child or a "
                        "list of one per child; 1 = the plain gradient of F_v + sum F_child"});
  doc.inputs = {
      {"mu_x", "n_x*(order+1)", "generalized beliefs of the layer above (its mu_x)"},
      {"below0, below1, ...", "size of child i's share", "message from child i (its up, dF/d eta)"},
  };
  doc.outputs = {
      {"mu_v", "n_v*(order+1)", "generalized causal states mu_v~ (state)"},
      {"down0, down1, ...", "size of child i's share", "child i's prior: its indices of mu_v^(0) (state)"},
      {"grad_mu_x", "n_x*(order+1)",
       "dF_v/dmu_x~ = -(I⊗G_v)^T Pi_v eps_v~ (eq. 5.5), for the layer above's causes; "
       "feedthrough of mu_x"},
      {"free_energy", "1", "F_v = 1/2 eps_v~^T Pi_v eps_v~ (the eps_v term of eq. 5.1)", "nats",
       {{"F", ""}}},
  };
  return doc;
}

}  // namespace aidrive
