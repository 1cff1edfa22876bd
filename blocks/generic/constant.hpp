// constant: a number or vector that never changes.
#pragma once

#include "engine/registry.hpp"

namespace aidrive {

class Constant : public Block {
 public:
  explicit Constant(const Params& p);
  static BlockDoc doc();
  void output(const Context& c, std::span<Vector> y) override;

 private:
  Vector value_;
};

}  // namespace aidrive
