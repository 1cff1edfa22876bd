#include "blocks/ai/eps_y.hpp"

namespace aidrive {

namespace {
LayerModel parse(const Params& p) {
  LayerModel m;
  m.n_x = parse_count(p, "n_x");
  m.order = parse_order(p);
  m.n_y = parse_map(p, "n_y", "g_y", "G_y", m.n_x, m.G_y, m.g_y);
  p.require(m.n_y > 0, "n_y", "give n_y, G_y, G_y_kinematics or g_y");
  m.pi_y = Eigen::VectorXd::Ones(m.len(m.n_y));  // the errors only: no weighting
  return m;
}
}  // namespace

EpsY::EpsY(const Params& p) : m_(parse(p)), w_(m_) {
  add_input("y", m_.len(m_.n_y));
  add_input("mu_x", m_.len(m_.n_x));
  add_output("eps_y", m_.len(m_.n_y));
}

void EpsY::output(const Context& c, std::span<Vector> y) {
  sensory_errors(m_, c.u(1).data(), c.u(0).data(), w_);  // eq. 4.8 (g_y: eq. 2.7-2.9)
  y[0] = w_.eps_y;
}

BlockDoc eps_y_doc() {
  return {"eps_y",
          "Sensory prediction error eps_y^(i) = y^(i) - G_y mu_x^(i), every order (eq. 2.2, 4.8); "
          "with g_y: eps_y^(0) = y - g_y(mu_x), eps_y^(i) = y^(i) - (dg_y/dmu) mu_x^(i)",
          model_param_docs(
              {"n_x", "order", "n_y", "G_y", "G_y_kinematics", "g_y", "r", "b", "alpha"}),
          {{"y", "n_y*(order+1)", "generalized observations y~"},
           {"mu_x", "n_x*(order+1)", "generalized beliefs mu_x~"}},
          {{"eps_y", "n_y*(order+1)", "eps_y~"}}};
}

}  // namespace aidrive
