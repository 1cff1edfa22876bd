// `aidrive tune` as a user runs it: the exit codes (0 feasible, 3 infeasible with the
// binding constraint named, 2 bad input), the outputs and a --help that tells them.
#include <fmt/format.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "tests/support/cli_helpers.hpp"
#include "tests/support/sim_helpers.hpp"

namespace fs = std::filesystem;
using namespace aidrive;

namespace {

std::string toy_file(const std::string& dir, const std::string& constraints) {
  const std::string path = dir + "/toy.yaml";
  std::ofstream(path) << fmt::format(
      R"(tune: toy
out: {}/out
parameters:
  - {{path: layer.kappa_a, min: 1.0e-4, max: 0.1, scale: log}}
scenarios:
  - {{name: step, diagram: {}}}
metrics:
  - {{name: iae, kind: iae, signal: "motor.out[0]", target: "cmd.out[0]", from: 0.2}}
  - {{name: settling, kind: settling_time, signal: "motor.out[0]", target: "1", from: 0.2}}
objective:
  - {{metric: iae}}
constraints:
{}
budget: {{evaluations: 6}}
)",
      dir, test::source_path("examples/tune/first_order.yaml"), constraints);
  return path;
}

}  // namespace

#ifdef AIDRIVE_WITH_TUNE
TEST_CASE("aidrive tune writes the overlay, the journal and the report, exit 0 when feasible",
          "[cli][tune]") {
  const std::string dir = test::fresh_dir("tune_ok");
  const auto r = test::aidrive_cli(
      "tune " + toy_file(dir, "  - {metric: settling, max: 1.5}") + " --no-figures -j1 2>&1");
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("layer.kappa_a = ") != std::string::npos);
  for (const char* f : {"tuned.yaml", "journal.csv", "REPORT.md", "validation.csv"})
    CHECK(fs::exists(dir + "/out/" + f));
  const std::string report = test::file_bytes(dir + "/out/REPORT.md");
  CHECK(report.find("every constraint holds") != std::string::npos);
  CHECK(report.find("step-tuned") != std::string::npos);  // the validation run
  // The overlay's set list runs the tuned diagram.
  const std::string overlay = test::file_bytes(dir + "/out/tuned.yaml");
  const auto at = overlay.find("set: [\"layer.kappa_a=") + 7;
  REQUIRE(at > 7);
  const std::string set = overlay.substr(at, overlay.find('"', at) - at);
  const auto run = test::aidrive_cli("run " + test::source_path("examples/tune/first_order.yaml") +
                                     " --no-plot -q --out " + dir + "/run --set " + set);
  INFO(run.out);
  CHECK(run.code == 0);
}

TEST_CASE("aidrive tune of an infeasible specification exits 3 naming the binding constraint",
          "[cli][tune]") {
  const std::string dir = test::fresh_dir("tune_infeasible");
  // 50 Hz encoders: no loop settles within 10 ms of the step.
  const auto r = test::aidrive_cli(
      "tune " + toy_file(dir, "  - {metric: settling, max: 0.01}") + " --no-figures -j1 2>&1");
  INFO(r.out);
  CHECK(r.code == 3);
  CHECK(r.out.find("infeasible: the best point found violates settling@step<=0.01") !=
        std::string::npos);
  const std::string report = test::file_bytes(dir + "/out/REPORT.md");
  CHECK(report.find("**infeasible**") != std::string::npos);
  CHECK(report.find("`settling@step<=0.01`") != std::string::npos);
  CHECK(fs::exists(dir + "/out/tuned.yaml"));  // the best infeasible point, still written
}

TEST_CASE("aidrive tune of a bad tune file exits 2 at its file:line", "[cli][tune]") {
  const std::string dir = test::fresh_dir("tune_bad");
  const std::string path = toy_file(dir, "  - {metric: settling, maks: 1}");
  const auto r = test::aidrive_cli("tune " + path + " 2>&1");
  CHECK(r.code == 2);
  CHECK(r.out.find(path + ":13:") != std::string::npos);
  CHECK(r.out.find("unknown constraint key 'maks'") != std::string::npos);
}

TEST_CASE("aidrive tune --help tells the exit codes, the journal and --resume", "[cli][tune]") {
  const auto r = test::aidrive_cli("tune --help");
  CHECK(r.code == 0);
  for (const char* s : {"--resume", "--budget-scale", "--jobs", "journal.csv", "3 when", "130",
                        "batch", "--on", "--partition", "--max-parallel", "--runs-per-task",
                        "--sbatch", "--slurm-aidrive"})
    CHECK(r.out.find(s) != std::string::npos);
}

TEST_CASE("aidrive tune --on slurm without sbatch is a runtime error, not failed evaluations",
          "[cli][tune]") {
  const std::string dir = test::fresh_dir("tune_no_sbatch");
  const auto r = test::aidrive_cli(
      "tune " + toy_file(dir, "  - {metric: settling, max: 1.5}") + " --on slurm 2>&1",
      "env PATH=/nonexistent");
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK(r.out.find("sbatch") != std::string::npos);
  // The journal holds its header only: no evaluation was taken for a failed one.
  const std::string journal = test::file_bytes(dir + "/out/journal.csv");
  CHECK(std::count(journal.begin(), journal.end(), '\n') == 1);
}

TEST_CASE("aidrive tune's SLURM options without --on slurm are bad input (exit 2)",
          "[cli][tune]") {
  const std::string dir = test::fresh_dir("tune_slurm_options");
  const auto r = test::aidrive_cli(
      "tune " + toy_file(dir, "  - {metric: settling, max: 1.5}") + " --partition gpu 2>&1");
  CHECK(r.code == 2);
  CHECK(r.out.find("need --on slurm") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out/journal.csv"));  // nothing ran
}
#endif
