// ros_imu_sink: publishes [gyro omega, acc_x, acc_y] as sensor_msgs/Imu on
// /imu/data at `rate` (jackal_sim_node's IMU side). The vertical acceleration is
// `gravity` (a level robot); there is no orientation estimate (covariance[0] = -1,
// as sensor_msgs/Imu defines it).
#pragma once

#include <memory>
#include <string>

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace aidrive {

class RosImuSink : public Block {
 public:
  explicit RosImuSink(const Params& p);
  ~RosImuSink() override;
  static BlockDoc doc();

  bool needs_wall_clock() const override { return true; }
  void start() override;
  void output(const Context& c, std::span<Vector> y) override;
  std::vector<std::string> report() const override;

 private:
  struct Link;
  double rate_, gravity_;
  std::string ns_, topic_, frame_id_;
  std::unique_ptr<Link> link_;
};

}  // namespace aidrive
