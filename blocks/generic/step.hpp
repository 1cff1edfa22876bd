// step: jumps from `before` to `after` at `time`; the solver stops exactly there.
#pragma once

#include "engine/registry.hpp"

namespace aidrive {

class Step : public Block {
 public:
  explicit Step(const Params& p);
  static BlockDoc doc();
  void output(const Context& c, std::span<Vector> y) override;
  double next_event(double t) const override;

 private:
  double time_;
  Vector before_, after_;
};

}  // namespace aidrive
