#include "plant/wheel_contact.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "plant/sizes.hpp"

namespace aidrive {

namespace {
enum In { kWheelSpeed, kTwist };
enum Out { kWrench, kLoad, kEnergy };
constexpr double kLiftFloor = 0.05;  // a wheel keeps this share of its static load

Eigen::Vector2d pair(const Params& p, const std::string& name) {
  Eigen::VectorXd v = p.vector(name);
  if (p.broadcasts(name)) return Eigen::Vector2d::Constant(v[0]);
  p.require(v.size() == 2, name, "expected a number or [longitudinal, lateral]");
  return v;
}
}  // namespace

BlockDoc WheelContact::doc() {
  return {
      "wheel_contact",
      "wheel-ground contacts of a skid-steer vehicle: 2-D LuGre bristles with Stribeck "
      "friction (stick-slip), wrench on the chassis and load torque per side",
      {{"wheel_positions", "",
        "k x 2 matrix: [x forward, y left] of each contact patch from the "
        "centre of mass, m"},
       {"wheel_sides", "", "k side indices: which wheel_speed element drives each wheel"},
       {"wheel_radius", "", "r, m"},
       {"normal_load", "", "N per wheel (a number for all, or k numbers), newton"},
       {"mu_kinetic", "", "[longitudinal, lateral] kinetic friction coefficients mu_k"},
       {"mu_static", "", "[longitudinal, lateral] static friction coefficients mu_s >= mu_k"},
       {"stribeck_velocity", "",
        "v_s, m/s: slip speed of the static-to-kinetic transition (a number, or "
        "[longitudinal, lateral])"},
       {"bristle_stiffness", "", "sigma0 [longitudinal, lateral], N/m: tyre compliance"},
       {"bristle_damping", "", "sigma1 [longitudinal, lateral], N s/m: bristle damping at stick"},
       {"damping_velocity", "", "v_d, m/s: slip speed over which sigma1 fades (passivity)"},
       {"slip_viscous", "0", "sigma2 [longitudinal, lateral], N s/m: viscous slip friction"},
       {"com_height", "0",
        "h, m: height of the centre of mass for the lateral load transfer of a turn "
        "(0: none, the normal loads stay as given)"},
       {"mass", "0", "m, kg: the vehicle's mass for the load transfer (needed when com_height > 0)"},
       {"on_box", "false", "wheels suspended: no ground contact, every force zero"}},
      {{"wheel_speed", "max(wheel_sides)+1", "wheel speed per side, rad/s"},
       {"twist", "3", "body velocity [v_x, v_y, omega] (body frame), m/s, rad/s"}},
      {{"wrench", "3", "ground on chassis [F_x, F_y, M_z] (body frame), N, N m"},
       {"load", "max(wheel_sides)+1", "ground torque against the wheels of each side, N m"},
       {"energy", "1", "elastic energy of the bristles sum sigma0 z^2 / 2, J"}}};
}

WheelContact::WheelContact(const Params& p)
    : name_(p.block()),
      positions_(p.matrix("wheel_positions")),
      radius_(p.number("wheel_radius")),
      mu_k_(pair(p, "mu_kinetic")),
      mu_s_(pair(p, "mu_static")),
      sigma0_(pair(p, "bristle_stiffness")),
      sigma1_(pair(p, "bristle_damping")),
      sigma2_(p.has("slip_viscous") ? pair(p, "slip_viscous") : Eigen::Vector2d::Zero()),
      stribeck_velocity_(pair(p, "stribeck_velocity")),
      stribeck_exponent_(p.number("stribeck_exponent")),
      damping_velocity_(p.number("damping_velocity")),
      on_box_(p.boolean("on_box", false)),
      damped_((sigma1_.array() > 0).any() || (sigma2_.array() > 0).any()),
      same_stribeck_(stribeck_velocity_[0] == stribeck_velocity_[1]) {
  const int k = static_cast<int>(positions_.rows());
  p.require(positions_.cols() == 2 && k > 0, "wheel_positions", "expected rows of [x, y]");
  Eigen::VectorXd sides = p.vector("wheel_sides");
  p.require(sides.size() == k, "wheel_sides", fmt::format("expected {} side indices", k));
  sides_.resize(k);
  for (int i = 0; i < k; ++i) {
    p.require(sides[i] >= 0 && sides[i] == std::floor(sides[i]), "wheel_sides",
              "expected non-negative integers");
    sides_[i] = static_cast<int>(sides[i]);
  }
  sides_count_ = sides_.maxCoeff() + 1;
  Eigen::VectorXd normal = p.vector("normal_load");
  p.require(p.broadcasts("normal_load") || normal.size() == k, "normal_load",
            fmt::format("expected a number or a list of {}", k));
  normal_ = p.broadcasts("normal_load") ? Eigen::VectorXd::Constant(k, normal[0]) : normal;
  p.require((normal_.array() > 0).all(), "normal_load", "must be positive");
  p.require(radius_ > 0, "wheel_radius", "must be positive");
  p.require((mu_k_.array() > 0).all(), "mu_kinetic", "must be positive");
  p.require((mu_s_.array() >= mu_k_.array()).all(), "mu_static",
            "must be at least mu_kinetic (static friction exceeds kinetic friction)");
  p.require((stribeck_velocity_.array() > 0).all(), "stribeck_velocity", "must be positive");
  p.require(stribeck_exponent_ > 0, "stribeck_exponent", "must be positive");
  p.require((sigma0_.array() > 0).all(), "bristle_stiffness", "must be positive");
  p.require((sigma1_.array() >= 0).all(), "bristle_damping", "must not be negative");
  p.require((sigma2_.array() >= 0).all(), "slip_viscous", "must not be negative");
  p.require(damping_velocity_ > 0, "damping_velocity", "must be positive");
  // Passivity: the friction element dissipates power P = F.s - d/dt(sigma0 z^2/2) >= 0 if
  // sigma1_j(|s|) |M s| <= 4 N mu_j(|s|)^2 (docs/plant.md). With
  // max_v exp(-(v/v_d)^2) v = v_d / sqrt(2e) and |M s| <= max(mu_s) |s|, it suffices that
  // sigma1_j v_d max(mu_s) / sqrt(2e) <= 4 min(N) mu_kj^2.
  const double worst = damping_velocity_ * mu_s_.maxCoeff() / std::sqrt(2.0 * std::exp(1.0));
  for (int j = 0; j < 2; ++j) {
    const double bound = 4.0 * normal_.minCoeff() * mu_k_[j] * mu_k_[j] / worst;
    p.require(sigma1_[j] <= bound, "bristle_damping",
              fmt::format("{} exceeds {:.4g}: the contact would not be passive (it could create "
                          "energy); lower it or damping_velocity",
                          sigma1_[j], bound));
  }
  const double height = p.number("com_height", 0.0), mass = p.number("mass", 0.0);
  p.require(height >= 0, "com_height", "must not be negative");
  if (height > 0) {
    p.require(mass > 0, "mass", "must be positive when com_height is (the load transfer needs it)");
    const double sum_y2 = positions_.col(1).squaredNorm();
    p.require(sum_y2 > 0, "com_height", "needs wheels off the centre line (y != 0)");
    transfer_ = mass * height / sum_y2;
  }
  zdot_ = Eigen::VectorXd::Zero(2 * k);
  add_input("wheel_speed", sides_count_);
  add_input("twist", 3);
  add_output("wrench", 3);
  add_output("load", sides_count_);
  add_output("energy", 1);
}

void WheelContact::configure(const std::vector<int>&, const std::vector<int>&) {}

bool WheelContact::feedthrough(int out, int) const {
  // The forces see the slip through sigma1 z' and sigma2 s; the stored energy does not.
  return out != kEnergy && !on_box_ && damped_;
}

WheelContact::Patch WheelContact::patch(const Context& c, int i) const {
  const Vector& w = c.u(kWheelSpeed);
  const Vector& twist = c.u(kTwist);
  const double x = positions_(i, 0), y = positions_(i, 1);
  Patch out;
  out.slip = {twist[0] - twist[2] * y - radius_ * w[sides_[i]], twist[1] + twist[2] * x};
  const Eigen::Vector2d z = c.xc.segment<2>(2 * i);
  const double speed = out.slip.norm();
  const Eigen::Vector2d mu = friction_coefficients(speed);
  const double m_slip = mu.cwiseProduct(out.slip).norm();  // |M s|
  const double load = normal_load(c, i);
  const double q = speed / damping_velocity_;
  const double fade = std::exp(-q * q);
  for (int j = 0; j < 2; ++j) {
    const double alpha = sigma0_[j] * m_slip / (load * mu[j] * mu[j]);
    out.zdot[j] = out.slip[j] - alpha * z[j];  // z' = s - sigma0 |M s| / (N mu^2) z
    out.force[j] =
        -(sigma0_[j] * z[j] + sigma1_[j] * fade * out.zdot[j] + sigma2_[j] * out.slip[j]);
  }
  return out;
}

inline double WheelContact::stribeck(double speed, int j) const {
  const double u = speed / stribeck_velocity_[j];
  // exp(-u^delta), the usual Gaussian shape without pow()
  return std::exp(stribeck_exponent_ == 2.0 ? -u * u : -std::pow(u, stribeck_exponent_));
}

// mu_j(|s|) = mu_kj + (mu_sj - mu_kj) exp(-(|s|/v_sj)^delta); with the same v_s on both axes
// their Stribeck curves are the same number, computed once.
inline Eigen::Vector2d WheelContact::friction_coefficients(double speed) const {
  const double st0 = stribeck(speed, 0);
  const double st1 = same_stribeck_ ? st0 : stribeck(speed, 1);
  return {mu_k_[0] + (mu_s_[0] - mu_k_[0]) * st0, mu_k_[1] + (mu_s_[1] - mu_k_[1]) * st1};
}

// N_i = N0_i - (m h / sum y^2) a_y y_i with a_y = omega v_x, at least 5 % of N0_i.
inline double WheelContact::normal_load(const Context& c, int i) const {
  if (transfer_ == 0.0) return normal_[i];
  const Vector& twist = c.u(kTwist);
  const double n = normal_[i] - transfer_ * twist[2] * twist[0] * positions_(i, 1);
  return std::max(n, kLiftFloor * normal_[i]);
}

// dN_i / d[v_x, v_y, omega]; zero where the floor holds it.
Eigen::RowVector3d WheelContact::normal_load_partials(const Context& c, int i) const {
  const Vector& twist = c.u(kTwist);
  const double y = positions_(i, 1);
  if (transfer_ == 0.0 ||
      normal_[i] - transfer_ * twist[2] * twist[0] * y < kLiftFloor * normal_[i])
    return Eigen::RowVector3d::Zero();
  return {-transfer_ * twist[2] * y, 0.0, -transfer_ * twist[0] * y};
}

// The derivatives of patch() by the chain rule. |s| has a corner at zero
// slip; there the derivatives of |s|, mu(|s|) and |M s| are taken as zero (their
// value along s = 0, the symmetric choice).
WheelContact::PatchPartials WheelContact::patch_partials(const Context& c, int i) const {
  const Vector& w = c.u(kWheelSpeed);
  const Vector& twist = c.u(kTwist);
  const double x = positions_(i, 0), y = positions_(i, 1);
  const Eigen::Vector2d s(twist[0] - twist[2] * y - radius_ * w[sides_[i]],
                          twist[1] + twist[2] * x);
  const Eigen::Vector2d z = c.xc.segment<2>(2 * i);
  const double speed = s.norm();
  const Eigen::RowVector2d dspeed =
      speed > 0 ? Eigen::RowVector2d(s.transpose() / speed) : Eigen::RowVector2d::Zero();
  const double delta = stribeck_exponent_;
  Eigen::Vector2d mu;
  Eigen::Matrix2d dmu;  // dmu_j/ds_k
  for (int j = 0; j < 2; ++j) {
    const double u = speed / stribeck_velocity_[j];
    const double ud = delta == 2.0 ? u * u : std::pow(u, delta);
    const double st = std::exp(-ud);
    // d exp(-u^delta)/d|s| = -delta u^(delta - 1) exp(-u^delta) / v_s
    const double dst = speed > 0 ? -delta * ud / u * st / stribeck_velocity_[j] : 0.0;
    mu[j] = mu_k_[j] + (mu_s_[j] - mu_k_[j]) * st;
    dmu.row(j) = (mu_s_[j] - mu_k_[j]) * (dst * dspeed);
  }
  const double load = normal_load(c, i);
  const Eigen::Vector2d ms = mu.cwiseProduct(s);                        // M s
  const double m_slip = ms.norm();
  Eigen::Matrix2d dms = s.asDiagonal() * dmu;  // d(M s)_j/ds_k = dmu_j/ds_k s_j + mu_j
  dms.diagonal() += mu;
  const Eigen::RowVector2d dm_slip =
      m_slip > 0 ? Eigen::RowVector2d(ms.transpose() * dms / m_slip) : Eigen::RowVector2d::Zero();
  const double q = speed / damping_velocity_, fade = std::exp(-q * q);
  const Eigen::RowVector2d dfade = -2.0 * q / damping_velocity_ * fade * dspeed;
  PatchPartials d;
  d.zdot_z.setZero();
  d.force_z.setZero();
  for (int j = 0; j < 2; ++j) {
    const double mj = mu[j], k = sigma0_[j] / load;
    const double alpha = k * m_slip / (mj * mj);
    const Eigen::RowVector2d dalpha = k * (dm_slip / (mj * mj) - 2.0 * m_slip * dmu.row(j) / (mj * mj * mj));
    const double zdot = s[j] - alpha * z[j];
    const Eigen::RowVector2d e = Eigen::RowVector2d::Unit(j);
    d.zdot_s.row(j) = e - z[j] * dalpha;
    d.zdot_z(j, j) = -alpha;
    d.force_s.row(j) = -(sigma1_[j] * (zdot * dfade + fade * d.zdot_s.row(j)) + sigma2_[j] * e);
    d.force_z(j, j) = -(sigma0_[j] + sigma1_[j] * fade * d.zdot_z(j, j));
    d.zdot_n[j] = alpha * z[j] / load;  // d alpha/dN = -alpha/N
    d.force_n[j] = -sigma1_[j] * fade * d.zdot_n[j];
  }
  return d;
}

void WheelContact::output(const Context& c, std::span<Vector> y) {
  y[kWrench].setZero();
  y[kLoad].setZero();
  double energy = 0.0;
  for (int i = 0; i < wheels(); ++i) {
    const Eigen::Vector2d z = c.xc.segment<2>(2 * i);
    energy += 0.5 * sigma0_.dot(z.cwiseProduct(z));
    if (on_box_) continue;
    const Patch pt = patch(c, i);
    zdot_.segment<2>(2 * i) = pt.zdot;  // for derivatives()
    y[kWrench][0] += pt.force[0];
    y[kWrench][1] += pt.force[1];
    y[kWrench][2] +=
        positions_(i, 0) * pt.force[1] - positions_(i, 1) * pt.force[0];  // M = x F_y - y F_x
    y[kLoad][sides_[i]] += radius_ * pt.force[0];  // ground force at the tread, r below the axle
  }
  y[kEnergy][0] = energy;
}

// z' of every wheel. patch() reads the state and both inputs, wheel_speed and twist. The
// engine calls output() before derivatives() with the same t and state, but it guarantees
// only the feedthrough inputs complete at output() (engine/block.hpp, "Ordering
// guarantee"): a non-feedthrough input may be written by a block later in the order, after
// this output() and before this derivatives(). So the z' that output() kept is reused only
// where both inputs are feedthrough (damped and on the ground, feedthrough()): then they
// were complete at output() and nothing changes them before derivatives(), and the kept z'
// is the very same computation at the same state and inputs (bit-identical). Undamped,
// the inputs may have changed since output() (in the undamped jackal_sim they do: reusing
// there changes its log): z' is computed again from the current ones. On the box there is
// no contact and z' is zero.
void WheelContact::derivatives(const Context& c, VecMap dxc) {
  if (on_box_) {
    dxc.setZero();
    return;
  }
  if (damped_) {
    dxc = zdot_;
    return;
  }
  for (int i = 0; i < wheels(); ++i) dxc.segment<2>(2 * i) = patch(c, i).zdot;
}

// The partial derivatives of output() and derivatives(): per wheel, those of
// patch_partials() mapped through ds/d twist, ds/d w and the sums of the wrench.
void WheelContact::jacobian(const Context& c, BlockJacobian& J) {
  for (int i = 0; i < wheels(); ++i) {
    const Eigen::Vector2d z = c.xc.segment<2>(2 * i);
    J.dy_dx[kEnergy].block<1, 2>(0, 2 * i) = sigma0_.cwiseProduct(z).transpose();
    if (on_box_) continue;
    const double x = positions_(i, 0), y = positions_(i, 1);
    const int side = sides_[i];
    const PatchPartials d = patch_partials(c, i);
    Eigen::Matrix<double, 2, 3> s_twist;  // ds/d twist
    s_twist << 1, 0, -y, 0, 1, x;
    const Eigen::Vector2d s_w(-radius_, 0.0);  // ds/d w_side
    Eigen::Matrix<double, 3, 2> sum;            // wrench += sum F (M = x F_y - y F_x)
    sum << 1, 0, 0, 1, -y, x;
    J.dx_dx.block<2, 2>(2 * i, 2 * i) = d.zdot_z;
    J.dx_du[kTwist].middleRows<2>(2 * i) = d.zdot_s * s_twist;
    J.dx_du[kWheelSpeed].block<2, 1>(2 * i, side) = d.zdot_s * s_w;
    J.dy_dx[kWrench].middleCols<2>(2 * i) += sum * d.force_z;
    J.dy_du_of(kWrench, kTwist) += sum * d.force_s * s_twist;
    J.dy_du_of(kWrench, kWheelSpeed).col(side) += sum * d.force_s * s_w;
    J.dy_dx[kLoad].block<1, 2>(side, 2 * i) += radius_ * d.force_z.row(0);
    J.dy_du_of(kLoad, kTwist).row(side) += radius_ * d.force_s.row(0) * s_twist;
    J.dy_du_of(kLoad, kWheelSpeed)(side, side) += radius_ * d.force_s.row(0).dot(s_w);
    if (transfer_ == 0.0) continue;
    const Eigen::RowVector3d n_twist = normal_load_partials(c, i);  // the load transfer
    J.dx_du[kTwist].middleRows<2>(2 * i) += d.zdot_n * n_twist;
    J.dy_du_of(kWrench, kTwist) += sum * d.force_n * n_twist;
    J.dy_du_of(kLoad, kTwist).row(side) += radius_ * d.force_n[0] * n_twist;
  }
}

}  // namespace aidrive
