// The thesis' building block (ch. 5.1, fig. 5.1-5.3): one active inference layer
// with hidden states, optional observations, optional causal states passed down
// as the prior of the layer below, optional actions. Layers stack to any depth
// with two wires: top.down -> bottom.prior and bottom.up -> top.below.
#pragma once

#include <memory>

#include "blocks/ai/layer_kernel.hpp"
#include "blocks/ai/layer_model.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace aidrive {

class Layer : public Block {
 public:
  explicit Layer(const Params& p);
  Layer(const Layer&) = delete;  // the kernel points into m_ and w_
  Layer& operator=(const Layer&) = delete;

  int continuous_state_size() const override { return discrete() ? 0 : state_size_; }
  int discrete_state_size() const override { return discrete() ? state_size_ : 0; }
  bool feedthrough(int out, int in) const override;
  void initial_state(VecMap xc, VecMap xd) const override;
  void output(const Context& c, std::span<Vector> y) override;
  void derivatives(const Context& c, VecMap dxc) override;
  void update(const Context& c, VecMap xd_next) override;
  /// [mu_x~, mu_v~, a], named as the outputs that carry them: "mu_x[5]", "mu_v[0]", "a[1]".
  std::string continuous_state_name(int i) const override { return state_name(i); }
  std::string discrete_state_name(int i) const override { return state_name(i); }
  /// Analytic only for the linear model (tau, G_y, G_v): a nonlinear one (f, g_y, g_v)
  /// is differenced by the engine.
  bool has_jacobian() const override { return !discrete() && !m_.f && !m_.g_y && !m_.g_v; }
  void jacobian(const Context& c, BlockJacobian& J) override;

  const LayerModel& model() const { return m_; }
  /// The step's arithmetic, chosen from the model's sizes when the block is built.
  const LayerKernel& kernel() const { return *kernel_; }

 private:
  bool discrete() const { return m_.rate > 0; }
  std::string state_name(int i) const {
    return state_segment_name({{"mu_x", m_.len(m_.n_x)}, {"mu_v", m_.len(m_.n_v)}, {"a", m_.n_a}}, i);
  }
  const ConstVecMap& state(const Context& c) const { return discrete() ? c.xd : c.xc; }
  const double* input_or_null(const Context& c, int index) const {
    return index >= 0 ? c.u(static_cast<std::size_t>(index)).data() : nullptr;
  }
  void rhs(const Context& c, VecMap dx);
  void linear_part();
  bool errors_fresh(const Context& c) const {
    return fresh_ && c.t == fresh_t_ && state(c).data() == fresh_x_;
  }

  LayerModel m_;
  LayerWork w_;
  std::unique_ptr<LayerKernel> kernel_;  // works on m_ and w_
  Vector dx_;
  int state_size_ = 0;
  // The flow and `up` are linear in the state and inputs (eq. 4.9, 5.2, 2.13,
  // 5.5, 6.1, 5.4) but for the action bounds: their matrices, taken once.
  Eigen::MatrixXd flow_x_, flow_prior_, flow_y_, flow_below_, flow_causes_, up_x_, up_prior_;
  Vector grad_a_;
  // output() leaves the errors of (t, state, prior, y) in w_; the engine calls
  // derivatives()/update() next at the same instant, which reuse them (block.hpp).
  bool fresh_ = false;
  double fresh_t_ = 0.0;
  const double* fresh_x_ = nullptr;
  int in_prior_ = -1, in_y_ = -1, in_below_ = -1, in_causes_ = -1;
  int out_mu_x_ = -1, out_mu_v_ = -1, out_down_ = -1, out_action_ = -1, out_F_ = -1, out_up_ = -1;
};

BlockDoc layer_doc();

}  // namespace aidrive
