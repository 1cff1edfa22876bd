// Replays the committed fuzz corpus and every crash reproducer through the
// fuzzed behaviour (tests/fuzz/harness.hpp) with the project's own compiler, so
// a fixed fuzzer finding stays fixed in every build, sanitized or not.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/fuzz/harness.hpp"
#include "tests/support/sim_helpers.hpp"

namespace fs = std::filesystem;

namespace {
std::vector<fs::path> files_in(const std::string& relative) {
  std::vector<fs::path> out;
  const fs::path dir = aidrive::test::source_path(relative);
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename().string()[0] != '.') out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST_CASE("the committed fuzz corpus and every crash reproducer replay within the contract",
          "[hardening][fuzz]") {
  const auto corpus = files_in("tests/fuzz/corpus");
  const auto reproducers = files_in("tests/fuzz/regressions");
  CHECK(corpus.size() >= 50);
  CHECK(reproducers.size() >= 1);
  for (const auto& files : {reproducers, corpus})
    for (const auto& f : files) {
      INFO(f.string());
      CHECK_NOTHROW(aidrive::fuzz::exercise_diagram(read(f)));
    }
}
