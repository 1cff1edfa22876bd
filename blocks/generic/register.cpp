#include "blocks/generic/register.hpp"

namespace aidrive {

void register_generic_blocks(Registry& registry) { (void)registry; }

}  // namespace aidrive
