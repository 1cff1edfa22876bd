// gain: out = k in, with k a scalar, an element-wise list or a matrix.
#pragma once

#include "engine/registry.hpp"

namespace aidrive {

class Gain : public Block {
 public:
  explicit Gain(const Params& p);
  static BlockDoc doc();
  void infer_sizes(std::vector<int>& in, std::vector<int>& out) const override;
  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  void output(const Context& c, std::span<Vector> y) override;
  bool has_jacobian() const override { return true; }
  void jacobian(const Context& c, BlockJacobian& J) override;

 private:
  enum class Kind { scalar, elementwise, matrix };
  Params params_;
  Kind kind_;
  double k_ = 0.0;     // scalar
  Vector k_diag_;      // element-wise
  Eigen::MatrixXd K_;  // matrix
};

}  // namespace aidrive
