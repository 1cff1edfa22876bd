// A NodeHandle with its own callback queue, served by its own thread: a block's
// callbacks run as its messages arrive, independently of the simulation thread
// and of any other block of the process.
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <atomic>
#include <string>
#include <thread>

namespace aidrive::ros_io {

class QueueNode {
 public:
  /// Call ensure_node() (or init_node()) first. `ns`: namespace of the names.
  explicit QueueNode(const std::string& ns);
  ~QueueNode();
  QueueNode(const QueueNode&) = delete;
  QueueNode& operator=(const QueueNode&) = delete;

  ros::NodeHandle& handle() { return nh_; }
  /// Starts the thread that runs the callbacks.
  void spin();
  /// Stops it (waits for a running callback to return); idempotent.
  void stop();

 private:
  ros::CallbackQueue queue_;
  ros::NodeHandle nh_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace aidrive::ros_io
