#include "plant/robot_block.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace aidrive::robot_io {

bool joint_states_trigger(const Params& p) {
  const std::string t = p.string("trigger", "none");
  if (t != "none" && t != "joint_states")
    p.fail("trigger", "expected none or joint_states, got '" + t + "'");
  return t == "joint_states";
}

void add_ignored_sim_params(BlockDoc& d, const BlockDoc* sim, const std::string& type) {
  if (!sim) return;
  for (const auto& p : sim->params) {
    const bool own = std::any_of(d.params.begin(), d.params.end(),
                                 [&](const ParamDoc& q) { return q.name == p.name; });
    if (!own)
      d.params.push_back({p.name, "-", "(simulation only; ignored by " + type + ") " + p.doc});
  }
}

std::string silence(const std::string& topic, double age, double timeout, const StreamStats& s) {
  if (s.rejected_since_accepted == 0)
    return fmt::format("no {} for {:.3f} s (timeout {} s)", topic, age, timeout);
  return fmt::format("no valid {} for {:.3f} s (timeout {} s): {} arrived and were rejected ({})",
                     topic, age, timeout, s.rejected_since_accepted, s.first_since_accepted);
}

std::string stop_cause(const std::string& reason, bool interrupted) {
  if (!reason.empty()) return reason;
  return interrupted ? "interrupted" : "the run ended with an error";
}

}  // namespace aidrive::robot_io
