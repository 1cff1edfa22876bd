// jackal_sim_node: the simulated Jackal (jackal_sim) served on the real robot's ROS
// topics and rates, for hardware-in-the-loop tests and for users without a robot.
// It runs the diagram config/jackal_sim_node.yaml on the wall clock:
//   /cmd_drive (ros_drive_source) -> jackal_sim -> /joint_states, /imu/data (sinks)
// As the Jackal's MCU, it acts on each Drive message's own mode (jackal_sim's mode
// mcu: velocity -> the MCU PID on wheel speeds, PWM -> the duty, MODE_NONE -> motors
// off). `--mode velocity | pwm` restricts it to one mode (jackal_sim in that mode;
// messages in the other mode are refused: zero command, reported). Exit codes: 0
// stopped (Ctrl-C, SIGTERM, rosnode kill, duration reached), 1 runtime error, 2 bad
// input. The command line, the run and the exit codes are shared with jackal_sim_node2
// (plant/sim_node.hpp).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <memory>

#include "plant/ros/register.hpp"
#include "plant/ros/ros_node.hpp"
#include "plant/sim_node.hpp"

int main(int argc, char** argv) {
  using namespace aidrive;
  // ROS arguments first (__name:=, __ns:=, remappings such as cmd_drive:=/robot/cmd_drive).
  ros_io::init_node(argc, argv, "jackal_sim_node");
  auto mode = std::make_shared<std::string>("any");
  sim_node::Spec spec;
  spec.program = "jackal_sim_node";
  spec.help =
      "jackal_sim_node: the simulated Jackal on the robot's ROS topics (/cmd_drive in; "
      "/joint_states, /imu/data out), on the wall clock.\nExit codes: 0 stopped, 1 runtime "
      "error, 2 bad input.";
  spec.diagram = AIDRIVE_NODE_DIAGRAM;
  spec.register_io = register_ros_blocks;
  spec.add_options = [mode](CLI::App& app) {
    app.add_option("--mode", *mode,
                   "Drive modes accepted: any (default: each message in its own mode, as the "
                   "Jackal's MCU), or only velocity (MCU PID on wheel speeds) or only pwm")
        ->check(CLI::IsMember({"any", "velocity", "pwm"}));
  };
  // "any": each message in its own mode (the diagram's default: drive any, plant mcu).
  spec.option_overrides = [mode](std::vector<Override>& o) {
    if (*mode == "any") return;
    o.push_back({"plant.mode", *mode});
    o.push_back({"drive.mode", *mode});
  };
  // The sinks publish at the rates of the plant's own sensor blocks.
  spec.derived = [](const sim_node::PlantFacts& f) {
    return std::vector<Override>{{"joint_states.rate", fmt::format("{}", f.encoder_rate)},
                                 {"imu.rate", fmt::format("{}", f.imu_rate)}};
  };
  spec.banner = [](const std::string& file, const sim_node::PlantFacts& f) {
    return fmt::format(
        "jackal_sim_node: jackal_sim ({}) on /joint_states at {} Hz, /imu/data at {} Hz, "
        "listening to /cmd_drive; master {}",
        file, f.encoder_rate, f.imu_rate, ros_io::master_uri());
  };
  // rosnode kill and a lost node name end the run like Ctrl-C.
  spec.alive = [] { return ros_io::node_ok(); };
  return sim_node::main(argc, argv, spec);
}
