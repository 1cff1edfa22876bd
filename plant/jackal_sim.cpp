#include "plant/jackal_sim.hpp"

#include <memory>

#include "blocks/generic/gain.hpp"
#include "blocks/generic/mux.hpp"
#include "plant/dc_motor.hpp"
#include "plant/diff_drive.hpp"
#include "plant/drivetrain.hpp"
#include "plant/encoder.hpp"
#include "plant/imu.hpp"
#include "plant/jackal_ports.hpp"
#include "plant/mcu_mode.hpp"
#include "plant/mcu_pid.hpp"
#include "plant/mcu_setpoint.hpp"
#include "plant/planar_chassis.hpp"
#include "plant/wheel_contact.hpp"

namespace aidrive {

namespace {

constexpr int kSides = 2;          // one motor per side: [left, right]
constexpr int kWheelsPerSide = 2;  // front and rear, mechanically linked

// Parameters that must be positive / not negative (vectors are checked by the part that uses them).
const char* const kPositive[] = {"battery_voltage",
                                 "motor_resistance",
                                 "motor_inductance",
                                 "motor_torque_constant",
                                 "gear_ratio",
                                 "rotor_inertia",
                                 "wheel_inertia",
                                 "transmission_stiffness",
                                 "drivetrain_coulomb_speed",
                                 "drivetrain_stribeck_speed",
                                 "mass",
                                 "yaw_inertia",
                                 "wheelbase",
                                 "track",
                                 "wheel_radius",
                                 "gravity",
                                 "stribeck_exponent",
                                 "encoder_rate",
                                 "imu_rate",
                                 "mcu_rate",
                                 "wheel_separation_multiplier"};
const char* const kNonNegative[] = {"transmission_damping",
                                    "drivetrain_viscous",
                                    "drivetrain_coulomb",
                                    "drivetrain_stribeck_peak",
                                    "com_height",
                                    "encoder_counts_per_rev",
                                    "encoder_noise",
                                    "encoder_latency",
                                    "gyro_noise",
                                    "accel_noise",
                                    "pid_kp",
                                    "pid_ki",
                                    "pid_kd"};

/// Parameters of one part, built from the jackal_sim parameters (keeping where
/// each was written, so an error in a part still points at the user's line).
class PartParams {
 public:
  PartParams(const Params& outer, const std::string& part, const std::string& type)
      : outer_(outer), p_(outer.block() + "/" + part, type, outer.where("")) {}
  PartParams& copy(const std::string& from, const std::string& to) {
    p_.set(to, outer_.value(from));
    return *this;
  }
  PartParams& copy(const std::string& name) { return copy(name, name); }
  PartParams& set(const std::string& to, Value v) {
    p_.set(to, std::move(v));
    return *this;
  }
  const Params& params() const { return p_; }

