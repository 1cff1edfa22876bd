// The solver registry: time.solver's names, the loader's parse, the error
// message's list, the CLI's --help and `aidrive check` all read this list.
#include <fmt/format.h>

#include "engine/diagram.hpp"
#include "engine/errors.hpp"
#include "engine/solvers/solver.hpp"

// Adding a solver: a new file under engine/solvers/ that defines
// `const SolverInfo& <id>_solver()`, and one line here. Which one a diagram without
// `time.solver` gets is default_solver's rule below.
#define AIDRIVE_SOLVERS(X) \
  X(cvode_bdf)             \
  X(cvode_adams)           \
  X(rosenbrock2)           \
  X(euler)                 \
  X(arkode)                \
  X(rosenbrock3)           \
  /* a new solver: one more line above this one */

namespace aidrive {

#define AIDRIVE_DECLARE_SOLVER(id) const SolverInfo& id##_solver();
AIDRIVE_SOLVERS(AIDRIVE_DECLARE_SOLVER)
#undef AIDRIVE_DECLARE_SOLVER

namespace {
struct Alias {
  const char* old_name;
  const char* name;
  const char* why;
};
// Old names still accepted, each with the reason it went.
constexpr Alias aliases[] = {
    {"ros2", "rosenbrock2", "it reads as ROS 2, the robot middleware"},
};
}  // namespace

const std::vector<const SolverInfo*>& solvers() {
#define AIDRIVE_LIST_SOLVER(id) &id##_solver(),
  static const std::vector<const SolverInfo*> all{AIDRIVE_SOLVERS(AIDRIVE_LIST_SOLVER)};
#undef AIDRIVE_LIST_SOLVER
  return all;
}

std::string solver_names() {
  const auto& all = solvers();
  std::string names;
  for (std::size_t i = 0; i < all.size(); ++i)
    names += fmt::format("{}{}", i == 0 ? "" : i + 1 == all.size() ? " or " : ", ", all[i]->name);
  return names;
}

const SolverInfo& find_solver(const std::string& name, std::string* note) {
  for (const SolverInfo* s : solvers())
    if (name == s->name) return *s;
  for (const Alias& a : aliases)
    if (name == a.old_name) {
      if (note)
        *note = fmt::format("solver '{}' is deprecated ({}): use '{}'", a.old_name, a.why, a.name);
      return find_solver(a.name);
    }
  throw InputError(fmt::format("unknown solver '{}'; expected {}", name, solver_names()));
}

bool discrete_output_drives_continuous_state(const Diagram& d) {
  const int n = static_cast<int>(d.slots.size());
  std::vector<std::vector<int>> consumers(n);
  for (int s = 0; s < n; ++s)
    for (const auto& src : d.slots[s].sources) consumers[src.first].push_back(s);
  auto discrete = [&](int s) { return d.slots[s].block->sample_time().is_discrete(); };
  for (int s = 0; s < n; ++s) {
    if (!discrete(s)) continue;
    std::vector<int> stack = consumers[s], seen(n, 0);
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      if (seen[c] || discrete(c)) continue;  // a discrete block holds its output: a path ends
      seen[c] = 1;
      if (d.slots[c].xc_size > 0) return true;
      stack.insert(stack.end(), consumers[c].begin(), consumers[c].end());
    }
  }
  return false;
}

// The rule, in one place (docs/engine.md, "The default solver").
SolverChoice default_solver(const Diagram& d) {
  if (d.xc_total == 0) return {&find_solver("cvode-bdf"), "no continuous state: no solver runs"};
  if (discrete_output_drives_continuous_state(d))
    return {&find_solver("rosenbrock3"),
            "a discrete output drives continuous states (a reset at every hit that changes "
            "it): rosenbrock3, one-step and error-controlled, the fastest such solver measured "
            "on such diagrams"};
  return {&find_solver("cvode-bdf"),
          "the default for a diagram whose continuous states no discrete output drives "
          "(no resets at the hits): variable-order BDF keeps its history"};
}

}  // namespace aidrive
