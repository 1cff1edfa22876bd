#include "analysis/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aidrive::metrics {

namespace {
// Index of the first sample with t >= t0.
std::size_t first_at(Series t, double t0) {
  return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t0 - 1e-12) - t.begin());
}
}  // namespace

double mean(Series t, Series y, double t0, double t1) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = first_at(t, t0); k < t.size() && t[k] <= t1 + 1e-12; ++k, ++n) sum += y[k];
  return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

double rms_deviation(Series t, Series y, double t0, double t1) {
  const double m = mean(t, y, t0, t1);
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = first_at(t, t0); k < t.size() && t[k] <= t1 + 1e-12; ++k, ++n)
    sum += (y[k] - m) * (y[k] - m);
  return n ? std::sqrt(sum / static_cast<double>(n)) : std::numeric_limits<double>::quiet_NaN();
}

double peak_abs(Series t, Series y, double t0, double t1) {
  double p = 0;
  for (std::size_t k = first_at(t, t0); k < t.size() && t[k] <= t1 + 1e-12; ++k)
    p = std::max(p, std::abs(y[k]));
  return p;
}

double integral_error(Series t, Series y, Series r, double t0, double t1, Integral kind) {
  auto integrand = [&](std::size_t k) {
    const double e = y[k] - r[k];
    switch (kind) {
      case Integral::iae: return std::abs(e);
      case Integral::ise: return e * e;
      case Integral::itae: return (t[k] - t0) * std::abs(e);
    }
    return 0.0;
  };
  double sum = 0;
  for (std::size_t k = first_at(t, t0); k + 1 < t.size() && t[k + 1] <= t1 + 1e-12; ++k)
    sum += 0.5 * (integrand(k) + integrand(k + 1)) * (t[k + 1] - t[k]);
  return sum;
}

std::optional<double> rise_time(Series t, Series y, double t_step, double target) {
  const std::size_t k0 = first_at(t, t_step);
  if (k0 >= t.size()) return std::nullopt;
  const double lo = y[k0], span = target - lo;
  if (span == 0) return 0.0;
  std::optional<double> t10, t90;
  for (std::size_t k = k0; k < t.size(); ++k) {
    const double frac = (y[k] - lo) / span;
    if (!t10 && frac >= 0.1) t10 = t[k];
    if (!t90 && frac >= 0.9) {
      t90 = t[k];
      break;
    }
  }
  if (!t10 || !t90) return std::nullopt;
  return *t90 - *t10;
}

std::optional<double> settling_time(Series t, Series y, double t_step, double target, double band) {
  const std::size_t k0 = first_at(t, t_step);
  if (k0 >= t.size()) return std::nullopt;
  const double tol = band * std::max(std::abs(target - y[k0]), 1e-12);
  // Walk back from the end to the last sample outside the band.
  std::size_t k = t.size();
  while (k > k0 && std::abs(y[k - 1] - target) <= tol) --k;
  if (k == t.size()) return std::nullopt;  // outside the band at the end of the log
  return (k == k0 ? t[k0] : t[k]) - t_step;
}

double overshoot_percent(Series t, Series y, double t_step, double target) {
  const std::size_t k0 = first_at(t, t_step);
  if (k0 >= t.size()) return 0;
  const double span = target - y[k0];
  if (span == 0) return 0;
  double worst = 0;
  for (std::size_t k = k0; k < t.size(); ++k) worst = std::max(worst, (y[k] - target) / span);
  return 100 * worst;
}

bool bounded(Series y, double bound) {
  return std::all_of(y.begin(), y.end(),
                     [&](double v) { return std::isfinite(v) && std::abs(v) <= bound; });
}

}  // namespace aidrive::metrics
