#include "plant/ros/drive_recorder.hpp"

#include <jackal_msgs/Drive.h>

#include <mutex>

#include "plant/ros/queue_node.hpp"

namespace aidrive::ros_io {

struct DriveRecorder::Impl {
  QueueNode node{""};
  ros::Subscriber sub;
  std::function<void(const DriveRecord&)> on_record;
  mutable std::mutex m;
  std::vector<DriveRecord> records;
  std::string md5sum, datatype;

  void on_drive(const ros::MessageEvent<jackal_msgs::Drive const>& ev) {
    const auto now = Clock::now();
    const auto& msg = *ev.getConstMessage();
    DriveRecord r{now, msg.mode, msg.drivers[jackal_msgs::Drive::LEFT],
                  msg.drivers[jackal_msgs::Drive::RIGHT]};
    if (on_record) on_record(r);
    std::lock_guard<std::mutex> lock(m);
    records.push_back(r);
    const auto& header = ev.getConnectionHeader();
    if (auto it = header.find("md5sum"); it != header.end()) md5sum = it->second;
    if (auto it = header.find("type"); it != header.end()) datatype = it->second;
  }
};

DriveRecorder::DriveRecorder(const std::string& topic,
                             std::function<void(const DriveRecord&)> on_record, bool tcp_nodelay)
    : impl_(std::make_unique<Impl>()) {
  impl_->on_record = std::move(on_record);
  impl_->sub = impl_->node.handle().subscribe(topic, 1000, &Impl::on_drive, impl_.get(),
                                              ros::TransportHints().tcpNoDelay(tcp_nodelay));
  impl_->node.spin();
}

DriveRecorder::~DriveRecorder() {
  impl_->node.stop();
}

std::vector<DriveRecord> DriveRecorder::records() const {
  std::lock_guard<std::mutex> lock(impl_->m);
  return impl_->records;
}

std::size_t DriveRecorder::count() const {
  std::lock_guard<std::mutex> lock(impl_->m);
  return impl_->records.size();
}

std::string DriveRecorder::md5sum() const {
  std::lock_guard<std::mutex> lock(impl_->m);
  return impl_->md5sum;
}

std::string DriveRecorder::datatype() const {
  std::lock_guard<std::mutex> lock(impl_->m);
  return impl_->datatype;
}

int DriveRecorder::publishers() const {
  return static_cast<int>(impl_->sub.getNumPublishers());
}

std::string DriveRecorder::header_md5sum() {
  return ros::message_traits::MD5Sum<jackal_msgs::Drive>::value();
}
std::string DriveRecorder::header_datatype() {
  return ros::message_traits::DataType<jackal_msgs::Drive>::value();
}
std::string DriveRecorder::header_definition() {
  return ros::message_traits::Definition<jackal_msgs::Drive>::value();
}

}  // namespace aidrive::ros_io
