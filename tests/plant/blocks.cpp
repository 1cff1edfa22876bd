// Unit tests of the plant blocks, called directly (no diagram, no solver).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "engine/errors.hpp"
#include "plant/dc_motor.hpp"
#include "plant/diff_drive.hpp"
#include "plant/drivetrain.hpp"
#include "plant/encoder.hpp"
#include "plant/imu.hpp"
#include "plant/mcu_pid.hpp"
#include "plant/planar_chassis.hpp"
#include "plant/wheel_contact.hpp"
#include "tests/plant/harness.hpp"
#include "tests/support/jacobian_check.hpp"

using namespace aidrive;
using namespace aidrive::test;
using Catch::Matchers::Contains;

namespace {

Params motor_params() {
  return params("dc_motor", {{"battery_voltage", num(24)},
                             {"resistance", num(0.5)},
                             {"inductance", num(1e-3)},
                             {"torque_constant", num(0.05)},
                             {"gear_ratio", num(20)}});
}

Params contact_params(bool on_box = false) {
  Eigen::MatrixXd positions(2, 2);
  positions << 0.1, 0.2, -0.1, -0.2;
  return params("wheel_contact", {{"wheel_positions", Value::matrix(positions)},
                                  {"wheel_sides", vec({0, 1})},
                                  {"wheel_radius", num(0.1)},
                                  {"normal_load", num(40)},
                                  {"mu_kinetic", vec({0.5, 0.6})},
                                  {"mu_static", vec({0.7, 0.8})},
                                  {"stribeck_velocity", num(0.01)},
                                  {"stribeck_exponent", num(2)},
                                  {"bristle_stiffness", vec({1e5, 2e5})},
                                  {"bristle_damping", vec({100, 100})},
                                  {"damping_velocity", num(0.05)},
                                  {"on_box", Value::boolean(on_box)}});
}

}  // namespace

TEST_CASE("dc_motor: armature circuit with back-EMF, clamped PWM and torque through the gearbox",
          "[plant]") {
  BlockHarness m(std::make_unique<DcMotor>(motor_params()), {2, 2});
  REQUIRE(m.xc.size() == 2);
  m.inputs[0] << 0.5, 2.0;  // the second duty is beyond full voltage
  m.inputs[1] << 0.0, 1.0;  // wheel speeds
  m.xc << 3.0, -1.0;
  const Vector& di = m.derivatives();
  const double kN = 0.05 * 20;
  CHECK(di[0] == Approx((0.5 * 24 - 0.5 * 3.0 - kN * 0.0) / 1e-3));
  CHECK(di[1] == Approx((1.0 * 24 - 0.5 * -1.0 - kN * 1.0) / 1e-3));  // duty clamped to 1
  m.output();
  CHECK(m.outputs[0][0] == Approx(kN * 3.0));
  CHECK(m.outputs[1][1] == Approx(-1.0));
  CHECK(m.outputs[2][0] == Approx(0.5 * 1e-3 * (9.0 + 1.0)));
  CHECK_FALSE(m.block->feedthrough(0, 0));
}

TEST_CASE("dc_motor: rejects non-physical constants", "[plant]") {
  Params p = motor_params();
  p.set("resistance", num(-0.5));
  CHECK_THROWS_WITH(DcMotor(p), Contains("resistance") && Contains("positive"));
}

TEST_CASE("drivetrain: the shaft twist transmits torque between rotor side and wheels", "[plant]") {
  Params p = params("drivetrain", {{"motor_inertia", num(0.02)},
                                   {"wheel_inertia", num(0.005)},
                                   {"stiffness", num(30)},
                                   {"damping", num(0.3)},
                                   {"viscous", num(0.02)},
                                   {"coulomb", num(0.4)},
                                   {"coulomb_speed", num(0.05)}});
  BlockHarness d(std::make_unique<Drivetrain>(p), {1, 1});
  REQUIRE(d.xc.size() == 4);  // w_1, w_2, phi, theta
  d.inputs[0] << 2.0;         // motor torque
  d.inputs[1] << 0.5;         // ground load
  d.xc << 1.0, 0.8, 0.01, 3.0;
  const Vector& dx = d.derivatives();
  const double shaft = 30 * 0.01 + 0.3 * (1.0 - 0.8);
  CHECK(dx[0] == Approx((2.0 - 0.02 * 1.0 - 0.4 * std::tanh(1.0 / 0.05) - shaft) / 0.02));
  CHECK(dx[1] == Approx((shaft - 0.5) / 0.005));
  CHECK(dx[2] == Approx(0.2));
  CHECK(dx[3] == Approx(0.8));
  d.output();
  CHECK(d.outputs[0][0] == 1.0);         // motor side speed
  CHECK(d.outputs[1][0] == 3.0 + 0.01);  // motor side angle = theta + phi
  CHECK(d.outputs[2][0] == 0.8);         // wheel speed
  CHECK(d.outputs[4][0] == Approx(0.5 * (0.02 * 1.0 + 0.005 * 0.64 + 30 * 1e-4)));
}