 private:
  const Params& outer_;
  Params p_;
};

enum class Mode { pwm, velocity, twist, mcu };

Mode parse_mode(const Params& p) {
  const std::string mode = p.string("mode");
  if (mode == "pwm") return Mode::pwm;
  if (mode == "velocity") return Mode::velocity;
  if (mode == "twist") return Mode::twist;
  if (mode == "mcu") return Mode::mcu;
  p.fail("mode", "expected pwm, velocity, twist or mcu, got '" + mode + "'");
}

}  // namespace

BlockDoc jackal_sim_doc() {
  return {
      "jackal_sim",
      "simulated Clearpath Jackal: DC motors, drivetrain, skid-steer chassis with LuGre "
      "stick-slip ground contact, encoders, IMU and MCU PID (parameters: "
      "include plants/jackal.yaml)",
      {{"mode", "",
        "pwm | velocity | twist | mcu: what `command` means (mcu: [mode, left, right], each "
        "command in its own jackal_msgs/Drive mode, as the robot's MCU takes them)"},
       {"on_box", "", "true: wheels suspended, no ground contact, the robot stays still"},
       {"seed", "", "sensor noise seed (integer)"},
       {"battery_voltage", "", "V at PWM 1"},
       {"motor_resistance", "", "armature resistance, ohm"},
       {"motor_inductance", "", "armature inductance, H"},
       {"motor_torque_constant", "", "N m/A (= back-EMF constant, V s/rad)"},
       {"gear_ratio", "", "motor turns per wheel turn"},
       {"rotor_inertia", "", "motor rotor inertia, kg m^2"},
       {"wheel_inertia", "", "inertia of one wheel about its axle, kg m^2"},
       {"transmission_stiffness", "", "torsional stiffness per side at the wheel axle, N m/rad"},
       {"transmission_damping", "", "torsional damping per side at the wheel axle, N m s/rad"},
       {"drivetrain_viscous", "", "viscous friction per side at the wheel axle, N m s/rad"},
       {"drivetrain_coulomb", "", "Coulomb friction per side at the wheel axle, N m"},
       {"drivetrain_coulomb_speed", "", "smoothing speed of the Coulomb friction, rad/s"},
       {"drivetrain_stribeck_peak", "",
        "breakaway torque per side at rest above drivetrain_coulomb, N m (0: no Stribeck peak)"},
       {"drivetrain_stribeck_speed", "",
        "speed over which the breakaway torque falls to the Coulomb level, rad/s"},
       {"mass", "", "total mass, kg"},
       {"yaw_inertia", "", "total yaw inertia, kg m^2"},
       {"wheelbase", "", "front-rear axle distance, m"},
       {"track", "", "left-right wheel distance, m"},
       {"wheel_radius", "", "m"},
       {"gravity", "", "m/s^2 (static normal loads: mass gravity, split by front_load_fraction)"},
       {"front_load_fraction", "",
        "share of the weight on the front axle (0.5: centre of mass at the geometric centre)"},
       {"com_height", "",
        "height of the centre of mass for the lateral load transfer in a turn, m (0: none)"},
       {"mu_kinetic", "", "[longitudinal, lateral] kinetic friction coefficients"},
       {"mu_static", "", "[longitudinal, lateral] static friction coefficients (>= kinetic)"},
       {"stribeck_velocity", "",
        "slip speed of the static-to-kinetic transition, m/s (a number or [longitudinal, "
        "lateral])"},
       {"stribeck_exponent", "", "shape of that transition, exp(-(|s|/v_s)^delta)"},
       {"bristle_stiffness", "", "[longitudinal, lateral] tyre stiffness per wheel, N/m"},
       {"bristle_damping", "", "[longitudinal, lateral] bristle damping per wheel, N s/m"},
       {"damping_velocity", "", "slip speed over which the bristle damping fades, m/s"},
       {"slip_viscous", "", "[longitudinal, lateral] viscous slip friction per wheel, N s/m"},
       {"encoder_rate", "", "Hz"},
       {"encoder_counts_per_rev", "", "counts per wheel revolution (0: ideal speed)"},
       {"encoder_noise", "", "encoder noise standard deviation, rad/s"},
       {"encoder_latency", "", "encoder delay, samples"},
       {"imu_rate", "", "Hz"},
       {"gyro_noise", "", "gyro noise standard deviation, rad/s"},
       {"gyro_bias", "", "gyro bias, rad/s"},
       {"accel_noise", "", "accelerometer noise standard deviation, m/s^2"},
       {"accel_bias", "", "accelerometer bias [x, y], m/s^2"},
       {"mcu_rate", "", "MCU PID rate, Hz (velocity and twist modes)"},
       {"pid_kp", "", "MCU PID proportional gain, PWM per rad/s"},
       {"pid_ki", "", "MCU PID integral gain, PWM per rad"},
       {"pid_kd", "", "MCU PID derivative gain, PWM s^2/rad"},
       {"pwm_limit", "", "MCU output saturation, PWM in (0, 1]"},
       {"wheel_separation_multiplier", "",
        "twist mode: the stock diff-drive controller's wheel separation / track"}},
      {{"command", "2 (3: mcu)",
        "[left, right] PWM in [-1, 1] (mode pwm) or wheel speeds in rad/s (mode velocity); "
        "[v, omega] in m/s, rad/s (mode twist); [Drive mode 0 | 1 | -1, left, right] (mode mcu)"}},
      {jackal_ports::encoders("measured wheel speeds, at encoder_rate"),
       jackal_ports::imu("at imu_rate"), jackal_ports::truth(), jackal_ports::energy()}};
}

Built make_jackal_sim(const Params& p) {
  // Every parameter but the mode comes from the shared plant file, so a block
  // without it misses them all: say where they are rather than the first name.
  for (const auto& d : jackal_sim_doc().params)
    if (d.name != "mode" && !p.has(d.name))
      p.fail(d.name,
             "is required but missing; jackal_sim's physical parameters come from a shared "
             "file: add `include: plants/jackal.yaml` to the block");
  const Mode mode = parse_mode(p);
  for (const char* name : kPositive) p.require(p.number(name) > 0, name, "must be positive");
  for (const char* name : kNonNegative)
    p.require(p.number(name) >= 0, name, "must not be negative");
  const double pwm_limit = p.number("pwm_limit");
  p.require(pwm_limit > 0 && pwm_limit <= 1, "pwm_limit", "must be a PWM duty in (0, 1]");
  const bool on_box = p.boolean("on_box");
  p.integer("seed");  // integers, checked here under the names the user wrote
  p.integer("encoder_latency");

  const double gear = p.number("gear_ratio");
  const double front = p.number("front_load_fraction");
  p.require(front > 0 && front < 1, "front_load_fraction", "must be in (0, 1)");
  const double half_base = p.number("wheelbase") / 2, half_track = p.number("track") / 2;
  // The centre of mass lies (2 f - 1) a ahead of the geometric centre, so that the
  // static moment balance N_f (a - x_c) = N_r (a + x_c) puts the share f on the front axle.
  const double com_ahead = (2 * front - 1) * half_base;
  const double x_front = half_base - com_ahead, x_rear = -half_base - com_ahead;
  Eigen::MatrixXd positions(kSides * kWheelsPerSide,
                            2);  // front left, rear left, front right, rear right
  positions << x_front, half_track, x_rear, half_track, x_front, -half_track, x_rear, -half_track;
  Eigen::VectorXd sides(kSides * kWheelsPerSide);
  sides << 0, 0, 1, 1;
  const std::string& where_mass = p.where("mass");
  const double weight = p.number("mass") * p.number("gravity");
  Value normal_load = Value::number(weight / (kSides * kWheelsPerSide), where_mass);
  if (front != 0.5) {  // per wheel, in the order of `positions`
    const double n_front = weight * front / kSides, n_rear = weight * (1 - front) / kSides;
    normal_load = Value::vector(Eigen::Vector4d(n_front, n_rear, n_front, n_rear),
                                p.where("front_load_fraction"));
  }

  Composite c;
  auto add = [&c](const std::string& name, std::unique_ptr<Block> block) {
    c.blocks.emplace_back(name, std::move(block));
  };
  add("motors", std::make_unique<DcMotor>(PartParams(p, "motors", "dc_motor")
                                              .copy("battery_voltage")
                                              .copy("motor_resistance", "resistance")
                                              .copy("motor_inductance", "inductance")
                                              .copy("motor_torque_constant", "torque_constant")
                                              .copy("gear_ratio")
                                              .params()));
  add("drivetrain",
      std::make_unique<Drivetrain>(
          PartParams(p, "drivetrain", "drivetrain")
              .set("motor_inertia",  // the rotor seen through the gearbox
                   Value::number(gear * gear * p.number("rotor_inertia"), p.where("rotor_inertia")))
              .set("wheel_inertia",  // the side's linked wheels
                   Value::number(kWheelsPerSide * p.number("wheel_inertia"),
                                 p.where("wheel_inertia")))
              .copy("transmission_stiffness", "stiffness")
              .copy("transmission_damping", "damping")
              .copy("drivetrain_viscous", "viscous")
              .copy("drivetrain_coulomb", "coulomb")
              .copy("drivetrain_coulomb_speed", "coulomb_speed")
              .copy("drivetrain_stribeck_peak", "stribeck_peak")
              .copy("drivetrain_stribeck_speed", "stribeck_speed")
              .params()));
  add("contact", std::make_unique<WheelContact>(
                     PartParams(p, "contact", "wheel_contact")
                         .set("wheel_positions", Value::matrix(positions, p.where("wheelbase")))
                         .set("wheel_sides", Value::vector(sides))
                         .copy("wheel_radius")
                         .set("normal_load", normal_load)
                         .copy("mu_kinetic")
                         .copy("mu_static")
                         .copy("stribeck_velocity")
                         .copy("stribeck_exponent")
                         .copy("bristle_stiffness")
                         .copy("bristle_damping")
                         .copy("damping_velocity")
                         .copy("slip_viscous")
                         .copy("com_height")
                         .copy("mass")
                         .set("on_box", Value::boolean(on_box, p.where("on_box")))
                         .params()));
  add("chassis",
      std::make_unique<PlanarChassis>(
          PartParams(p, "chassis", "planar_chassis").copy("mass").copy("yaw_inertia").params()));
  add("encoders", std::make_unique<Encoder>(PartParams(p, "encoders", "encoder")
                                                .copy("encoder_rate", "rate")
                                                .copy("encoder_counts_per_rev", "counts_per_rev")
                                                .copy("encoder_noise", "noise")
                                                .copy("encoder_latency", "latency")
                                                .copy("seed")
                                                .params()));
  add("imu", std::make_unique<Imu>(PartParams(p, "imu", "imu")
                                       .copy("imu_rate", "rate")
                                       .copy("gyro_noise")
                                       .copy("gyro_bias")
                                       .copy("accel_noise")
                                       .copy("accel_bias")
                                       .copy("seed")
                                       .params()));
  // Accelerometer: the specific force F / m of the ground's wrench, body frame.
  Eigen::MatrixXd per_mass = Eigen::MatrixXd::Zero(2, 3);
  per_mass(0, 0) = per_mass(1, 1) = 1.0 / p.number("mass");
  add("accelerometer", std::make_unique<Gain>(PartParams(p, "accelerometer", "gain")
                                                  .set("k", Value::matrix(per_mass, where_mass))
                                                  .params()));
  // truth = [twist (3), wheel speeds (2), pose (3), currents (2)]; energy = one per part.
  add("truth",
      std::make_unique<Mux>(PartParams(p, "truth", "mux")
                                .set("sizes", Value::vector(Eigen::Vector4d(3, kSides, 3, kSides)))
                                .params()));
  add("energy", std::make_unique<Mux>(PartParams(p, "energy", "mux")
                                          .set("sizes", Value::vector(Eigen::Vector4d::Ones()))
                                          .params()));

  c.wires = {
      // physics: motors <-> drivetrain <-> contact <-> chassis
      {"drivetrain.motor_speed", "motors.speed"},
      {"motors.torque", "drivetrain.torque"},
      {"contact.load", "drivetrain.load"},
      {"drivetrain.speed", "contact.wheel_speed"},
      {"chassis.twist", "contact.twist"},
      {"contact.wrench", "chassis.wrench"},
      // sensors
      {"drivetrain.motor_angle", "encoders.angle"},
      {"drivetrain.motor_speed", "encoders.speed"},
      {"contact.wrench", "accelerometer.in"},
      {"chassis.twist", "imu.twist"},
      {"accelerometer.out", "imu.accel"},
      // analysis outputs
      {"chassis.twist", "truth.in1"},
      {"drivetrain.speed", "truth.in2"},
      {"chassis.pose", "truth.in3"},
      {"motors.current", "truth.in4"},
      {"motors.energy", "energy.in1"},
      {"drivetrain.energy", "energy.in2"},
      {"contact.energy", "energy.in3"},
      {"chassis.energy", "energy.in4"},
  };

  if (mode == Mode::pwm) {
    c.inputs["command"] = {"motors.pwm"};
  } else {
    add("mcu", std::make_unique<McuPid>(PartParams(p, "mcu", "mcu_pid")
                                            .copy("mcu_rate", "rate")
                                            .copy("pid_kp", "kp")
                                            .copy("pid_ki", "ki")
                                            .copy("pid_kd", "kd")
                                            .copy("pwm_limit", "limit")
                                            .params()));
    c.wires.push_back({"drivetrain.motor_speed", "mcu.measured"});  // full-rate motor encoders
    if (mode != Mode::mcu) c.wires.push_back({"mcu.pwm", "motors.pwm"});
    if (mode == Mode::velocity) {
      c.inputs["command"] = {"mcu.setpoint"};
    } else if (mode == Mode::mcu) {
      // The MCU's own choice per command: the PID, the duty itself, or nothing.
      add("setpoint",
          std::make_unique<McuSetpoint>(PartParams(p, "setpoint", "mcu_setpoint").params()));
      add("modes", std::make_unique<McuMode>(PartParams(p, "modes", "mcu_mode").params()));
      c.wires.push_back({"drivetrain.motor_speed", "setpoint.measured"});
      c.wires.push_back({"setpoint.setpoint", "mcu.setpoint"});
      c.wires.push_back({"mcu.pwm", "modes.pid"});
      c.wires.push_back({"modes.pwm", "motors.pwm"});
      c.inputs["command"] = {"setpoint.command", "modes.command"};
    } else {
      const double separation = p.number("wheel_separation_multiplier") * p.number("track");
      add("kinematics", std::make_unique<DiffDrive>(
                            PartParams(p, "kinematics", "diff_drive")
                                .copy("wheel_radius")
                                .set("separation", Value::number(separation, p.where("track")))
                                .params()));
      c.wires.push_back({"kinematics.wheel_speed", "mcu.setpoint"});
      c.inputs["command"] = {"kinematics.twist"};
    }
  }
  c.outputs = {{"encoders", "encoders.speed"},
               {"imu", "imu.imu"},
               {"truth", "truth.out"},
               {"energy", "energy.out"}};
  return c;
}

}  // namespace aidrive
