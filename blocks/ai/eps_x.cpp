#include "blocks/ai/eps_x.hpp"

namespace aidrive {

namespace {
LayerModel parse(const Params& p) {
  LayerModel m = parse_model_base(p);
  parse_flow(p, m, false);  // the errors only: no weighting
  return m;
}
}  // namespace

EpsX::EpsX(const Params& p) : m_(parse(p)), w_(m_) {
  add_input("mu_x", m_.len(m_.n_x));
  add_input("prior", m_.n_x);
  add_output("eps_x", m_.len(m_.n_x));
}

void EpsX::output(const Context& c, std::span<Vector> y) {
  state_errors(m_, c.u(0).data(), c.u(1).data(), w_);  // eq. 4.9 (f: local-linear, eq. 2.7-2.9)
  y[0] = w_.eps_x;
}

BlockDoc eps_x_doc() {
  return {"eps_x",
          "State prediction error eps_x~ (eq. 4.9): eps_x^(0) = mu_x' - (eta - mu_x)/tau, "
          "eps_x^(i) = mu_x^(i+1) + mu_x^(i)/tau; with f: eps_x^(0) = mu_x' - f(mu_x, eta), "
          "eps_x^(i) = mu_x^(i+1) - (df/dmu) mu_x^(i)",
          model_param_docs({"n_x", "order", "tau", "f"}),
          {{"mu_x", "n_x*(order+1)", "generalized beliefs mu_x~"},
           {"prior", "n_x", "prior eta (order 0; higher orders zero)"}},
          {{"eps_x", "n_x*(order+1)", "eps_x~"}}};
}

}  // namespace aidrive
