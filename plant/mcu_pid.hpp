// The Jackal MCU's wheel-speed PID, one loop per channel, running at its own
// rate (1 kHz on the robot) on full-rate encoder data, with output saturation
// and anti-windup by conditional integration (the integral freezes while the
// output is saturated and the error would drive it further into saturation).
// Derivative on the measurement (no kick on setpoint steps). At hit k:
//   e_k = r_k - y_k,  u_k = kp e_k + ki I_k - kd (y_k - y_{k-1}) f,  pwm_k = clamp(u_k, -limit,
//   limit) I_{k+1} = I_k + e_k / f   unless saturated in the direction of e_k
// Discrete state: [I (n), y_{k-1} (n), started (1)].
#pragma once

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace aidrive {

class McuPid : public Block {
 public:
  explicit McuPid(const Params& p);
  static BlockDoc doc();

  void infer_sizes(std::vector<int>& in, std::vector<int>& out) const override;
  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  int discrete_state_size() const override { return 2 * n_ + 1; }
  void output(const Context& c, std::span<Vector> y) override;
  void update(const Context& c, VecMap xd_next) override;
  std::string discrete_state_name(int i) const override {
    return state_segment_name({{"integral", n_}, {"last_speed", n_}, {"started", 1, true}}, i);
  }
  bool discrete_state_is_integer(int i) const override { return i == 2 * n_; }

 private:
  double unsaturated(const Context& c, int j) const;  ///< u_k of channel j

  std::string name_;
  double rate_, kp_, ki_, kd_, limit_;
  int n_ = 0;
};

}  // namespace aidrive
