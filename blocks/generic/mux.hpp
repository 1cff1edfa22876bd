// mux: concatenates its inputs into one vector.
#pragma once

#include "engine/registry.hpp"

namespace aidrive {

class Mux : public Block {
 public:
  explicit Mux(const Params& p);
  static BlockDoc doc();
  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  void output(const Context& c, std::span<Vector> y) override;

 private:
  Params params_;
  std::vector<int> sizes_;
};

}  // namespace aidrive