TEST_CASE("wheel_contact: steady sliding lies on the friction ellipse and opposes the slip",
          "[plant]") {
  BlockHarness c(std::make_unique<WheelContact>(contact_params()), {2, 3});
  // Wheel 0 (left, at x = 0.1, y = 0.2) spins at 5 rad/s while the body moves forward at 0.2 m/s
  // and sideways at 0.1 m/s: slip s = (0.2 - 0.1 * 5, 0.1) = (-0.3, 0.1), far above v_s.
  c.inputs[0] << 5.0, 2.0;
  c.inputs[1] << 0.2, 0.1, 0.0;
  const Eigen::Vector2d s(-0.3, 0.1), mu(0.5, 0.6);  // kinetic: exp(-(|s|/v_s)^2) ~ 0
  const double ms = mu.cwiseProduct(s).norm(), N = 40;
  const Eigen::Vector2d sigma0(1e5, 2e5);
  // Put the bristles of wheel 0 at their steady state z_j = N mu_j^2 s_j / (sigma0_j |M s|).
  for (int j = 0; j < 2; ++j) c.xc[j] = N * mu[j] * mu[j] * s[j] / (sigma0[j] * ms);
  c.output();  // the engine's order: output() first (engine/block.hpp)
  const Vector& dz = c.derivatives();
  CHECK(dz[0] == Approx(0).margin(1e-9));
  CHECK(dz[1] == Approx(0).margin(1e-9));
  // Wheel 1's bristles are relaxed and its slip is (0.2 - 0.2, 0.1): they deflect along it.
  CHECK(dz[2] == Approx(0.0).margin(1e-12));
  CHECK(dz[3] == Approx(0.1));
  const Eigen::Vector2d f(-N * mu[0] * mu[0] * s[0] / ms, -N * mu[1] * mu[1] * s[1] / ms);
  CHECK(std::pow(f[0] / mu[0], 2) + std::pow(f[1] / mu[1], 2) == Approx(N * N));  // on the ellipse
  CHECK(f.dot(s) < 0);                                                            // dissipates
  // Wheel 1 (at x = -0.1, y = -0.2) adds only its bristle damping sigma1 exp(-(|s|/v_d)^2) z'.
  const double f1y = -100 * std::exp(-std::pow(0.1 / 0.05, 2)) * 0.1;
  const Vector& wrench = c.outputs[0];
  CHECK(wrench[0] == Approx(f[0]));
  CHECK(wrench[1] == Approx(f[1] + f1y));
  CHECK(wrench[2] == Approx(0.1 * f[1] - 0.2 * f[0] - 0.1 * f1y));  // M = x F_y - y F_x
  CHECK(c.outputs[1][0] == Approx(0.1 * f[0]));                     // load r F_x on the left side
  CHECK(c.outputs[1][1] == Approx(0.0).margin(1e-12));
}

TEST_CASE("wheel_contact: near zero slip the bristles hold up to the static friction", "[plant]") {
  BlockHarness c(std::make_unique<WheelContact>(contact_params()), {2, 3});
  // Pure longitudinal creep of 1e-5 m/s: the steady bristle force is mu_s N, not mu_k N.
  c.inputs[0] << -1e-4, 0.0;
  const double s = 1e-5, N = 40, mu_s = 0.7;
  c.xc[0] = N * mu_s * mu_s * s / (1e5 * mu_s * s);
  c.output();
  CHECK(c.derivatives()[0] == Approx(0).margin(1e-9));
  CHECK(-c.outputs[0][0] == Approx(mu_s * N).epsilon(1e-3));
}

