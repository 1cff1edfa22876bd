#include "plant/encoder.hpp"

#include <cmath>
#include <numbers>

#include "plant/sizes.hpp"

namespace aidrive {

namespace {
enum In { kAngle, kSpeed };
enum Out { kMeasured };
constexpr std::uint32_t kNoiseStream = 1;  // distinct from the IMU's stream
}  // namespace

BlockDoc Encoder::doc() {
  return {
      "encoder",
      "wheel encoders sampled at `rate`: optional count quantization, Gaussian noise, latency",
      {{"rate", "", "Hz"},
       {"counts_per_rev", "0", "counts per wheel revolution; 0 = report the sampled true speed"},
       {"noise", "0", "standard deviation of additive Gaussian noise, rad/s"},
       {"latency", "0", "delay in samples (integer >= 0)"},
       {"seed", "0", "noise seed (integer)"}},
      {{"angle", "n", "wheel angle, rad (used when counts_per_rev > 0)"},
       {"speed", "n", "true wheel speed, rad/s"}},
      {{"speed", "n", "measured wheel speed, rad/s, held between samples"}}};
}

Encoder::Encoder(const Params& p)
    : name_(p.block()),
      rate_(p.number("rate")),
      counts_per_rev_(p.number("counts_per_rev", 0.0)),
      noise_(p.number("noise", 0.0)),
      latency_(p.integer("latency", 0)),
      seed_(p.integer("seed", 0)) {
  p.require(rate_ > 0, "rate", "must be positive");
  p.require(counts_per_rev_ >= 0, "counts_per_rev", "must not be negative");
  p.require(noise_ >= 0, "noise", "must not be negative");
  p.require(latency_ >= 0, "latency", "must not be negative");
  set_sample_time(SampleTime::discrete(rate_));
  add_input("angle");
  add_input("speed");
  add_output("speed");
}

void Encoder::infer_sizes(std::vector<int>& in, std::vector<int>& out) const {
  unify_sizes(in, out, {kAngle, kSpeed}, {kMeasured});
}

void Encoder::configure(const std::vector<int>& in, const std::vector<int>& out) {
  n_ = in[kSpeed];
  check_port_size(name_, "encoder", "angle", in[kAngle], n_);
  check_port_size(name_, "encoder", "speed (output)", out[kMeasured], n_);
  measured_ = Vector::Zero(n_);
}

int Encoder::discrete_state_size() const {
  return n_ + latency_ * n_ + (latency_ > 0 ? 1 : 0);
}

void Encoder::start() {
  rng_.reset(static_cast<std::uint64_t>(seed_), kNoiseStream);
}

double Encoder::counts(double angle) const {
  return std::floor(angle * counts_per_rev_ / (2.0 * std::numbers::pi));
}

void Encoder::output(const Context& c, std::span<Vector> y) {
  const Vector& angle = c.u(kAngle);
  const Vector& speed = c.u(kSpeed);
  for (int j = 0; j < n_; ++j) {
    const double true_reading = counts_per_rev_ > 0 ? (counts(angle[j]) - c.xd[j]) * 2.0 *
                                                          std::numbers::pi / counts_per_rev_ * rate_
                                                    : speed[j];
    measured_[j] = true_reading + rng_(noise_);
  }
  if (latency_ == 0) {
    y[kMeasured] = measured_;
    return;
  }
  const int head = static_cast<int>(c.xd[n_ + latency_ * n_]);
  y[kMeasured] = c.xd.segment(n_ + head * n_, n_);  // reading from `latency` samples ago
}

void Encoder::update(const Context& c, VecMap xd_next) {
  const Vector& angle = c.u(kAngle);
  for (int j = 0; j < n_; ++j) xd_next[j] = counts(angle[j]);
  if (latency_ == 0) return;
  const int head = static_cast<int>(c.xd[n_ + latency_ * n_]);
  xd_next.segment(n_ + head * n_, n_) = measured_;
  xd_next[n_ + latency_ * n_] = (head + 1) % latency_;
}

}  // namespace aidrive
