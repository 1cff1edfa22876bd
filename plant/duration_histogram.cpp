#include "plant/duration_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace aidrive::robot_io {

namespace {
constexpr double kGrowth = 1.01;  // each bin beyond the range is 1 % wider than the last edge
constexpr double kSpan = 1e6;     // the growing bins reach range x kSpan
}  // namespace

DurationHistogram::DurationHistogram(double bin, double range)
    : bin_(bin),
      range_(range),
      linear_(static_cast<std::size_t>(std::ceil(range / bin))),
      bins_(linear_ + static_cast<std::size_t>(std::ceil(std::log(kSpan) / std::log(kGrowth))) +
                1,
            0) {}

double DurationHistogram::upper_edge(std::size_t i) const {
  if (i < linear_) return static_cast<double>(i + 1) * bin_;
  return range_ * std::pow(kGrowth, static_cast<double>(i + 1 - linear_));
}

void DurationHistogram::add(double seconds) {
  const double s = std::max(seconds, 0.0);
  const auto last = bins_.size() - 1;
  std::size_t i;
  if (s < range_) {
    i = std::min(static_cast<std::size_t>(s / bin_), linear_ - 1);
  } else {
    // Bin k beyond the range covers [range g^k, range g^(k+1)).
    const double k = std::floor(std::log(s / range_) / std::log(kGrowth));
    i = std::min(linear_ + static_cast<std::size_t>(std::max(k, 0.0)), last);
  }
  ++bins_[i];
  ++count_;
  max_ = std::max(max_, s);
}

double DurationHistogram::percentile(double q) const {
  if (count_ == 0) return 0.0;
  const double target = std::clamp(q, 0.0, 1.0) * static_cast<double>(count_);
  long seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (static_cast<double>(seen) >= target && seen > 0) return std::min(upper_edge(i), max_);
  }
  return max_;
}

}  // namespace aidrive::robot_io
