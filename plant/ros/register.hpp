// The ROS 1 block library (plant/ros): jackal_ros, and the blocks of jackal_sim_node.
// This header has no ROS include: the CLI includes it when built with ROS.
#pragma once

#include "engine/registry.hpp"

namespace aidrive {

/// Adds the ROS block types. Call it after register_plant_blocks(): jackal_ros
/// then accepts (and ignores) every jackal_sim parameter, so that one plant entry
/// serves both (`--set plant.type=jackal_ros`).
void register_ros_blocks(Registry& registry);

}  // namespace aidrive
