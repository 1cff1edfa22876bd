// state_space: continuous linear system dx = A x + B u, y = C x + D u.
#pragma once

#include "engine/registry.hpp"

namespace aidrive {

class StateSpace : public Block {
 public:
  explicit StateSpace(const Params& p);
  static BlockDoc doc();
  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  int continuous_state_size() const override { return static_cast<int>(A_.rows()); }
  bool feedthrough(int out, int in) const override;
  void initial_state(VecMap xc, VecMap xd) const override;
  void output(const Context& c, std::span<Vector> y) override;
  void derivatives(const Context& c, VecMap dxc) override;
  bool has_jacobian() const override { return true; }
  void jacobian(const Context& c, BlockJacobian& J) override;

 private:
  Params params_;
  Eigen::MatrixXd A_, B_, C_, D_;
  bool has_feedthrough_;  // D != 0
  Vector initial_;
};

}  // namespace aidrive
