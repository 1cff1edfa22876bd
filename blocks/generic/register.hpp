#pragma once

#include "engine/registry.hpp"

namespace aidrive {

/// Adds every block type of this library to `registry`.
void register_generic_blocks(Registry& registry);

}  // namespace aidrive
