#include "plant/ros/ros_node.hpp"

#include <fmt/format.h>
#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcException.h>

#include <mutex>
#include <sstream>

#include "engine/errors.hpp"

namespace aidrive::ros_io {

namespace {
std::mutex g_mutex;
bool g_started = false;

void check_master_and_start() {
  // Subscribing or advertising would wait forever for a missing master: ask first.
  if (!ros::master::check())
    throw RuntimeError(fmt::format(
        "no ROS master answers at ROS_MASTER_URI={} (start roscore, or the robot's ROS, or set "
        "ROS_MASTER_URI and ROS_IP; docs/hardware.md)",
        ros::master::getURI()));
  if (!g_started) {
    ros::start();
    g_started = true;
  }
}
}  // namespace

void init_node(int& argc, char** argv, const std::string& name) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (ros::isInitialized()) return;
  ros::init(argc, argv, name, ros::init_options::NoSigintHandler);
}

void ensure_node() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!ros::isInitialized())
    ros::init(ros::M_string{}, "aidrive",
              ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  check_master_and_start();
  if (!ros::ok())
    throw RuntimeError("the ROS node was shut down (rosnode kill, or a node with the same name)");
}

bool node_ok() {
  return !ros::isStarted() || ros::ok();
}

std::string master_uri() {
  return ros::master::getURI();
}

bool publishers_of(const std::string& topic, std::vector<std::string>& nodes) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", args, result, payload, false)) return false;
  nodes.clear();
  // payload = [publishers, subscribers, services]; publishers = [[topic, [node, ...]], ...]
  try {
    XmlRpc::XmlRpcValue& pubs = payload[0];
    for (int i = 0; i < pubs.size(); ++i) {
      if (static_cast<std::string>(pubs[i][0]) != topic) continue;
      for (int j = 0; j < pubs[i][1].size(); ++j)
        nodes.push_back(static_cast<std::string>(pubs[i][1][j]));
    }
  } catch (const XmlRpc::XmlRpcException&) {
    // A malformed answer: the master answered, the list stays empty.
  }
  return true;
}

std::string name_error(const std::string& name) {
  std::string error;
  return ros::names::validate(name, error) ? std::string() : error;
}

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string s; in >> s;) out.push_back(s);
  return out;
}

}  // namespace aidrive::ros_io
