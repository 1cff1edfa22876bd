// samples: a signal given by recorded samples (t_k, v_k), e.g. a recorded command
// played into a diagram (aidrive fit does that). Between samples it interpolates
// linearly, v(t) = v_k + (v_{k+1} - v_k) (t - t_k) / (t_{k+1} - t_k), or with
// `hold: true` holds the latest sample (zero-order hold, a jump at each t_k that the
// solver stops at); before the first and after the last sample it holds that sample.
#pragma once

#include <vector>

#include "engine/registry.hpp"

namespace aidrive {

class Samples : public Block {
 public:
  explicit Samples(const Params& p);
  static BlockDoc doc();
  void output(const Context& c, std::span<Vector> y) override;
  double next_event(double t) const override;

 private:
  std::vector<double> times_;  ///< ascending
  Eigen::MatrixXd values_;     ///< one row per sample
  bool hold_;
};

}  // namespace aidrive
