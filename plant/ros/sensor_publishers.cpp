#include "plant/ros/sensor_publishers.hpp"

#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>

#include <algorithm>

namespace aidrive::ros_io {

namespace {
constexpr int kQueue = 10;
}

struct JointStatesPublisher::Impl {
  ros::Publisher pub;
  sensor_msgs::JointState msg;
  std::vector<int> side;  // of each joint in msg.name: 0 left, 1 right
  long published = 0;
};

JointStatesPublisher::JointStatesPublisher(const std::string& ns, const std::string& topic,
                                           const std::vector<std::string>& left,
                                           const std::vector<std::string>& right)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  for (std::size_t i = 0; i < std::max(left.size(), right.size()); ++i) {
    if (i < left.size()) I.msg.name.push_back(left[i]), I.side.push_back(0);
    if (i < right.size()) I.msg.name.push_back(right[i]), I.side.push_back(1);
  }
  I.msg.position.assign(I.side.size(), 0.0);
  I.msg.velocity.assign(I.side.size(), 0.0);
  I.msg.effort.assign(I.side.size(), 0.0);
  I.pub = ros::NodeHandle(ns).advertise<sensor_msgs::JointState>(topic, kQueue);
}

JointStatesPublisher::~JointStatesPublisher() = default;

void JointStatesPublisher::publish(const double speed[2], const double angle[2]) {
  Impl& I = *impl_;
  I.msg.header.stamp = ros::Time::now();
  for (std::size_t j = 0; j < I.side.size(); ++j) {
    I.msg.velocity[j] = speed[I.side[j]];
    I.msg.position[j] = angle[I.side[j]];
  }
  I.pub.publish(I.msg);
  ++I.published;
}

void JointStatesPublisher::publish_raw(const std::vector<std::string>& names,
                                       const std::vector<double>& velocity) {
  sensor_msgs::JointState msg;
  msg.header.stamp = ros::Time::now();
  msg.name = names;
  msg.velocity = velocity;
  msg.position.assign(names.size(), 0.0);
  impl_->pub.publish(msg);
  ++impl_->published;
}

int JointStatesPublisher::subscribers() const {
  return static_cast<int>(impl_->pub.getNumSubscribers());
}
long JointStatesPublisher::published() const {
  return impl_->published;
}
std::string JointStatesPublisher::topic() const {
  return impl_->pub.getTopic();
}

struct ImuPublisher::Impl {
  ros::Publisher pub;
  sensor_msgs::Imu msg;
  long published = 0;
};

ImuPublisher::ImuPublisher(const std::string& ns, const std::string& topic,
                           const std::string& frame_id, double gravity)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.msg.header.frame_id = frame_id;
  I.msg.orientation.w = 1.0;
  I.msg.orientation_covariance[0] = -1.0;  // no orientation estimate
  I.msg.linear_acceleration.z = gravity;
  I.pub = ros::NodeHandle(ns).advertise<sensor_msgs::Imu>(topic, kQueue);
}

ImuPublisher::~ImuPublisher() = default;

void ImuPublisher::publish(double gyro_z, double acc_x, double acc_y) {
  Impl& I = *impl_;
  I.msg.header.stamp = ros::Time::now();
  I.msg.angular_velocity.z = gyro_z;
  I.msg.linear_acceleration.x = acc_x;
  I.msg.linear_acceleration.y = acc_y;
  I.pub.publish(I.msg);
  ++I.published;
}

int ImuPublisher::subscribers() const {
  return static_cast<int>(impl_->pub.getNumSubscribers());
}
long ImuPublisher::published() const {
  return impl_->published;
}
std::string ImuPublisher::topic() const {
  return impl_->pub.getTopic();
}

}  // namespace aidrive::ros_io
