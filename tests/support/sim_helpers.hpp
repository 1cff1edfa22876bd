// Helpers for tests: every block type registered, and running a diagram given
// as YAML text into memory.
#pragma once

#include <string>
#include <vector>

#include "engine/csv_log.hpp"
#include "engine/loader.hpp"
#include "engine/registry.hpp"

namespace aidrive::test {

/// A registry with every block library linked into the tests.
const Registry& all_blocks();

struct RunResult {
  MemoryLog log;
  RunStats stats;
};

/// Loads `yaml`, runs it to its duration and returns its log (the file's `log:`
/// section, or every output at 100 Hz when it has none).
RunResult run_yaml(const std::string& yaml, const std::vector<Override>& overrides = {});

/// Path of a file in the source tree.
std::string source_path(const std::string& relative);

}  // namespace aidrive::test
