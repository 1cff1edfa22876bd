// The latest jackal_msgs/Drive on a topic (jackal_sim_node's /cmd_drive), received
// on its own thread. Built as C++17 (aidrive_ros_link); standard-library interface.
#pragma once

#include <memory>
#include <string>

#include "plant/ros/ros_node.hpp"

namespace aidrive::ros_io {

struct DriveSample {
  long received = 0;      ///< messages so far (0: none yet)
  signed char mode = -1;  ///< of the latest message
  double drivers[2] = {0.0, 0.0};
  Clock::time_point at{};  ///< arrival of the latest message
};

class DriveListener {
 public:
  DriveListener(const std::string& ns, const std::string& topic);  ///< ensure_node() first
  ~DriveListener();
  void sample(DriveSample& s) const;
  void stop();
  std::string topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aidrive::ros_io
