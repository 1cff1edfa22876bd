#pragma once

#include "engine/registry.hpp"

namespace aidrive {

/// Adds every block type of this library to `registry`.
void register_ai_blocks(Registry& registry);

}  // namespace aidrive
