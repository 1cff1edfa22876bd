#include "plant/ros/duration_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace aidrive::ros_io {

DurationHistogram::DurationHistogram(double bin, double range)
    : bin_(bin), bins_(static_cast<std::size_t>(std::ceil(range / bin)) + 1, 0) {}

void DurationHistogram::add(double seconds) {
  const double s = std::max(seconds, 0.0);
  const auto last = static_cast<double>(bins_.size() - 1);
  ++bins_[static_cast<std::size_t>(std::min(std::floor(s / bin_), last))];
  ++count_;
  max_ = std::max(max_, s);
}

double DurationHistogram::percentile(double q) const {
  if (count_ == 0) return 0.0;
  const double target = std::clamp(q, 0.0, 1.0) * static_cast<double>(count_);
  long seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (static_cast<double>(seen) >= target && seen > 0)
      return std::min(static_cast<double>(i + 1) * bin_, max_);
  }
  return max_;
}

}  // namespace aidrive::ros_io