TEST_CASE("wheel_contact: on the box there is no ground force", "[plant]") {
  BlockHarness c(std::make_unique<WheelContact>(contact_params(true)), {2, 3});
  c.inputs[0] << 5.0, -5.0;
  c.inputs[1] << 0.0, 0.0, 0.0;
  c.output();
  CHECK(c.outputs[0].isZero());
  CHECK(c.outputs[1].isZero());
  CHECK(c.derivatives().isZero());
}

namespace {
// z' with relaxed bristles (z = 0) is the slip itself: s = (v_x - omega y - r w, v_y + omega x)
// of the two wheels of contact_params() (x = +-0.1, y = +-0.2, r = 0.1, sides 0 and 1).
Vector relaxed_zdot(const Vector& w, const Vector& twist) {
  Vector s(4);
  s << twist[0] - 0.2 * twist[2] - 0.1 * w[0], twist[1] + 0.1 * twist[2],
      twist[0] + 0.2 * twist[2] - 0.1 * w[1], twist[1] - 0.1 * twist[2];
  return s;
}

// output() then derivatives() at (xc, w, twist), as the engine calls them.
Vector zdot_after_output(BlockHarness& c, const Vector& xc, const Vector& w, const Vector& twist) {
  c.xc = xc;
  c.inputs[0] = w;
  c.inputs[1] = twist;
  c.output();
  return c.derivatives();
}
}  // namespace

TEST_CASE("wheel_contact: damped, derivatives() after output() are those of the current state",
          "[plant]") {
  // Damped on the ground the inputs are feedthrough, complete at output(): derivatives() may
  // reuse the z' that output() computed. A block with a history must still give exactly what a
  // fresh block gives at the same state and inputs, called the same way.
  BlockHarness used(std::make_unique<WheelContact>(contact_params()), {2, 3});
  REQUIRE(used.block->feedthrough(0, 1));
  Vector x1(4), w1(2), v1(3), x2(4), w2(2), v2(3);
  x1 << 1e-5, -2e-5, 3e-5, 1e-5;
  w1 << 2.0, 1.5;
  v1 << 0.2, 0.01, 0.3;
  x2 << -4e-5, 1e-5, 2e-5, -3e-5;
  w2 << 1.0, 3.0;
  v2 << 0.25, -0.02, -0.4;
  zdot_after_output(used, x1, w1, v1);
  const Vector again = zdot_after_output(used, x2, w2, v2);
  BlockHarness fresh(std::make_unique<WheelContact>(contact_params()), {2, 3});
  const Vector expected = zdot_after_output(fresh, x2, w2, v2);
  CHECK((again.array() == expected.array()).all());
  CHECK_FALSE(again.isApprox(zdot_after_output(fresh, x1, w1, v1)));
  // And both are the model's: relaxed bristles deflect at the slip.
  const Vector relaxed = zdot_after_output(used, Vector::Zero(4), w1, v1);
  CHECK(relaxed.isApprox(relaxed_zdot(w1, v1), 1e-14));
}

TEST_CASE("wheel_contact: undamped, derivatives() see inputs that changed after output()",
          "[plant]") {
  // Undamped (sigma1 = sigma2 = 0) no output is feedthrough: the engine may run this
  // output() before the blocks that write wheel_speed and twist, and derivatives() after,
  // so derivatives() must read the inputs as they are then.
  Params p = contact_params();
  p.set("bristle_damping", vec({0, 0}));
  BlockHarness c(std::make_unique<WheelContact>(p), {2, 3});
  REQUIRE_FALSE(c.block->feedthrough(0, 0));
  REQUIRE_FALSE(c.block->feedthrough(0, 1));
  Vector w1(2), v1(3), w2(2), v2(3);
  w1 << 2.0, 1.5;
  v1 << 0.2, 0.01, 0.3;
  w2 << 1.0, 3.0;
  v2 << 0.25, -0.02, -0.4;
  zdot_after_output(c, Vector::Zero(4), w1, v1);
  c.inputs[0] = w2;  // written after output(), before derivatives()
  c.inputs[1] = v2;
  const Vector dz = c.derivatives();
  CHECK(dz.isApprox(relaxed_zdot(w2, v2), 1e-14));
  BlockHarness fresh(std::make_unique<WheelContact>(p), {2, 3});
  const Vector expected = zdot_after_output(fresh, Vector::Zero(4), w2, v2);
  CHECK((dz.array() == expected.array()).all());
}

