#include "tests/support/cli_helpers.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "tests/support/sim_helpers.hpp"

namespace aidrive::test {

namespace fs = std::filesystem;

CliResult aidrive_cli(const std::string& args, const std::string& prefix) {
  std::string cmd =
      (prefix.empty() ? "" : prefix + " ") + std::string(AIDRIVE_CLI) + " " + args + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string fresh_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("aidrive_cli_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

int interrupted_example_run(const std::string& out_dir) {
  const std::string cmd = "timeout --preserve-status -s INT 1 " + std::string(AIDRIVE_CLI) +
                          " run " + source_path("examples/damped_oscillator.yaml") +
                          " --wall-clock --set time.duration=30 --out " + out_dir +
                          " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> journal_rows_without_wall_time(const std::string& path) {
  std::istringstream in(file_bytes(path));
  std::vector<std::string> rows;
  std::string line;
  std::getline(in, line);  // the header: stage, index, phase, status, objective, penalised, wall
  while (std::getline(in, line)) {
    std::size_t at = 0;
    for (int comma = 0; comma < 6; ++comma) at = line.find(',', at) + 1;
    rows.push_back(line.substr(0, at) + line.substr(line.find(',', at)));
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

}  // namespace aidrive::test
