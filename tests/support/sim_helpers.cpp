#include "tests/support/sim_helpers.hpp"

#include "blocks/ai/register.hpp"
#include "blocks/generic/register.hpp"
#include "plant/register.hpp"

namespace aidrive::test {

const Registry& all_blocks() {
  static const Registry registry = [] {
    Registry r;
    register_generic_blocks(r);
    register_ai_blocks(r);
    register_plant_blocks(r);
    return r;
  }();
  return registry;
}

RunResult run_yaml(const std::string& yaml, const std::vector<Override>& overrides) {
  LoadedDiagram d = load_diagram_string(yaml, all_blocks(), overrides);
  RunResult result;
  Simulator sim(*d.diagram, d.time);
  sim.set_log(&result.log, d.log);
  result.stats = sim.run();
  return result;
}

std::string source_path(const std::string& relative) {
  return std::string(AIDRIVE_SOURCE_DIR) + "/" + relative;
}

}  // namespace aidrive::test
