// Seeded Gaussian noise for the sensor blocks. Each noisy block owns one and
// resets it in start(), so the same seed gives the same log on every run; the
// `stream` number keeps the encoder and IMU streams of one seed independent.
#pragma once

#include <cstdint>
#include <random>

namespace aidrive {

class SensorNoise {
 public:
  void reset(std::uint64_t seed, std::uint32_t stream) {
    std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                      stream};
    rng_.seed(seq);
    normal_.reset();
  }
  /// One draw of N(0, sigma^2); no draw (and no stream advance) when sigma is 0.
  double operator()(double sigma) { return sigma > 0.0 ? sigma * normal_(rng_) : 0.0; }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
};

}  // namespace aidrive
