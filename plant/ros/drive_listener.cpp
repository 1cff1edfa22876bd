#include "plant/ros/drive_listener.hpp"

#include <jackal_msgs/Drive.h>

#include <mutex>

#include "plant/ros/queue_node.hpp"

namespace aidrive::ros_io {

struct DriveListener::Impl {
  QueueNode node;
  ros::Subscriber sub;
  mutable std::mutex m;
  DriveSample latest;

  explicit Impl(const std::string& ns) : node(ns) {}
  void on_drive(const jackal_msgs::Drive::ConstPtr& msg) {
    const auto now = Clock::now();
    std::lock_guard<std::mutex> lock(m);
    ++latest.received;
    latest.mode = msg->mode;
    latest.drivers[0] = msg->drivers[jackal_msgs::Drive::LEFT];
    latest.drivers[1] = msg->drivers[jackal_msgs::Drive::RIGHT];
    latest.at = now;
  }
};

DriveListener::DriveListener(const std::string& ns, const std::string& topic)
    : impl_(std::make_unique<Impl>(ns)) {
  impl_->sub = impl_->node.handle().subscribe(topic, 5, &Impl::on_drive, impl_.get(),
                                              ros::TransportHints().tcpNoDelay());
  impl_->node.spin();
}

DriveListener::~DriveListener() {
  stop();
}

void DriveListener::sample(DriveSample& s) const {
  std::lock_guard<std::mutex> lock(impl_->m);
  s = impl_->latest;
}

void DriveListener::stop() {
  impl_->node.stop();
}

std::string DriveListener::topic() const {
  return impl_->sub.getTopic();
}

}  // namespace aidrive::ros_io
