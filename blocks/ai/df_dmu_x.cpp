#include "blocks/ai/df_dmu_x.hpp"

namespace aidrive {

namespace {
LayerModel parse(const Params& p) {
  LayerModel m = parse_model_base(p);
  parse_flow(p, m, true);
  parse_sensory(p, m, true, false);
  parse_causal(p, m, true, false);
  return m;
}
}  // namespace

DfDmuX::DfDmuX(const Params& p) : m_(parse(p)), w_(m_) {
  add_input("eps_x", m_.len(m_.n_x));
  if (m_.n_y > 0) in_y_ = add_input("eps_y", m_.len(m_.n_y));
  if (m_.n_v > 0) in_v_ = add_input("eps_v", m_.len(m_.n_v));
  // A nonlinear model's Jacobians are taken at mu_x^(0) (and eta for f).
  if (m_.f || m_.g_y || m_.g_v) in_mu_x_ = add_input("mu_x", m_.len(m_.n_x));
  if (m_.f) in_prior_ = add_input("prior", m_.n_x);
  add_output("grad", m_.len(m_.n_x));
}

void DfDmuX::output(const Context& c, std::span<Vector> y) {
  gc::weight(m_.pi_x, c.u(0), w_.xi_x);
  if (in_y_ >= 0) gc::weight(m_.pi_y, c.u(in_y_), w_.xi_y);
  if (in_v_ >= 0) gc::weight(m_.pi_v, c.u(in_v_), w_.xi_v);
  if (in_mu_x_ >= 0)  // J_f, J_gy, J_gv at mu_x^(0), eta (local-linear, eq. 2.7-2.9)
    model_jacobians(m_, c.u(in_mu_x_).data(), in_prior_ >= 0 ? c.u(in_prior_).data() : nullptr,
                    w_);
  layer_dF_dmu_x(m_, w_, y[0]);  // eq. 4.14, 5.5
}

BlockDoc df_dmu_x_doc() {
  return {"df_dmu_x",
          "Gradient of F with respect to the beliefs: dF/dmu_x~ = (D + I/tau)^T Pi_x eps_x~ - "
          "(I⊗G_y)^T Pi_y eps_y~ - (I⊗G_v)^T Pi_v eps_v~ (eq. 4.14, 5.5); with f, g_y, g_v their "
          "Jacobians at mu_x^(0) in place of -I/tau, G_y, G_v",
          model_param_docs({"n_x", "order", "tau", "f", "pi_x", "sigma_x", "n_y", "G_y",
                            "G_y_kinematics", "g_y", "pi_y", "sigma_y", "n_v", "G_v",
                            "G_v_kinematics", "g_v", "pi_v", "sigma_v", "r", "b", "alpha"}),
          {{"eps_x", "n_x*(order+1)", "eps_x~"},
           {"eps_y", "n_y*(order+1)", "eps_y~ (only with observations)"},
           {"eps_v", "n_v*(order+1)", "eps_v~ (only with causal states)"},
           {"mu_x", "n_x*(order+1)",
            "generalized beliefs, where the Jacobians are taken (only with f, g_y or g_v)"},
           {"prior", "n_x", "prior eta (only with f)"}},
          {{"grad", "n_x*(order+1)", "dF/dmu_x~"}}};
}

}  // namespace aidrive
