// Exact time base for discrete sample times: every rate and offset becomes a
// rational number, and all hits are integer multiples of one common tick, so
// hits of different rates that coincide happen at the same instant and long
// runs do not drift.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace aidrive {

struct Rational {
  std::int64_t num = 0, den = 1;  ///< den > 0, reduced
};

/// Best rational approximation with denominator <= 1e6; throws InputError if
/// `x` is not within 1e-12 (relative) of it. `what` names the value in errors.
Rational to_rational(double x, const std::string& what);

/// A periodic schedule in ticks: hits at offset + k * period.
struct TickSchedule {
  std::int64_t period = 1, offset = 0;
  std::int64_t next_after(std::int64_t tick) const;  ///< first hit > tick
  bool hits(std::int64_t tick) const { return tick >= offset && (tick - offset) % period == 0; }
};

class TimeBase {
 public:
  /// `rates` in Hz and `offsets` in s, one per schedule.
  TimeBase(const std::vector<double>& rates, const std::vector<double>& offsets,
           const std::vector<std::string>& names);
  std::int64_t ticks_per_second() const { return per_second_; }
  const std::vector<TickSchedule>& schedules() const { return schedules_; }
  double seconds(std::int64_t tick) const {
    return static_cast<double>(tick) / static_cast<double>(per_second_);
  }
  /// Last tick at or before `t` seconds.
  std::int64_t floor_ticks(double t) const;

 private:
  std::int64_t per_second_ = 1;
  std::vector<TickSchedule> schedules_;
};

}  // namespace aidrive
