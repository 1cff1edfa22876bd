#include "blocks/ai/register.hpp"

namespace aidrive {

void register_ai_blocks(Registry& registry) { (void)registry; }

}  // namespace aidrive
