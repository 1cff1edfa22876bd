// The causal states of a layer taken out into a block of their own, so that one
// layer can feed several below: the branching hierarchy the thesis proposes in
// ch. 8 (it could only stack, ch. 5.3, because the causal-state update lived
// inside the layer). Its state mu_v~ has the prior g_v(mu_x~) from the layer
// above (eps_v, eq. 5.2), each child below takes a share of mu_v^(0) as its prior
// (eq. 5.11) and sends its message up (dF/d eta, eq. 5.4), weighted by its own c
// (eq. 6.1). The layer above receives dF_v/dmu_x~ on its input `causes`.
//
//   top.mu_x -> cs.mu_x     cs.grad_mu_x -> top.causes   (top: external_causes: true)
//   cs.down0 -> left.prior  left.up -> cs.below0
//   cs.down1 -> right.prior right.up -> cs.below1
#pragma once

#include <vector>

#include "blocks/ai/layer_model.hpp"
#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace aidrive {

class CausalState : public Block {
 public:
  explicit CausalState(const Params& p);

  int continuous_state_size() const override { return discrete() ? 0 : m_.len(m_.n_v); }
  int discrete_state_size() const override { return discrete() ? m_.len(m_.n_v) : 0; }
  bool feedthrough(int out, int in) const override;
  void initial_state(VecMap xc, VecMap xd) const override;
  void output(const Context& c, std::span<Vector> y) override;
  void derivatives(const Context& c, VecMap dxc) override;
  void update(const Context& c, VecMap xd_next) override;
  std::string continuous_state_name(int i) const override { return state_name(i); }
  std::string discrete_state_name(int i) const override { return state_name(i); }

  const LayerModel& model() const { return m_; }
  /// Child i's share of mu_v^(0): the indices of its prior (its down<i>).
  const std::vector<std::vector<int>>& children() const { return children_; }

 private:
  bool discrete() const { return m_.rate > 0; }
  std::string state_name(int i) const { return state_segment_name({{"mu_v", m_.len(m_.n_v)}}, i); }
  const ConstVecMap& state(const Context& c) const { return discrete() ? c.xd : c.xc; }
  void errors(const Context& c);
  void rhs(const Context& c, double* dx);

  LayerModel m_;  ///< n_x, order, n_v with G_v or g_v, pi_v, kappa_v, mu_v0, rate
  LayerWork w_;
  std::vector<std::vector<int>> children_;
  Eigen::VectorXd c_;  ///< one coefficient per child (eq. 6.1)
  Vector dx_;
  int in_mu_x_ = -1, out_mu_v_ = -1, out_grad_ = -1, out_F_ = -1;
  std::vector<int> in_below_, out_down_;
};

BlockDoc causal_state_doc();

}  // namespace aidrive
