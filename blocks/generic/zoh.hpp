// zoh: zero-order hold, samples its input at `rate` and holds it between hits.
#pragma once

#include "engine/registry.hpp"

namespace aidrive {

class Zoh : public Block {
 public:
  explicit Zoh(const Params& p);
  static BlockDoc doc();
  void infer_sizes(std::vector<int>& in, std::vector<int>& out) const override;
  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  void output(const Context& c, std::span<Vector> y) override;

 private:
  Params params_;  // names the block in size errors
};

}  // namespace aidrive
