// Durations counted in fixed bins (no allocation after construction), for the
// percentiles of latencies that blocks report at the end of a run.
#pragma once

#include <vector>

namespace aidrive::ros_io {

class DurationHistogram {
 public:
  /// Bins of `bin` seconds up to `range`; longer durations land in the last bin
  /// (max() stays exact).
  DurationHistogram(double bin, double range);
  void add(double seconds);
  long count() const { return count_; }
  double max() const { return max_; }
  /// Upper edge of the bin holding quantile q in [0, 1] (0 when empty), s.
  double percentile(double q) const;

 private:
  double bin_;
  std::vector<long> bins_;
  long count_ = 0;
  double max_ = 0.0;
};

}  // namespace aidrive::ros_io
