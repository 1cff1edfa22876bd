// Wheel-ground contacts of a skid-steer vehicle: one 2-D LuGre bristle model
// per wheel (longitudinal and lateral), so that static friction above kinetic
// friction (Stribeck) and the tyre's compliance make stick-slip emerge from the
// dynamics. Continuous state: bristle deflections z = [z_x, z_y] per wheel (m).
//
// For wheel i at (x_i, y_i) on side s_i, with the body twist (v_x, v_y, omega)
// and the side's wheel speed w, the slip of the tread against the ground is
//   s = (v_x - omega y_i - r w,  v_y + omega x_i)                (body frame)
// With M(|s|) = diag(mu_x(|s|), mu_y(|s|)) and mu_j(v) = mu_kj + (mu_sj - mu_kj)
// exp(-(v/v_s)^delta):
//   z_j' = s_j - sigma0_j |M s| / (N mu_j^2) z_j
//   F_j  = -(sigma0_j z_j + sigma1_j exp(-(|s|/v_d)^2) z_j' + sigma2_j s_j)
// In steady sliding F = -N M^2 s / |M s| - sigma2 s: the force on the friction
// ellipse (F_x/mu_x)^2 + (F_y/mu_y)^2 = N^2 that dissipates most (maximum
// dissipation), reduced to Coulomb friction mu_k N at high slip and rising
// to mu_s N near zero slip. The velocity-dependent sigma1 keeps the model
// passive (checked at construction, docs/plant.md). v_s may differ per axis
// ([longitudinal, lateral]; one number: the same for both).
// Normal load: N_i per wheel (a static front-rear split comes in through the
// positions and loads given), and with com_height h > 0 the lateral load transfer
// of a turn: the centripetal acceleration a_y = omega v_x at the height h of the
// centre of mass loads the outer wheels, N_i = N0_i - m h a_y y_i / sum_k y_k^2
// (the roll-moment balance sum_i (N_i - N0_i) y_i = -m h a_y of a rigid chassis
// without suspension; Wong, "Theory of Ground Vehicles", 4th ed., 2008, ch. 5 on
// lateral load transfer), each at least 5 % of N0_i (a wheel about to lift).
// Outputs: the wrench of the ground on the chassis and the load torque
// r sum(F_x) on each side's wheels. on_box: no contact (all forces zero).
#pragma once

#include <Eigen/Dense>

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace aidrive {

class WheelContact : public Block {
 public:
  explicit WheelContact(const Params& p);
  static BlockDoc doc();

  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  int continuous_state_size() const override { return 2 * wheels(); }
  /// [z_x, z_y] per wheel: "z_x[0]", "z_y[0]", "z_x[1]", ...
  std::string continuous_state_name(int i) const override {
    return (i % 2 == 0 ? "z_x[" : "z_y[") + std::to_string(i / 2) + "]";
  }
  bool feedthrough(int out, int in) const override;
  void output(const Context& c, std::span<Vector> y) override;
  void derivatives(const Context& c, VecMap dxc) override;
  bool has_jacobian() const override { return true; }
  void jacobian(const Context& c, BlockJacobian& J) override;

 private:
  int wheels() const { return static_cast<int>(positions_.rows()); }
  /// Slip, bristle rate and force of wheel i (no allocation).
  struct Patch {
    Eigen::Vector2d slip, zdot, force;
  };
  Patch patch(const Context& c, int i) const;
  /// Wheel i's partial derivatives of z' and F in its slip s and deflection z.
  struct PatchPartials {
    Eigen::Matrix2d zdot_s, zdot_z, force_s, force_z;
    Eigen::Vector2d zdot_n, force_n;  ///< in the normal load N_i
  };
  PatchPartials patch_partials(const Context& c, int i) const;
  // The small helpers of patch() are inline (defined in wheel_contact.cpp, their only user):
  // not inlined, their calls cost as much as their arithmetic in every RHS evaluation.
  /// exp(-(|s| / v_sj)^delta) of axis j.
  inline double stribeck(double speed, int j) const;
  /// mu_j(|s|) of both axes: one exp() when both have the same v_s (the usual one number).
  inline Eigen::Vector2d friction_coefficients(double speed) const;
  /// N_i with the lateral load transfer, and its partial derivatives in the twist.
  inline double normal_load(const Context& c, int i) const;
  Eigen::RowVector3d normal_load_partials(const Context& c, int i) const;

  std::string name_;
  Eigen::MatrixXd positions_;  ///< k x 2: x forward, y left, from the centre of mass
  Eigen::VectorXi sides_;      ///< k: index into wheel_speed
  Eigen::VectorXd normal_;     ///< k: normal load, N
  double radius_;
  Eigen::Vector2d mu_k_, mu_s_, sigma0_, sigma1_, sigma2_, stribeck_velocity_;
  double stribeck_exponent_, damping_velocity_;
  double transfer_ = 0.0;  ///< m h / sum_k y_k^2 of the lateral load transfer (0: none)
  bool on_box_;
  bool damped_;         ///< sigma1 or sigma2 > 0: the forces feed the slip through (feedthrough())
  bool same_stribeck_;  ///< v_s the same on both axes: one Stribeck curve
  int sides_count_ = 0;
  /// z' of every wheel as the last output() computed it (2k, sized at construction), which
  /// derivatives() reuses where the inputs are feedthrough (wheel_contact.cpp).
  Eigen::VectorXd zdot_;
};

}  // namespace aidrive
