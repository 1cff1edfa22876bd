#include "blocks/ai/eps_v.hpp"

namespace aidrive {

namespace {
LayerModel parse(const Params& p) {
  LayerModel m = parse_model_base(p);
  parse_causal(p, m, false, true);  // the errors only: no weighting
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
