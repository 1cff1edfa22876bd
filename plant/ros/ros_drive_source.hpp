// ros_drive_source: the latest jackal_msgs/Drive from /cmd_drive as a command
// [left, right], sampled at `rate` on the wall clock (jackal_sim_node's input, in
// the role of the Jackal's MCU). A message in another mode than `mode`, MODE_NONE,
// a non-finite one, or none for `timeout` gives the zero command; PWM is clamped to
// [-1, 1]. Refused messages are counted and reported.
#pragma once

#include <memory>
#include <string>

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"
#include "plant/ros/drive_command.hpp"

namespace aidrive {

class RosDriveSource : public Block {
 public:
  explicit RosDriveSource(const Params& p);
  ~RosDriveSource() override;
  static BlockDoc doc();

  bool needs_wall_clock() const override { return true; }
  void start() override;
  void output(const Context& c, std::span<Vector> y) override;
  void finish(bool normal) override;
  std::vector<std::string> report() const override;

 private:
  struct Link;
  ros_io::CommandLimits limits_;
  double timeout_;
  std::string ns_, topic_;
  std::unique_ptr<Link> link_;
};

}  // namespace aidrive
