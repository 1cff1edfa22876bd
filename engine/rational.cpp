#include "engine/rational.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numeric>

#include "engine/errors.hpp"

namespace aidrive {

Rational to_rational(double x, const std::string& what) {
  if (!std::isfinite(x) || x < 0 || x > 1e9)
    throw InputError(fmt::format("{} = {} is not a usable time value", what, x));
  // Continued fraction expansion, stopping at the first convergent that is exact.
  constexpr std::int64_t max_den = 1000000;
  std::int64_t h0 = 0, h1 = 1, k0 = 1, k1 = 0;
  double frac = x;
  for (int i = 0; i < 64; ++i) {
    double a_d = std::floor(frac);
    auto a = static_cast<std::int64_t>(a_d);
    std::int64_t h2 = a * h1 + h0, k2 = a * k1 + k0;
    if (k2 > max_den) break;
    h0 = h1, h1 = h2, k0 = k1, k1 = k2;
    double approx = static_cast<double>(h1) / static_cast<double>(k1);
    if (std::abs(approx - x) <= 1e-12 * std::max(1.0, std::abs(x))) return {h1, k1};
    if (frac - a_d < 1e-300) break;
    frac = 1.0 / (frac - a_d);
  }
  throw InputError(fmt::format(
      "{} = {} is not a rational number with a denominator of at most 1e6, so it has no "
      "exact time base",
      what, x));
}

std::int64_t TickSchedule::next_after(std::int64_t tick) const {
  if (tick < offset) return offset;
  return offset + ((tick - offset) / period + 1) * period;
}

namespace {
std::int64_t lcm_checked(std::int64_t a, std::int64_t b, const std::string& what) {
  std::int64_t g = std::gcd(a, b);
  __int128 l = static_cast<__int128>(a / g) * b;
  if (l > static_cast<__int128>(1000000000000))  // 1e12 ticks/s: int64 lasts 100 days
    throw InputError(fmt::format("{}: the rates have no common time base (tick too fine)", what));
  return static_cast<std::int64_t>(l);
}
}  // namespace

TimeBase::TimeBase(const std::vector<double>& rates, const std::vector<double>& offsets,
                   const std::vector<std::string>& names) {
  // rate p/q Hz has period q/p s; offset a/b s. A tick of 1/L s with L a common
  // multiple of every p and every b makes all periods and offsets integers.
  std::vector<Rational> r(rates.size()), o(rates.size());
  for (std::size_t i = 0; i < rates.size(); ++i) {
    r[i] = to_rational(rates[i], names[i] + " rate");
    if (r[i].num <= 0) throw InputError(fmt::format("{}: rate must be positive", names[i]));
    o[i] = to_rational(offsets[i], names[i] + " offset");
    per_second_ = lcm_checked(per_second_, r[i].num, names[i]);
    per_second_ = lcm_checked(per_second_, o[i].den, names[i]);
  }
  for (std::size_t i = 0; i < rates.size(); ++i) {
    TickSchedule s;
    s.period = r[i].den * (per_second_ / r[i].num);
    s.offset = o[i].num * (per_second_ / o[i].den);
    schedules_.push_back(s);
  }
}

std::int64_t TimeBase::floor_ticks(double t) const {
  double ticks = t * static_cast<double>(per_second_);
  return static_cast<std::int64_t>(std::floor(ticks + 1e-9 * std::max(1.0, ticks)));
}

}  // namespace aidrive
