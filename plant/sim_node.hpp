// What the simulated Jackal's robot nodes share, without any middleware: jackal_sim_node
// (ROS 1, plant/ros) and jackal_sim_node2 (ROS 2 over DDS, plant/ros2) each run a diagram
// of I/O blocks around a jackal_sim block named `plant`. Here: the command line (--diagram,
// --on-box, --set, --log, and the node's own options), loading the diagram twice so that
// the I/O blocks get the plant's sensor rates and drive geometry (unless --set gives
// them), the run on the wall clock until a stop request (Ctrl-C, SIGTERM, or `alive()`
// turning false), the summary, and the exit codes: 0 stopped, 1 runtime error, 2 bad input.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "engine/loader.hpp"
#include "engine/registry.hpp"

namespace CLI {
class App;
}

namespace aidrive::sim_node {

/// What the node's diagram says of its plant.
struct PlantFacts {
  double encoder_rate = 0, imu_rate = 0;  ///< Hz: the rates of plant/encoders, plant/imu
  double wheel_radius = 0;                ///< m (0 if the plant entry does not say)
  /// m: the stock diff-drive controller's separation B = wheel_separation_multiplier x
  /// track (0 if the plant entry does not say), as jackal_sim's twist mode.
  double wheel_separation = 0;
};

struct Spec {
  std::string program;  ///< "jackal_sim_node2", in messages
  std::string help;     ///< --help's description
  std::string diagram;  ///< the built-in diagram file
  std::function<void(Registry&)> register_io;  ///< the node's I/O block types
  /// Overrides made from the plant's facts; a key the user --set is left as given.
  std::function<std::vector<Override>(const PlantFacts&)> derived;
  /// The line printed before the run.
  std::function<std::string(const std::string& file, const PlantFacts&)> banner;
  /// The node's own options (optional), and the overrides they make once parsed.
  std::function<void(CLI::App&)> add_options;
  std::function<void(std::vector<Override>&)> option_overrides;
  /// Polled every 50 ms during the run (optional): false ends it as Ctrl-C does.
  std::function<bool()> alive;
};

/// The node's main(): parses argv, runs, reports; returns the exit code.
int main(int argc, char** argv, const Spec& spec);

}  // namespace aidrive::sim_node
