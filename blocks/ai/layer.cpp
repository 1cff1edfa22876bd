#include "blocks/ai/layer.hpp"

#include <fmt/format.h>

namespace aidrive {

Layer::Layer(const Params& p)
    : m_(parse_layer_model(p)), w_(m_), kernel_(make_layer_kernel(m_, w_)) {
  const int lx = m_.len(m_.n_x), lv = m_.len(m_.n_v);
  state_size_ = lx + lv + m_.n_a;
  dx_ = Vector::Zero(state_size_);
  if (discrete()) set_sample_time(SampleTime::discrete(m_.rate));
  else linear_part();

  in_prior_ =
      add_input("prior", m_.n_x);
  if (m_.n_y > 0)
    in_y_ = add_input("y", m_.len(m_.n_y));
  if (m_.n_v > 0)
    in_below_ =
        add_input("below", m_.n_v);
  if (m_.external_causes) in_causes_ = add_input("causes", lx);

  out_mu_x_ = add_output("mu_x", lx);
  if (m_.n_v > 0) {
    out_mu_v_ = add_output("mu_v", lv);
    out_down_ = add_output("down", m_.n_v);
  }
  if (m_.n_a > 0) out_action_ = add_output("action", m_.n_a);
  out_F_ = add_output("free_energy", 1);
  out_up_ =
      add_output("up", m_.n_x);
}

bool Layer::feedthrough(int out, int in) const {
  if (out == out_up_) return in == in_prior_;  // eps_x^(0) holds eta (eq. 4.9)
  if (out == out_F_) return in == in_prior_ || in == in_y_;
  return false;  // beliefs and actions are states; nothing depends on `below` at once
}

void Layer::initial_state(VecMap xc, VecMap xd) const {
  VecMap& x = discrete() ? xd : xc;
  const int lx = m_.len(m_.n_x), lv = m_.len(m_.n_v);
  x.segment(0, lx) = m_.mu_x0;
  x.segment(lx, lv) = m_.mu_v0;
  x.segment(lx + lv, m_.n_a) = m_.a0;
}

void Layer::output(const Context& c, std::span<Vector> y) {
  const double* x = state(c).data();
  LayerOutputs out;  // written in place: the state outputs, F_h (eq. 5.1), up (eq. 5.4)
  out.mu_x = y[out_mu_x_].data();
  if (m_.n_v > 0) {
    out.mu_v = y[out_mu_v_].data();
    out.down = y[out_down_].data();
  }
  if (m_.n_a > 0) out.action = y[out_action_].data();
  out.free_energy = y[out_F_].data();
  out.up = y[out_up_].data();
  kernel_->output(x, c.u(in_prior_).data(), input_or_null(c, in_y_), out);  // eq. 4.8, 4.9, 5.2
  fresh_ = true;
  fresh_t_ = c.t;
  fresh_x_ = x;
}

void Layer::rhs(const Context& c, VecMap dx) {
  // The errors depend on the state, prior and y only, not on `below`: those of the
  // output() just before at this instant are still valid (engine/block.hpp). A
  // direct caller that skipped output(), or passes another t or state buffer, gets
  // them anew.
  const double* x = state(c).data();
  if (!errors_fresh(c)) kernel_->errors(x, c.u(in_prior_).data(), input_or_null(c, in_y_));
  fresh_ = false;  // used once: the next call at this instant may follow a state change
  kernel_->flow(x, input_or_null(c, in_below_), input_or_null(c, in_causes_), dx.data());
}

void Layer::derivatives(const Context& c, VecMap dxc) {
  rhs(c, dxc);
}

void Layer::update(const Context& c, VecMap xd_next) {
  rhs(c, VecMap(dx_.data(), dx_.size()));
  kernel_->euler(dx_.data(), xd_next.data());  // forward Euler, h = 1/rate; actions clamped
}

// The columns of the linear maps, from the layer equations applied to unit
// vectors (exact: no constant term); the actions' rows without the bounds.
void Layer::linear_part() {
  const int ly = m_.len(m_.n_y), n = state_size_, nx = m_.n_x, nv = m_.n_v;
  flow_x_ = Eigen::MatrixXd::Zero(n, n);
  flow_prior_ = Eigen::MatrixXd::Zero(n, nx);
  flow_y_ = Eigen::MatrixXd::Zero(n, ly);
  flow_below_ = Eigen::MatrixXd::Zero(n, nv);
  flow_causes_ = Eigen::MatrixXd::Zero(n, m_.external_causes ? m_.len(nx) : 0);
  up_x_ = Eigen::MatrixXd::Zero(nx, n);
  up_prior_ = Eigen::MatrixXd::Zero(nx, nx);
  grad_a_ = Vector::Zero(m_.n_a);
  Vector x(n), eta(nx), y(ly), below(nv), dx(n), up(nx), causes(flow_causes_.cols());
  auto column = [&](Eigen::MatrixXd& flow, Eigen::MatrixXd* up_of, Vector& v, int j) {
    x.setZero(), eta.setZero(), y.setZero(), below.setZero(), causes.setZero();
    v[j] = 1.0;
    layer_rhs(m_, x, eta, y, below, w_, dx, m_.external_causes ? causes.data() : nullptr);
    dx.tail(m_.n_a) = -m_.kappa_a * w_.dF_da;  // a' = -kappa_a dF/da, unbounded
    flow.col(j) = dx;
    layer_up(m_, w_, up);
    if (up_of) up_of->col(j) = up;
  };
  for (int j = 0; j < n; ++j) column(flow_x_, &up_x_, x, j);
  for (int j = 0; j < nx; ++j) column(flow_prior_, &up_prior_, eta, j);
  for (int j = 0; j < ly; ++j) column(flow_y_, nullptr, y, j);
  for (int j = 0; j < nv; ++j) column(flow_below_, nullptr, below, j);
  for (int j = 0; j < causes.size(); ++j) column(flow_causes_, nullptr, causes, j);
}

// The linear maps, with an action's rows zero where it is held on a bound
// (layer_flow) and its output's derivative zero outside the bounds (the clamp);
// F_h is quadratic: its gradient is dF/dmu_x~ (eq. 4.14, 5.5), Pi_v eps_v,
// up (in eta) and Pi_y eps_y (in y), from the errors output() left in w_.
void Layer::jacobian(const Context& c, BlockJacobian& J) {
  const int lx = m_.len(m_.n_x), lv = m_.len(m_.n_v), na = m_.n_a;
  const auto a = c.xc.segment(lx + lv, na);
  J.dx_dx = flow_x_;
  J.dx_du[in_prior_] = flow_prior_;
  if (in_y_ >= 0) J.dx_du[in_y_] = flow_y_;
  if (in_below_ >= 0) J.dx_du[in_below_] = flow_below_;
  if (in_causes_ >= 0) J.dx_du[in_causes_] = flow_causes_;
  layer_dF_da(m_, w_, grad_a_);
  for (int i = 0; i < na; ++i) {
    const double rate = -m_.kappa_a * grad_a_[i];
    const bool held = (a[i] >= m_.a_max[i] && rate > 0) || (a[i] <= m_.a_min[i] && rate < 0);
    if (!held) continue;
    J.dx_dx.row(lx + lv + i).setZero();
    for (auto& B : J.dx_du) B.row(lx + lv + i).setZero();
  }
  J.dy_dx[out_mu_x_].diagonal().setOnes();
  if (m_.n_v > 0) {
    J.dy_dx[out_mu_v_].middleCols(lx, lv).diagonal().setOnes();
    J.dy_dx[out_down_].middleCols(lx, m_.n_v).diagonal().setOnes();
  }
  for (int i = 0; i < na; ++i)
    J.dy_dx[out_action_](i, lx + lv + i) = a[i] >= m_.a_min[i] && a[i] <= m_.a_max[i] ? 1.0 : 0.0;
  layer_dF_dmu_x(m_, w_, w_.dF_dmu_x);
  J.dy_dx[out_F_].leftCols(lx) = w_.dF_dmu_x.transpose();
  if (m_.n_v > 0) J.dy_dx[out_F_].middleCols(lx, lv) = w_.xi_v.transpose();
  for (int j = 0; j < m_.n_x; ++j) J.dy_du_of(out_F_, in_prior_)(0, j) = -w_.xi_x[j] / m_.tau;
  if (in_y_ >= 0) J.dy_du_of(out_F_, in_y_) = w_.xi_y.transpose();
  J.dy_dx[out_up_] = up_x_;
  J.dy_du_of(out_up_, in_prior_) = up_prior_;
}

BlockDoc layer_doc() {
  BlockDoc doc;
  doc.type = "layer";
  doc.summary =
      "One active inference layer (thesis ch. 5.1): beliefs mu_x~ about hidden states pulled "
      "to a prior by f = (eta - mu_x)/tau, optional observations y~ = G_y mu_x~, causal states "
      "mu_v~ ~ G_v mu_x~ passed down, actions a; gradient descent on F (docs/design.md §4); "
      "or a nonlinear model f(mu, eta), g_y(mu), g_v(mu) written as expressions";
  doc.params = model_param_docs({"n_x",     "order",   "tau",     "kappa_x", "pi_x",
                                 "sigma_x", "mu_x0",   "n_y",     "G_y",     "G_y_kinematics",
                                 "pi_y",    "sigma_y", "n_v",     "G_v",     "G_v_kinematics",
                                 "pi_v",    "sigma_v", "kappa_v", "c",       "mu_v0",
                                 "dy_dv",   "n_a",     "dy_da",   "kappa_a", "a_min",
                                 "a_max",   "a0",      "r",       "b",       "alpha",
                                 "rate",    "f",       "g_y",     "g_v",     "external_causes"});
  doc.inputs = {
      {"prior", "n_x", "eta, the prior on mu_x (order 0; higher orders are zero)"},
      {"y", "n_y*(order+1)", "generalized observations (only with n_y/G_y), e.g. a generalizer"},
      {"below", "n_v", "message from the layer below (its up; only with causal states)"},
      {"causes", "n_x*(order+1)",
       "dF_v/dmu_x~ of the causal_state blocks the layer feeds (their grad_mu_x, summed; only "
       "with external_causes); added to dF/dmu_x~, no feedthrough"},
  };
  doc.outputs = {
      {"mu_x", "n_x*(order+1)", "generalized beliefs mu_x~ (state)"},
      {"mu_v", "n_v*(order+1)", "generalized causal states mu_v~ (state; only with n_v)"},
      {"down", "n_v", "order 0 of mu_v: the prior of the layer below (state; only with n_v)"},
      {"action", "n_a", "actions, clamped to [a_min, a_max] (state; only with n_a)"},
      {"free_energy", "1", "F_h (eq. 5.1); direct feedthrough of prior and y", "nats",
       {{"F", ""}}},
      {"up", "n_x",
       "dF_h/d eta_h = -(1/tau) Pi_x^(0) eps_x^(0), for the layer above's below; direct "
       "feedthrough of prior"},
  };
  return doc;
}

}  // namespace aidrive
