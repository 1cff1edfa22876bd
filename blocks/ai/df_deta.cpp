#include "blocks/ai/df_deta.hpp"

namespace aidrive {

namespace {
LayerModel parse(const Params& p) {
  LayerModel m = parse_model_base(p);
  parse_flow(p, m, true);
  return m;
}
}  // namespace

DfDeta::DfDeta(const Params& p) : m_(parse(p)), w_(m_) {
  add_input("eps_x", m_.len(m_.n_x));
  if (m_.f) {  // df/deta is taken at mu_x^(0), eta
    add_input("mu_x", m_.len(m_.n_x));
    add_input("prior", m_.n_x);
  }
  add_output("up", m_.n_x);
}

void DfDeta::output(const Context& c, std::span<Vector> y) {
  gc::weight(m_.pi_x, c.u(0), w_.xi_x);
  if (m_.f) model_jacobians(m_, c.u(1).data(), c.u(2).data(), w_);
  layer_up(m_, w_, y[0]);  // eq. 5.4: -(1/tau) xi_x^(0), or -(df/deta)^T xi_x^(0)
}

BlockDoc df_deta_doc() {
  return {"df_deta",
          "Message to the layer above (eq. 5.4, 6.1): dF/d eta = -(1/tau) Pi_x^(0) eps_x^(0), "
          "with f: -(df/deta)^T Pi_x^(0) eps_x^(0); what a layer's up port outputs",
          model_param_docs({"n_x", "order", "tau", "f", "pi_x", "sigma_x"}),
          {{"eps_x", "n_x*(order+1)", "eps_x~"},
           {"mu_x", "n_x*(order+1)", "generalized beliefs (only with f)"},
           {"prior", "n_x", "prior eta (only with f)"}},
          {{"up", "n_x", "dF/d eta (order 0)"}}};
}

}  // namespace aidrive
