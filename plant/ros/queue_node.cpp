#include "plant/ros/queue_node.hpp"

namespace aidrive::ros_io {

namespace {
// How long the thread waits for a callback before it looks at its stop flag.
const ros::WallDuration kPoll(0.002);
}  // namespace

QueueNode::QueueNode(const std::string& ns) : nh_(ns) {
  nh_.setCallbackQueue(&queue_);
}

QueueNode::~QueueNode() {
  stop();
}

void QueueNode::spin() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    while (running_.load()) queue_.callAvailable(kPoll);
  });
}

void QueueNode::stop() {
  running_.store(false);
  if (thread_.joinable()) thread_.join();
}

}  // namespace aidrive::ros_io
