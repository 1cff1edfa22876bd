// Running the aidrive command from a test, as a user runs it.
#pragma once

#include <string>
#include <vector>

namespace aidrive::test {

struct CliResult {
  int code;         ///< exit status (-1 if it did not exit normally)
  std::string out;  ///< stdout and stderr
};

/// Runs `aidrive ARGS` through the shell (ARGS may hold redirections, and
/// `prefix` e.g. "env PATH=/nowhere" goes before the program).
CliResult aidrive_cli(const std::string& args, const std::string& prefix = {});
/// A fresh, empty directory under the system's temporary directory.
std::string fresh_dir(const std::string& name);
/// Runs the damped-oscillator example on the wall clock into `out_dir`, sends it
/// SIGINT after 1 s and returns its exit status (-1 if it did not exit normally).
int interrupted_example_run(const std::string& out_dir);
/// A whole file's bytes ("" if it cannot be read).
std::string file_bytes(const std::string& path);
/// A tune journal's rows (analysis/tune_journal.cpp) without their wall-time column,
/// sorted: the rows of one batch are written in the order their evaluations end.
std::vector<std::string> journal_rows_without_wall_time(const std::string& path);

}  // namespace aidrive::test
