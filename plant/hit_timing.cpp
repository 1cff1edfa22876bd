#include "plant/hit_timing.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "engine/errors.hpp"

namespace aidrive::robot_io {

namespace {

// Histograms: sensor age at the hits (10 us bins to 50 ms), hit -> send (1 us to 10 ms);
// beyond, bins 1 % wide (duration_histogram.hpp), so a slow stream reports its true p99.
constexpr double kAgeBin = 1e-5, kAgeRange = 0.05, kComputeBin = 1e-6, kComputeRange = 0.01;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double steady_seconds(Clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

std::string ms(double s) {
  return fmt::format("{:.3f} ms", s * 1e3);
}

}  // namespace

HitTiming::HitTiming(double rate)
    : rate_(rate), age_(kAgeBin, kAgeRange), compute_(kComputeBin, kComputeRange) {}

HitTiming::~HitTiming() {
  close_log();
}

void HitTiming::open_log(const std::string& path, const std::string& who) {
  log_ = std::fopen(path.c_str(), "w");
  if (!log_) throw RuntimeError(fmt::format("{}: cannot write timing_log '{}'", who, path));
  buffer_.resize(1 << 20);  // the loop writes into it without allocating
  std::setvbuf(log_, buffer_.data(), _IOFBF, buffer_.size());
  std::fprintf(log_, "t,hit,joint_states_arrival,joint_states_stamp,sent,w_L,w_R\n");
}

void HitTiming::hit(double t) {
  const auto now = Clock::now();
  hit_at_ = now;
  if (hits_++ == 0)
    wall_zero_ = now - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t));
  const double lateness = seconds(wall_zero_, now) - t;
  max_lateness_ = std::max(max_lateness_, lateness);
  if (lateness > 0.5 / rate_) ++late_;
}

void HitTiming::sent(double t, const SensorSample& s) {
  const auto sent_at = Clock::now();
  compute_.add(seconds(hit_at_, sent_at));
  if (log_)
    std::fprintf(log_, "%.17g,%.9f,%.9f,%.9f,%.9f,%.17g,%.17g\n", t, steady_seconds(hit_at_),
                 steady_seconds(s.joint_states_at), s.joint_states_stamp,
                 steady_seconds(sent_at), s.wheels[0], s.wheels[1]);
}

void HitTiming::close_log() {
  if (log_) std::fclose(log_);
  log_ = nullptr;
}

std::vector<std::string> HitTiming::report(const std::string& topic, const std::string& verb) const {
  return {fmt::format("age of {} at the hits: p50 {}, p99 {}, max {}; hit to {}: p50 {}, p99 {}, "
                      "max {}",
                      topic, ms(age_.percentile(0.5)), ms(age_.percentile(0.99)), ms(age_.max()),
                      verb, ms(compute_.percentile(0.5)), ms(compute_.percentile(0.99)),
                      ms(compute_.max())),
          fmt::format("timing: {} hits at {} Hz, {} later than half a period, max lateness {}",
                      hits_, rate_, late_, ms(max_lateness_))};
}

}  // namespace aidrive::robot_io
