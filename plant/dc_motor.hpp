// Brushed DC motors with a gearbox, one per channel (the Jackal has one per
// side). Continuous state: the armature currents i.
//   V   = clamp(d, -1, 1) V_bat                      (PWM duty d; an H-bridge cannot exceed 100 %)
//   L i' = V - R i - k N w                           (armature circuit, back-EMF k N w)
//   tau = k N i                                      (torque at the gearbox output)
// with w the gearbox output (wheel) speed and k the torque constant, equal to
// the back-EMF constant in SI units. Outputs depend only on the state, so the
// block is not direct feedthrough.
#pragma once

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace aidrive {

class DcMotor : public Block {
 public:
  explicit DcMotor(const Params& p);
  static BlockDoc doc();

  void infer_sizes(std::vector<int>& in, std::vector<int>& out) const override;
  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  int continuous_state_size() const override { return n_; }
  std::string continuous_state_name(int i) const override {
    return state_segment_name({{"current", n_}}, i);
  }
  bool feedthrough(int, int) const override { return false; }
  void output(const Context& c, std::span<Vector> y) override;
  void derivatives(const Context& c, VecMap dxc) override;
  bool has_jacobian() const override { return true; }
  void jacobian(const Context& c, BlockJacobian& J) override;

 private:
  std::string name_;
  double v_battery_, resistance_, inductance_, k_, gear_ratio_;
  int n_ = 0;
};

}  // namespace aidrive
