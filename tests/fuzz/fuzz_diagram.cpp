// libFuzzer target for the diagram loader and the `--set` parser: the input
// and the contract are described in harness.hpp; build and run: docs/hardening.md.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "tests/fuzz/harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    aidrive::fuzz::exercise_diagram(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const std::exception& e) {
    // Anything but an InputError from loading (or a RuntimeError from the run) is a bug.
    std::fprintf(stderr, "fuzz_diagram: escaped exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
