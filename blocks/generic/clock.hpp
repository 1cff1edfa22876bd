// clock: the simulation time as a signal.
#pragma once

#include "engine/registry.hpp"

namespace aidrive {

class Clock : public Block {
 public:
  explicit Clock(const Params& p);
  static BlockDoc doc();
  void output(const Context& c, std::span<Vector> y) override;
};

}  // namespace aidrive
