#include "blocks/ai/eps_v.hpp"

namespace aidrive {

namespace {
LayerModel parse(const Params& p) {
  LayerModel m;
  m.n_x = parse_count(p, "n_x");
  m.order = parse_order(p);
  m.n_v = parse_map(p, "n_v", "g_v", "G_v", m.n_x, m.G_v, m.g_v);
  p.require(m.n_v > 0, "n_v", "give n_v, G_v, G_v_kinematics or g_v");
  m.pi_v = Eigen::VectorXd::Ones(m.len(m.n_v));  // the errors only: no weighting
  return m;
}
}  // namespace

EpsV::EpsV(const Params& p) : m_(parse(p)), w_(m_) {
  add_input("mu_v", m_.len(m_.n_v));
  add_input("mu_x", m_.len(m_.n_x));
  add_output("eps_v", m_.len(m_.n_v));
}

void EpsV::output(const Context& c, std::span<Vector> y) {
  causal_errors(m_, c.u(1).data(), c.u(0).data(), w_);  // eq. 5.2 (g_v: eq. 2.7-2.9)
  y[0] = w_.eps_v;
}

BlockDoc eps_v_doc() {
  return {"eps_v",
          "Causal state prediction error eps_v^(i) = mu_v^(i) - G_v mu_x^(i) (eq. 5.2); with g_v: "
          "eps_v^(0) = mu_v - g_v(mu_x), eps_v^(i) = mu_v^(i) - (dg_v/dmu) mu_x^(i)",
          model_param_docs(
              {"n_x", "order", "n_v", "G_v", "G_v_kinematics", "g_v", "r", "b", "alpha"}),
          {{"mu_v", "n_v*(order+1)", "generalized causal states mu_v~"},
           {"mu_x", "n_x*(order+1)", "generalized beliefs mu_x~"}},
          {{"eps_v", "n_v*(order+1)", "eps_v~"}}};
}

}  // namespace aidrive
