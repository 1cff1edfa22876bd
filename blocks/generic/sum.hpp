// sum: out = signed sum of in1, in2, ... (one input per character of `signs`).
#pragma once

#include "engine/registry.hpp"

namespace aidrive {

class Sum : public Block {
 public:
  explicit Sum(const Params& p);
  static BlockDoc doc();
  void infer_sizes(std::vector<int>& in, std::vector<int>& out) const override;
  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  void output(const Context& c, std::span<Vector> y) override;
  bool has_jacobian() const override { return true; }
  void jacobian(const Context& c, BlockJacobian& J) override;

 private:
  Params params_;
  std::vector<double> signs_;  // +1 or -1 per input
};

}  // namespace aidrive
