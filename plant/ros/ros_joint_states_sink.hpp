// ros_joint_states_sink: publishes wheel speeds [w_L, w_R] as sensor_msgs/JointState
// on /joint_states at `rate`, as the Jackal does: every joint of a side has the side's
// speed, positions are the integrated speeds (jackal_sim_node's encoder side).
// Discrete state: the wheel angle of each side, rad.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace aidrive {

class RosJointStatesSink : public Block {
 public:
  explicit RosJointStatesSink(const Params& p);
  ~RosJointStatesSink() override;
  static BlockDoc doc();

  int discrete_state_size() const override { return 2; }
  bool needs_wall_clock() const override { return true; }
  void start() override;
  void output(const Context& c, std::span<Vector> y) override;
  void update(const Context& c, VecMap xd_next) override;
  std::vector<std::string> report() const override;

 private:
  struct Link;
  double rate_;
  std::string ns_, topic_;
  std::vector<std::string> left_, right_;
  std::unique_ptr<Link> link_;
};

}  // namespace aidrive