TEST_CASE("wheel_contact: bad friction parameters are rejected", "[plant]") {
  Params p = contact_params();
  p.set("mu_static", vec({0.4, 0.8}));
  CHECK_THROWS_WITH(WheelContact(p), Contains("mu_static") && Contains("at least mu_kinetic"));
  p = contact_params();
  p.set("bristle_damping", vec({1e5, 100}));
  CHECK_THROWS_WITH(WheelContact(p), Contains("bristle_damping") && Contains("passive"));
}

TEST_CASE("planar_chassis: body-frame twist moves the pose in the world frame", "[plant]") {
  BlockHarness ch(std::make_unique<PlanarChassis>(
                      params("planar_chassis", {{"mass", num(10)}, {"yaw_inertia", num(0.5)}})),
                  {3});
  ch.xc << 1.0, 2.0, std::numbers::pi / 2, 1.0, 0.0, 0.5;  // heading +y, driving forward, turning
  ch.inputs[0] << 2.0, 1.0, 0.25;
  const Vector& dx = ch.derivatives();
  CHECK(dx[0] == Approx(0).margin(1e-12));
  CHECK(dx[1] == Approx(1.0));
  CHECK(dx[2] == Approx(0.5));
  CHECK(dx[3] == Approx(2.0 / 10 + 0.5 * 0.0));
  CHECK(dx[4] == Approx(1.0 / 10 - 0.5 * 1.0));  // centripetal term of the rotating frame
  CHECK(dx[5] == Approx(0.25 / 0.5));
  ch.output();
  CHECK(ch.outputs[2][0] == Approx(0.5 * 10 * 1.0 + 0.5 * 0.5 * 0.25));
}

TEST_CASE("mcu_pid: saturates, and its integral does not wind up while saturated", "[plant]") {
  BlockHarness pid(
      std::make_unique<McuPid>(
          params("mcu_pid",
                 {{"rate", num(1000)}, {"kp", num(0.2)}, {"ki", num(10)}, {"limit", num(0.8)}})),
      {2, 2});
  pid.inputs[0] << 10.0, 0.5;  // setpoints
  pid.inputs[1] << 0.0, 0.0;   // measured
  for (int k = 0; k < 100; ++k) pid.hit(k * 1e-3);
  CHECK(pid.outputs[0][0] == Approx(0.8));        // saturated
  CHECK(pid.xd[0] == Approx(0.0).margin(1e-12));  // integral frozen: kp e alone saturates
  CHECK(pid.xd[1] == Approx(100 * 0.5 * 1e-3));   // the unsaturated channel integrates
  CHECK(pid.outputs[0][1] == Approx(0.2 * 0.5 + 10 * 99 * 0.5 * 1e-3));
  // When the error changes sign the integral is allowed to unwind.
  pid.inputs[1] << 20.0, 0.5;
  pid.hit(0.1);
  CHECK(pid.outputs[0][0] == Approx(-0.8));
  CHECK(pid.xd[1] == Approx(100 * 0.5 * 1e-3));
}

TEST_CASE("mcu_pid: the saturation must be a PWM duty", "[plant]") {
  CHECK_THROWS_WITH(
      McuPid(params("mcu_pid",
                    {{"rate", num(1000)}, {"kp", num(0.2)}, {"ki", num(10)}, {"limit", num(1.5)}})),
      Contains("limit") && Contains("(0, 1]"));
}

