#include "plant/imu.hpp"

namespace aidrive {

namespace {
enum In { kTwist, kAccel };
enum Out { kImu };
constexpr std::uint32_t kNoiseStream = 2;  // distinct from the encoders' stream
}  // namespace

BlockDoc Imu::doc() {
  return {"imu",
          "planar IMU sampled at `rate`: gyro yaw rate and accelerometer with bias and noise",
          {{"rate", "", "Hz"},
           {"gyro_noise", "0", "standard deviation of the gyro noise, rad/s"},
           {"gyro_bias", "0", "constant gyro bias, rad/s"},
           {"accel_noise", "0", "standard deviation of the accelerometer noise, m/s^2"},
           {"accel_bias", "[0, 0]", "constant accelerometer bias [x, y], m/s^2"},
           {"seed", "0", "noise seed (integer)"}},
          {{"twist", "3", "body twist [v_x, v_y, omega]; the gyro reads omega"},
           {"accel", "2", "specific force [a_x, a_y], body frame, m/s^2"}},
          {{"imu", "3", "[gyro omega, acc_x, acc_y], held between samples"}}};
}

Imu::Imu(const Params& p)
    : rate_(p.number("rate")),
      gyro_noise_(p.number("gyro_noise", 0.0)),
      gyro_bias_(p.number("gyro_bias", 0.0)),
      accel_noise_(p.number("accel_noise", 0.0)),
      seed_(p.integer("seed", 0)) {
  p.require(rate_ > 0, "rate", "must be positive");
  p.require(gyro_noise_ >= 0, "gyro_noise", "must not be negative");
  p.require(accel_noise_ >= 0, "accel_noise", "must not be negative");
  const Eigen::VectorXd bias = p.vector("accel_bias", Eigen::Vector2d::Zero());
  p.require(bias.size() == 2, "accel_bias", "expected [x, y]");
  accel_bias_ = bias;
  set_sample_time(SampleTime::discrete(rate_));
  add_input("twist", 3);
  add_input("accel", 2);
  add_output("imu", 3);
}

void Imu::start() {
  rng_.reset(static_cast<std::uint64_t>(seed_), kNoiseStream);
}

void Imu::output(const Context& c, std::span<Vector> y) {
  const Vector& twist = c.u(kTwist);
  const Vector& accel = c.u(kAccel);
  y[kImu][0] = twist[2] + gyro_bias_ + rng_(gyro_noise_);
  for (int j = 0; j < 2; ++j) y[kImu][1 + j] = accel[j] + accel_bias_[j] + rng_(accel_noise_);
}

}  // namespace aidrive
