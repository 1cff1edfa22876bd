// jackal_sim_node2: the simulated Jackal (jackal_sim) served on a ROS 2 J100's DDS
// topics, types and QoS (plant/ros2/ros2_robot_side.hpp), for hardware-in-the-loop
// runs of jackal_ros2 without a robot. It runs config/jackal_sim_node2.yaml on the
// wall clock: cmd_drive -> jackal_sim (mode mcu: each Drive sample in its own mode, as
// the J100's MCU; MODE_NONE -> motors off) -> joint_states, imu; and cmd_vel -> wheel
// speeds in velocity mode (as twist_mux and the platform's diff-drive controller, with
// the plant's wheel radius and wheel_separation_multiplier x track). The command line,
// the run and the exit codes are jackal_sim_node's (plant/sim_node.hpp): 0 stopped
// (Ctrl-C, SIGTERM, duration reached), 1 runtime error, 2 bad input.
#include <fmt/format.h>

#include "plant/ros2/register.hpp"
#include "plant/sim_node.hpp"

int main(int argc, char** argv) {
  using namespace aidrive;
  sim_node::Spec spec;
  spec.program = "jackal_sim_node2";
  spec.help =
      "jackal_sim_node2: the simulated Jackal on a ROS 2 J100's DDS topics (Cyclone DDS, no "
      "ROS 2 needed): <namespace>/platform/motors/cmd_drive and <namespace>/cmd_vel in; "
      "platform/joint_states, sensors/imu_0/data, platform/motors/feedback out, on the wall "
      "clock. The domain is ROS_DOMAIN_ID (or --set robot.domain=N), the namespace j100_0000 "
      "(--set robot.namespace=NS), cmd_vel's type TwistStamped (Jazzy; --set "
      "robot.cmd_vel_type=twist for Humble); CYCLONEDDS_URI chooses the network "
      "interface.\nExit codes: 0 stopped, 1 runtime error, 2 bad input.";
  spec.diagram = AIDRIVE_NODE2_DIAGRAM;
  spec.register_io = register_ros2_blocks;
  // The robot side writes at the rates of the plant's own sensor blocks, and turns cmd_vel
  // into wheel speeds with the plant's geometry.
  spec.derived = [](const sim_node::PlantFacts& f) {
    std::vector<Override> o = {{"robot.joint_states_rate", fmt::format("{}", f.encoder_rate)},
                               {"robot.imu_rate", fmt::format("{}", f.imu_rate)}};
    if (f.wheel_radius > 0) o.push_back({"robot.wheel_radius", fmt::format("{}", f.wheel_radius)});
    if (f.wheel_separation > 0)
      o.push_back({"robot.wheel_separation", fmt::format("{}", f.wheel_separation)});
    return o;
  };
  spec.banner = [](const std::string& file, const sim_node::PlantFacts& f) {
    return fmt::format(
        "jackal_sim_node2: jackal_sim ({}) on DDS: joint states at {} Hz, IMU at {} Hz, reading "
        "cmd_drive and cmd_vel (B = {} m, r = {} m)",
        file, f.encoder_rate, f.imu_rate, f.wheel_separation, f.wheel_radius);
  };
  return sim_node::main(argc, argv, spec);
}
