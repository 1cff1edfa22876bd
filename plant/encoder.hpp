// Wheel encoders read at their own rate (the Jackal publishes 20 Hz). At each
// hit the measured speed is either the sampled true speed (counts_per_rev = 0)
// or, like a real incremental encoder, the count difference over the last
// period: (floor(theta_k c / 2 pi) - floor(theta_{k-1} c / 2 pi)) 2 pi / (c h).
// Gaussian noise is added, and a latency of d samples delays the reading
// (a discrete ring of d readings). Discrete state: [last counts (n),
// ring (d n), ring head (1, only when d > 0)].
#pragma once

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"
#include "plant/sensor_noise.hpp"

namespace aidrive {

class Encoder : public Block {
 public:
  explicit Encoder(const Params& p);
  static BlockDoc doc();

  void infer_sizes(std::vector<int>& in, std::vector<int>& out) const override;
  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  int discrete_state_size() const override;
  bool feedthrough(int, int) const override { return latency_ == 0; }
  void start() override;
  void output(const Context& c, std::span<Vector> y) override;
  void update(const Context& c, VecMap xd_next) override;
  std::string discrete_state_name(int i) const override {
    return state_segment_name(
        {{"last_counts", n_}, {"ring", latency_ * n_}, {"head", latency_ > 0 ? 1 : 0, true}}, i);
  }
  /// Counts are integers (floor of the angle); the ring's head is an index.
  bool discrete_state_is_integer(int i) const override {
    return i < n_ || i == n_ + latency_ * n_;
  }

 private:
  double counts(double angle) const;

  std::string name_;
  double rate_, counts_per_rev_, noise_;
  int latency_;
  long seed_;
  int n_ = 0;
  Vector measured_;  ///< this hit's reading, computed in output(), stored by update()
  SensorNoise rng_;
};

}  // namespace aidrive