TEST_CASE("diff_drive: the thesis' circle command maps to the kinematics' wheel speeds", "[plant]") {
  BlockHarness k(std::make_unique<DiffDrive>(params(
                     "diff_drive", {{"wheel_radius", num(0.098)}, {"separation", num(0.5621)}})),
                 {2});
  k.inputs[0] << 0.2, 0.4;
  k.output();
  // The closed form w = (v -/+ omega B/2) / r: exact to rounding (1e-14), not to the
  // 3 digits of the rounded (0.894, 3.188).
  CHECK(k.outputs[0][0] == Approx((0.2 - 0.4 * 0.5621 / 2) / 0.098).margin(1e-14));
  CHECK(k.outputs[0][1] == Approx((0.2 + 0.4 * 0.5621 / 2) / 0.098).margin(1e-14));
}

TEST_CASE("encoder: latency delays whole samples and counts quantize the speed", "[plant]") {
  BlockHarness e(
      std::make_unique<Encoder>(params("encoder", {{"rate", num(20)}, {"latency", num(2)}})),
      {1, 1});
  REQUIRE(e.block->sample_time().is_discrete());
  CHECK(e.block->sample_time().rate == 20);
  CHECK_FALSE(e.block->feedthrough(0, 1));
  std::vector<double> seen;
  for (int k = 0; k < 5; ++k) {
    e.inputs[1] << 1.0 + k;
    e.hit(k / 20.0);
    seen.push_back(e.outputs[0][0]);
  }
  CHECK(seen == std::vector<double>{0, 0, 1, 2, 3});

  const double cpr = 1152;
  BlockHarness q(std::make_unique<Encoder>(
                     params("encoder", {{"rate", num(20)}, {"counts_per_rev", num(cpr)}})),
                 {1, 1});
  const double step = 2 * std::numbers::pi / cpr * 20;  // one count per period, rad/s
  q.inputs[0] << 0.0;
  q.hit(0.0);
  q.inputs[0] << 0.1234;  // angle after one period
  q.hit(0.05);
  const double reading = q.outputs[0][0];
  CHECK(reading / step == Approx(std::round(reading / step)));
  CHECK(std::abs(reading - 0.1234 * 20) < step);
}

TEST_CASE("imu: adds its bias, and its noise repeats with the seed", "[plant]") {
  auto make = [](int seed) {
    return std::make_unique<Imu>(params("imu", {{"rate", num(70)},
                                                {"gyro_noise", num(0.01)},
                                                {"gyro_bias", num(0.5)},
                                                {"accel_bias", vec({0.1, -0.2})},
                                                {"seed", num(seed)}}));
  };
  BlockHarness a(make(7), {3, 2}), b(make(7), {3, 2}), c(make(8), {3, 2});
  for (auto* h : {&a, &b, &c}) {
    h->inputs[0] << 0.0, 0.0, 1.0;
    h->inputs[1] << 2.0, 3.0;
    h->output();
  }
  CHECK(a.outputs[0] == b.outputs[0]);
  CHECK(a.outputs[0][0] != c.outputs[0][0]);
  CHECK(std::abs(a.outputs[0][0] - 1.5) < 0.1);
  CHECK(a.outputs[0][1] == Approx(2.1));  // no accelerometer noise configured
  CHECK(a.outputs[0][2] == Approx(2.8));
}

namespace {
// jacobian() against central differences at `draws` random states and inputs,
// each element uniform in [-scale_i, scale_i] (inputs) or [-state_scale, state_scale].
void check_jacobian_at_random_points(BlockHarness& h, const std::vector<double>& input_scale,
                                     const Vector& state_scale, int draws = 20) {
  std::mt19937 rng(13);
  REQUIRE(h.block->has_jacobian());
  std::vector<int> sizes;
  for (const auto& y : h.outputs) sizes.push_back(static_cast<int>(y.size()));
  for (int k = 0; k < draws; ++k) {
    for (std::size_t i = 0; i < h.inputs.size(); ++i)
      h.inputs[i] = uniform_vector(rng, h.inputs[i].size(), -input_scale[i], input_scale[i]);
    for (Eigen::Index j = 0; j < h.xc.size(); ++j)
      h.xc[j] = uniform_vector(rng, 1, -state_scale[j], state_scale[j])[0];
    std::string where;
    const double err = jacobian_error(*h.block, sizes, h.inputs, h.xc, h.xd, 0.0, where);
    INFO("draw " << k << ": " << where);
    CHECK(err < 1e-5);
  }
}
}  // namespace

