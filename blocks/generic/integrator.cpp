#include "blocks/generic/integrator.hpp"

#include <fmt/format.h>

#include "blocks/generic/common.hpp"

namespace aidrive {

namespace {
constexpr double default_initial = 0.0;
}  // namespace

BlockDoc Integrator::doc() {
  return {"integrator",
          "Integrates its input: continuous (dx/dt = in) or, with a rate, discrete forward Euler "
          "(out = x_k, then x_{k+1} = x_k + in_k / rate). No direct feedthrough.",
          {{"initial", fmt::format("{}", default_initial),
            "initial state (a number broadcasts to the wired size, or a list)"},
           {"rate", "none (continuous)", "sample rate in Hz: makes the integrator discrete"}},
          {{"in", "n", "the integrand; n = size of initial, or from the wire"}},
          {{"out", "n", "the state x"}}};
}

Integrator::Integrator(const Params& p)
    : params_(p),
      initial_param_(p.vector("initial", Vector::Constant(1, default_initial))),
      discrete_(p.has("rate")) {
  p.require(initial_param_.size() > 0, "initial", "must not be empty");
  if (discrete_) {
    const double rate = sample_rate(p);
    h_ = 1.0 / rate;
    set_sample_time(SampleTime::discrete(rate));
  }
  // A bare number broadcasts to the wired size; a list (even of one) is the size.
  const int declared = p.broadcasts("initial") ? -1 : static_cast<int>(initial_param_.size());
  add_input("in", declared);
  add_output("out", declared);
}

void Integrator::infer_sizes(std::vector<int>& in, std::vector<int>& out) const {
  same_size(in[0], out[0]);
}

void Integrator::configure(const std::vector<int>& in, const std::vector<int>& out) {
  if (!params_.broadcasts("initial"))
    require_port_size(params_, "input", "in", in[0], static_cast<int>(initial_param_.size()),
                      fmt::format("initial has size {}", initial_param_.size()));
  require_port_size(params_, "output", "out", out[0], in[0],
                    fmt::format("input 'in' has size {}", in[0]));
  n_ = in[0];
  initial_ = broadcast(initial_param_, n_);
}

int Integrator::continuous_state_size() const {
  return discrete_ ? 0 : n_;
}
int Integrator::discrete_state_size() const {
  return discrete_ ? n_ : 0;
}
bool Integrator::feedthrough(int, int) const {
  return false;
}

void Integrator::initial_state(VecMap xc, VecMap xd) const {
  if (discrete_)
    xd = initial_;
  else
    xc = initial_;
}

void Integrator::output(const Context& c, std::span<Vector> y) {
  if (discrete_)
    y[0] = c.xd;  // x_k, before this hit's update
  else
    y[0] = c.xc;
}

void Integrator::derivatives(const Context& c, VecMap dxc) {
  dxc = c.u(0);
}

void Integrator::update(const Context& c, VecMap xd_next) {
  xd_next = c.xd + h_ * c.u(0);  // forward Euler: x_{k+1} = x_k + h u_k
}

// dx/dt = in, out = x: d derivatives / d in = I, d out / d x = I.
void Integrator::jacobian(const Context&, BlockJacobian& J) {
  J.dx_du[0].diagonal().setOnes();
  J.dy_dx[0].diagonal().setOnes();
}

}  // namespace aidrive
