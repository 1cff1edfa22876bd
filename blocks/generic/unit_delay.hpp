// unit_delay: outputs the input of the previous sample hit.
#pragma once

#include "engine/registry.hpp"

namespace aidrive {

class UnitDelay : public Block {
 public:
  explicit UnitDelay(const Params& p);
  static BlockDoc doc();
  void infer_sizes(std::vector<int>& in, std::vector<int>& out) const override;
  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  int discrete_state_size() const override { return n_; }
  bool feedthrough(int out, int in) const override;
  void initial_state(VecMap xc, VecMap xd) const override;
  void output(const Context& c, std::span<Vector> y) override;
  void update(const Context& c, VecMap xd_next) override;

 private:
  Params params_;
  Vector initial_param_;  // size 1 (broadcast) or n
  int n_ = 0;
  Vector initial_;  // size n
};

}  // namespace aidrive
