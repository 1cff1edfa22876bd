#include "blocks/generic/samples.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace aidrive {

BlockDoc Samples::doc() {
  return {"samples",
          "Outputs a signal given by samples: linear interpolation between them (or the latest "
          "sample with hold: true), the first and last sample held outside their times.",
          {{"times", "", "sample times t_k, s, strictly ascending"},
           {"values", "",
            "one row [v_1, ..., v_n] per sample time (a list of rows; a list of numbers is one "
            "value per sample)"},
           {"hold", "false", "true: hold the latest sample (zero-order hold) instead of "
                             "interpolating"}},
          {},
          {{"out", "n", "the signal; n = the length of a row of values"}}};
}

Samples::Samples(const Params& p) : hold_(p.boolean("hold", false)) {
  const Eigen::VectorXd t = p.vector("times");
  p.require(t.size() > 0, "times", "needs at least one sample");
  p.require(t.allFinite(), "times", "must be finite");
  for (Eigen::Index k = 1; k < t.size(); ++k)
    p.require(t[k] > t[k - 1], "times",
              fmt::format("must be strictly ascending (sample {} at {} after {})", k, t[k],
                          t[k - 1]));
  times_.assign(t.data(), t.data() + t.size());
  values_ = p.matrix("values");
  // A flat list of one value per sample arrives as one row: make it a column.
  if (values_.rows() == 1 && values_.cols() == t.size() && t.size() > 1)
    values_.transposeInPlace();
  p.require(values_.rows() == t.size(), "values",
            fmt::format("expected {} rows (one per sample time), got {}", t.size(),
                        values_.rows()));
  p.require(values_.allFinite(), "values", "must be finite");
  add_output("out", static_cast<int>(values_.cols()));
}

void Samples::output(const Context& c, std::span<Vector> y) {
  const double t = hold_ ? c.mode_time() : c.t;  // a hold jumps exactly at t_k (next_event)
  // k: the last sample at or before t (binary search, no allocation).
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  if (it == times_.begin()) {
    y[0] = values_.row(0).transpose();
    return;
  }
  const auto k = static_cast<Eigen::Index>(it - times_.begin()) - 1;
  if (hold_ || it == times_.end()) {
    y[0] = values_.row(k).transpose();
    return;
  }
  const double a = (t - times_[k]) / (times_[k + 1] - times_[k]);
  y[0] = ((1.0 - a) * values_.row(k) + a * values_.row(k + 1)).transpose();
}

double Samples::next_event(double t) const {
  if (!hold_) return std::numeric_limits<double>::infinity();
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  return it == times_.end() ? std::numeric_limits<double>::infinity() : *it;
}

}  // namespace aidrive
