// Planar rigid chassis. Continuous state: pose (x, y, heading psi) in the
// world frame and the twist (v_x, v_y, omega) in the body frame.
//   x' = v_x cos psi - v_y sin psi,   y' = v_x sin psi + v_y cos psi,   psi' = omega
//   v_x' = F_x / m + omega v_y,   v_y' = F_y / m - omega v_x,   omega' = M_z / I
// Outputs depend on the state only (no direct feedthrough); an accelerometer
// reads the specific force F / m (jackal_sim scales the wrench with a gain).
#pragma once

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace aidrive {

class PlanarChassis : public Block {
 public:
  explicit PlanarChassis(const Params& p);
  static BlockDoc doc();

  int continuous_state_size() const override { return 6; }
  std::string continuous_state_name(int i) const override {
    static const char* const names[] = {"x", "y", "psi", "v_x", "v_y", "omega"};
    return i >= 0 && i < 6 ? names[i] : "";
  }
  bool feedthrough(int, int) const override { return false; }
  void output(const Context& c, std::span<Vector> y) override;
  void derivatives(const Context& c, VecMap dxc) override;
  bool has_jacobian() const override { return true; }
  void jacobian(const Context& c, BlockJacobian& J) override;

 private:
  double mass_, yaw_inertia_;
};

}  // namespace aidrive
