#include "plant/register.hpp"

namespace aidrive {

void register_plant_blocks(Registry& registry) { (void)registry; }

}  // namespace aidrive