TEST_CASE("dc_motor, drivetrain and planar_chassis: their Jacobians match central differences",
          "[plant][jacobian]") {
  BlockHarness motor(std::make_unique<DcMotor>(motor_params()), {2, 2});
  check_jacobian_at_random_points(motor, {1.5, 30.0}, Vector::Constant(2, 20.0));
  BlockHarness drive(std::make_unique<Drivetrain>(params("drivetrain",
                                                         {{"motor_inertia", num(0.02)},
                                                          {"wheel_inertia", num(0.005)},
                                                          {"stiffness", num(30)},
                                                          {"damping", num(0.3)},
                                                          {"viscous", num(0.02)},
                                                          {"coulomb", num(0.4)},
                                                          {"coulomb_speed", num(0.05)}})),
                     {2, 2});
  Vector drive_scale(8);
  drive_scale << 0.2, 0.2, 5, 5, 0.05, 0.05, 10, 10;  // w_1 about the Coulomb corner
  check_jacobian_at_random_points(drive, {2.0, 2.0}, drive_scale);
  // With a Stribeck breakaway peak over w_s = 0.1 rad/s, w_1 across it.
  Params peaked = params("drivetrain", {{"motor_inertia", num(0.02)},
                                        {"wheel_inertia", num(0.005)},
                                        {"stiffness", num(30)},
                                        {"damping", num(0.3)},
                                        {"viscous", num(0.02)},
                                        {"coulomb", num(0.4)},
                                        {"coulomb_speed", num(0.05)},
                                        {"stribeck_peak", num(0.3)},
                                        {"stribeck_speed", num(0.1)}});
  BlockHarness peak(std::make_unique<Drivetrain>(peaked), {2, 2});
  check_jacobian_at_random_points(peak, {2.0, 2.0}, drive_scale);
  BlockHarness chassis(std::make_unique<PlanarChassis>(
                           params("planar_chassis", {{"mass", num(10)}, {"yaw_inertia", num(0.5)}})),
                       {3});
  check_jacobian_at_random_points(chassis, {50.0}, Vector::Constant(6, 3.0));
}

TEST_CASE("wheel_contact: its Jacobian matches central differences, sticking and sliding",
          "[plant][jacobian]") {
  for (double exponent : {2.0, 1.5}) {
    INFO("stribeck_exponent " << exponent);
    Params p = contact_params();
    p.set("stribeck_exponent", num(exponent));
    BlockHarness contact(std::make_unique<WheelContact>(p), {2, 3});
    // Slip from 0 to ~0.3 m/s: across v_s = 0.01 (Stribeck) and v_d = 0.05 (sigma1 fading).
    check_jacobian_at_random_points(contact, {1.0, 0.1}, Vector::Constant(4, 1e-4));
    check_jacobian_at_random_points(contact, {0.05, 0.005}, Vector::Constant(4, 1e-5));
  }
  BlockHarness suspended(std::make_unique<WheelContact>(contact_params(true)), {2, 3});
  check_jacobian_at_random_points(suspended, {1.0, 0.1}, Vector::Constant(4, 1e-4), 3);
  // Per-axis Stribeck velocities and the lateral load transfer of a turn.
  Params p = contact_params();
  p.set("stribeck_velocity", vec({0.01, 0.03}));
  p.set("com_height", num(0.3));
  p.set("mass", num(8));
  BlockHarness transfer(std::make_unique<WheelContact>(p), {2, 3});
  check_jacobian_at_random_points(transfer, {1.0, 1.0}, Vector::Constant(4, 1e-4));
  check_jacobian_at_random_points(transfer, {0.05, 0.5}, Vector::Constant(4, 1e-5));
}

