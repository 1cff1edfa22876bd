#include "tests/ros/ros_fixture.hpp"

namespace aidrive::test {

const Roscore& process_master() {
  static const Roscore master(ros_packages());
  static const bool installed = (master.install(), true);
  (void)installed;
  return master;
}

std::string ros_packages() {
  return AIDRIVE_ROS_PACKAGES;
}
std::string aidrive_cli() {
  return AIDRIVE_CLI;
}
std::string jackal_sim_node() {
  return AIDRIVE_JACKAL_SIM_NODE;
}
std::string source_file(const std::string& relative) {
  return std::string(AIDRIVE_SOURCE_DIR) + "/" + relative;
}

}  // namespace aidrive::test
