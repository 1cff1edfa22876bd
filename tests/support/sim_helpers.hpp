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

/// Loads the source tree's file `relative` with the overrides `sets` ("key=value", as
/// with --set) and runs it to its duration.
RunResult run_file(const std::string& relative, const std::vector<std::string>& sets = {});

/// The overrides `a` followed by `b`.
std::vector<std::string> plus(std::vector<std::string> a, const std::vector<std::string>& b);

/// Two runs' logs, the signal where they differ most.
struct LogDifference {
  double relative = 0;  ///< largest |other - reference| over the run, over the reference's range
  std::string column;
};
/// Compares every column of two logs of the same diagram (same columns and rows
/// required), each relative to its range in `reference` (at least 1e-6).
LogDifference largest_difference(const MemoryLog& reference, const MemoryLog& other);

/// The deliberate fault of the mutation check (tests/mutation/run.sh): the overrides in
/// the environment variable AIDRIVE_MUTATION ("key=value", several separated by ';')
/// that apply to the diagram text `yaml`: a `block.param` override only when the
/// diagram has a block of that name, `params.`/`time.` ones always. Empty when unset.
std::vector<Override> mutation_overrides(const std::string& yaml);

/// `p` with the AIDRIVE_MUTATION overrides of its block (by name) applied, for tests that
/// build a block directly rather than through a diagram. A value is a number, true/false
/// or else a string; a list is refused with an InputError naming the `--set`.
Params mutated(Params p);

/// Path of a file in the source tree.
std::string source_path(const std::string& relative);
/// The text of the source tree's file `relative` (a diagram to edit before running it).
std::string source_text(const std::string& relative);

/// Mean of a logged column over the rows with t0 <= t < t1 (at least one row required).
double mean_over(const RunResult& r, const std::string& column, double t0, double t1);
/// The value of a logged column at the first row with time >= t (such a row required).
double value_at(const RunResult& r, const std::string& column, double t);

}  // namespace aidrive::test
