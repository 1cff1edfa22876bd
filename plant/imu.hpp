// Planar IMU read at its own rate (the Jackal's is 70 Hz): gyro yaw rate and
// body-frame accelerometer, each with a constant bias and Gaussian noise.
//   imu = [omega + b_g + n_g, a_x + b_ax + n_a, a_y + b_ay + n_a]
#pragma once

#include <Eigen/Dense>

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"
#include "plant/sensor_noise.hpp"

namespace aidrive {

class Imu : public Block {
 public:
  explicit Imu(const Params& p);
  static BlockDoc doc();

  void start() override;
  void output(const Context& c, std::span<Vector> y) override;

 private:
  double rate_, gyro_noise_, gyro_bias_, accel_noise_;
  Eigen::Vector2d accel_bias_;
  long seed_;
  SensorNoise rng_;
};

}  // namespace aidrive
