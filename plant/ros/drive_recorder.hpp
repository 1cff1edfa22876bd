// Records every jackal_msgs/Drive on a topic with its arrival time, and the type
// and md5sum its publisher declared in the connection header (what the robot's
// subscriber checks). For tests and the latency benchmark: it watches /cmd_drive
// from outside the run. Built as C++17 (aidrive_ros_link). ensure_node() first.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "plant/ros/ros_node.hpp"

namespace aidrive::ros_io {

struct DriveRecord {
  Clock::time_point at;
  int mode = 0;
  float left = 0.0f, right = 0.0f;
};

class DriveRecorder {
 public:
  /// `on_record` (optional) is called on the recorder's thread for each message.
  /// `tcp_nodelay`: ask the publisher to disable Nagle's algorithm (the robot's MCU
  /// bridge, rosserial_server, does not ask).
  explicit DriveRecorder(const std::string& topic = "cmd_drive",
                         std::function<void(const DriveRecord&)> on_record = {},
                         bool tcp_nodelay = true);
  ~DriveRecorder();
  std::vector<DriveRecord> records() const;
  std::size_t count() const;
  std::string md5sum() const;    ///< declared by the publisher ("" before a message)
  std::string datatype() const;  ///< e.g. "jackal_msgs/Drive"
  int publishers() const;
  /// The md5sum and type of the generated jackal_msgs/Drive header.
  static std::string header_md5sum();
  static std::string header_datatype();
  static std::string header_definition();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aidrive::ros_io
