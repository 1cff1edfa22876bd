// Drivetrain of each drive side: the motor rotor seen through the gearbox
// (inertia J_1 = N^2 J_rotor at the wheel axle) drives the two mechanically
// linked wheels of the side (one rigid inertia J_2) through a compliant
// transmission (gearbox, shafts and the front-rear link: stiffness k_s,
// damping c_s). The gearbox has viscous and smoothed Coulomb friction with a
// Stribeck peak: the breakaway torque tau_b >= tau_c falls to the Coulomb level
// over the Stribeck speed w_s (Armstrong-Helouvry, Dupont, Canudas de Wit 1994,
// "A survey of models, analysis tools and compensation methods for the control of
// machines with friction", Automatica 30(7), eq. for the static Stribeck curve). All
// speeds are at the wheel axle. Continuous state per side: the motor-side
// speed w_1, the wheel speed w_2, the transmission twist phi and the wheel
// angle theta (for the encoders):
//   J_1 w_1' = tau - b w_1 - tau_f(w_1) tanh(w_1 / w_c) - tau_s
//   tau_f(w) = tau_c + (tau_b - tau_c) exp(-(w / w_s)^2)     (stribeck_peak tau_b - tau_c)
//   J_2 w_2' = tau_s - tau_load,          tau_s = k_s phi + c_s (w_1 - w_2)
//   phi' = w_1 - w_2,                     theta' = w_2
// tau_load is the torque of the ground against the wheels (from the contact).
// The compliance is what lets stick-slip develop: a drive whose torque falls
// with speed (back-EMF) through a rigid shaft either sticks or slides steadily
// (docs/plant.md).
#pragma once

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace aidrive {

class Drivetrain : public Block {
 public:
  explicit Drivetrain(const Params& p);
  static BlockDoc doc();

  void infer_sizes(std::vector<int>& in, std::vector<int>& out) const override;
  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  int continuous_state_size() const override { return 4 * n_; }
  std::string continuous_state_name(int i) const override {
    return state_segment_name(
        {{"motor_speed", n_}, {"wheel_speed", n_}, {"twist", n_}, {"wheel_angle", n_}}, i);
  }
  bool feedthrough(int, int) const override { return false; }
  void output(const Context& c, std::span<Vector> y) override;
  void derivatives(const Context& c, VecMap dxc) override;
  bool has_jacobian() const override { return true; }
  void jacobian(const Context& c, BlockJacobian& J) override;

 private:
  std::string name_;
  /// tau_f(w) and d tau_f / dw (Stribeck level of the Coulomb term).
  double friction_level(double w) const;
  double friction_level_slope(double w) const;

  double motor_inertia_, wheel_inertia_, stiffness_, damping_, viscous_, coulomb_, coulomb_speed_;
  double peak_, stribeck_speed_;  ///< tau_b - tau_c, w_s
  int n_ = 0;
};

}  // namespace aidrive
