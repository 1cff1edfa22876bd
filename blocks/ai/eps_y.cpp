#include "blocks/ai/eps_y.hpp"

namespace aidrive {

namespace {
LayerModel parse(const Params& p) {
  LayerModel m = parse_model_base(p);
  parse_sensory(p, m, false, true);  // the errors only: no weighting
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