TEST_CASE("drivetrain: a Stribeck peak adds the breakaway torque at rest and fades with speed",
          "[plant][friction]") {
  auto friction_at = [](double w1, double peak) {
    Params p = params("drivetrain", {{"motor_inertia", num(1)},
                                     {"wheel_inertia", num(1)},
                                     {"stiffness", num(30)},
                                     {"damping", num(0)},
                                     {"viscous", num(0)},
                                     {"coulomb", num(0.4)},
                                     {"coulomb_speed", num(0.01)},
                                     {"stribeck_peak", num(peak)},
                                     {"stribeck_speed", num(0.5)}});
    BlockHarness d(std::make_unique<Drivetrain>(p), {1, 1});
    d.inputs[0] << 0.0;
    d.inputs[1] << 0.0;
    d.xc << w1, w1, 0.0, 0.0;
    return -d.derivatives()[0];  // J_1 = 1, no shaft torque: w_1' = -friction
  };
  CHECK(friction_at(0.1, 0.0) == Approx(0.4 * std::tanh(10.0)));
  CHECK(friction_at(0.1, 0.3) == Approx((0.4 + 0.3 * std::exp(-0.04)) * std::tanh(10.0)));
  CHECK(friction_at(5.0, 0.3) == Approx(0.4).epsilon(1e-6));  // far above w_s: Coulomb
  Params bad = params("drivetrain", {{"motor_inertia", num(1)},
                                     {"wheel_inertia", num(1)},
                                     {"stiffness", num(30)},
                                     {"damping", num(0)},
                                     {"viscous", num(0)},
                                     {"coulomb", num(0.4)},
                                     {"coulomb_speed", num(0.01)},
                                     {"stribeck_peak", num(-0.1)}});
  CHECK_THROWS_WITH(Drivetrain(bad), Contains("stribeck_peak") && Contains("negative"));
}

TEST_CASE("wheel_contact: in a left turn the load transfer presses the right wheels harder",
          "[plant][friction]") {
  // Both wheels slide (slips of 0.4-0.5 m/s, far above v_s: kinetic friction) while the
  // body turns left: a_y = omega v_x = 2 m/s^2, N = 40 -+ m h a_y y / sum y^2.
  Params p = contact_params();
  p.set("com_height", num(0.3));
  p.set("mass", num(8));
  BlockHarness c(std::make_unique<WheelContact>(p), {2, 3});
  const double v_x = 1.0, omega = 2.0, y = 0.2;  // wheel 0 left (y = 0.2), wheel 1 right
  const double transfer = 8 * 0.3 * omega * v_x * y / (2 * y * y);
  c.inputs[0] << v_x / 0.1, v_x / 0.1;  // rolling: no longitudinal slip but omega y
  c.inputs[1] << v_x, 0.3 - omega * 0.1, omega;  // v_y + omega x_0 = 0.3 at x_0 = 0.1
  // Bristles at their sliding steady state per wheel: F = -N M^2 s / |M s|.
  for (int i = 0; i < 2; ++i) {
    const double x = i == 0 ? 0.1 : -0.1, yi = i == 0 ? y : -y;
    const Eigen::Vector2d s(v_x - omega * yi - v_x, 0.3 - omega * 0.1 + omega * x);
    const Eigen::Vector2d mu(0.5, 0.6), sigma0(1e5, 2e5);
    const double n = 40 - transfer * (yi > 0 ? 1 : -1);
    const double ms = mu.cwiseProduct(s).norm();
    for (int j = 0; j < 2; ++j) c.xc[2 * i + j] = n * mu[j] * mu[j] * s[j] / (sigma0[j] * ms);
  }
  // Steady exactly at the transferred loads (28 N left, 52 N right), not at the static 40 N.
  CHECK(transfer == Approx(12.0));
  c.output();
  const Vector& dz = c.derivatives();
  for (int k = 0; k < 4; ++k) CHECK(dz[k] == Approx(0).margin(1e-9));
  // The wrench's F_y is the sum of -N mu_y^2 s_y / |M s|: the right wheel's share is 52/28 of
  // what it would be at the left wheel's load.
  double fy = 0;
  for (int i = 0; i < 2; ++i) {
    const double x = i == 0 ? 0.1 : -0.1, yi = i == 0 ? y : -y;
    const Eigen::Vector2d s(-omega * yi, 0.3 - omega * 0.1 + omega * x), mu(0.5, 0.6);
    fy -= (40 - transfer * (yi > 0 ? 1 : -1)) * mu[1] * mu[1] * s[1] / mu.cwiseProduct(s).norm();
  }
  CHECK(c.outputs[0][1] == Approx(fy));
}
