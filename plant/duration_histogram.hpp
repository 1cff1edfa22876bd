// Durations counted in fixed bins (no allocation after construction), for the
// percentiles of latencies that blocks report at the end of a run.
#pragma once

#include <vector>

namespace aidrive::robot_io {

class DurationHistogram {
 public:
  /// Bins of `bin` seconds up to `range`, then bins growing by 1 % each up to
  /// range x 1e6 (a 50 ms range reaches 50,000 s): a percentile beyond `range` is
  /// still reported within 1 % of the true value. max() is exact.
  DurationHistogram(double bin, double range);
  void add(double seconds);
  long count() const { return count_; }
  double max() const { return max_; }
  /// Upper edge of the bin holding quantile q in [0, 1] (0 when empty; never above
  /// max()), s.
  double percentile(double q) const;

 private:
  /// Upper edge of bin i, s.
  double upper_edge(std::size_t i) const;

  double bin_, range_;
  std::size_t linear_;  // bins of `bin_` seconds; the others grow by 1 % each
  std::vector<long> bins_;
  long count_ = 0;
  double max_ = 0.0;
};

}  // namespace aidrive::robot_io
