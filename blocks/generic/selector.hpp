// selector: picks elements of its input by 0-based index.
#pragma once

#include "engine/registry.hpp"

namespace aidrive {

class Selector : public Block {
 public:
  explicit Selector(const Params& p);
  static BlockDoc doc();
  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  void output(const Context& c, std::span<Vector> y) override;

 private:
  Params params_;
  std::vector<int> indices_;
};

}  // namespace aidrive
