// integrator: continuous (dx = in) or, with a `rate`, discrete forward Euler.
#pragma once

#include "engine/registry.hpp"

namespace aidrive {

class Integrator : public Block {
 public:
  explicit Integrator(const Params& p);
  static BlockDoc doc();
  void infer_sizes(std::vector<int>& in, std::vector<int>& out) const override;
  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  int continuous_state_size() const override;
  int discrete_state_size() const override;
  bool feedthrough(int out, int in) const override;
  void initial_state(VecMap xc, VecMap xd) const override;
  void output(const Context& c, std::span<Vector> y) override;
  void derivatives(const Context& c, VecMap dxc) override;
  bool has_jacobian() const override { return true; }
  void jacobian(const Context& c, BlockJacobian& J) override;
  void update(const Context& c, VecMap xd_next) override;

 private:
  Params params_;
  Vector initial_param_;  // size 1 (broadcast) or n
  bool discrete_;
  double h_ = 0.0;  // s, discrete only
  int n_ = 0;
  Vector initial_;  // size n
};

}  // namespace aidrive
