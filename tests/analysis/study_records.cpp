// A study's traces: one run record per run (which runs again to the same log)
// and a manifest; figures skipped with a warning when gnuplot is missing.
#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "analysis/study.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/sim_helpers.hpp"

namespace fs = std::filesystem;

namespace {

aidrive::Study oscillator_study(const fs::path& dir) {
  auto study = aidrive::load_study(aidrive::test::source_path("examples/oscillator_study.yaml"));
  fs::remove_all(dir);
  study.figures_dir = (dir / "figures").string();
  study.report = (dir / "RESULTS.md").string();
  study.csv = (dir / "RESULTS.csv").string();
  study.logs_dir = (dir / "logs").string();
  for (auto& r : study.runs) r.diagram = aidrive::test::source_path(r.diagram);
  return study;
}

}  // namespace

TEST_CASE("a study writes a record per run and a manifest", "[analysis][study][record]") {
  const fs::path dir = fs::temp_directory_path() / "aidrive_study_records";
  auto study = oscillator_study(dir);
  aidrive::StudyOptions opt;
  opt.figures = false;
  opt.only = "damping-1";
  opt.overrides = {aidrive::parse_override("time.duration=5")};
  auto out = aidrive::run_study(study, aidrive::test::all_blocks(), opt);
  REQUIRE(out.size() == 1);
  const std::string run_dir = study.logs_dir + "/damping-1.0";
  const YAML::Node rec = YAML::LoadFile(run_dir + "/run.yaml")["record"];
  CHECK(rec["study"]["run"].as<std::string>() == "damping-1.0");
  CHECK(rec["overrides"].size() == 3);  // the defaults', the run's, then the command line's
  CHECK(rec["overrides"][2].as<std::string>() == "time.duration=5");
  CHECK(rec["status"]["exit"].as<int>() == 0);
  const YAML::Node manifest = YAML::LoadFile(study.logs_dir + "/study.yaml");
  CHECK(manifest["study"].as<std::string>() == "oscillator_study");
  REQUIRE(manifest["runs"].size() == 1);
  CHECK(manifest["runs"][0]["record"].as<std::string>() == "damping-1.0/run.yaml");
  CHECK(manifest["runs"][0]["ok"].as<bool>());
  CHECK(manifest["aidrive"]["commit"]);
  // The record runs again to the same log.
  auto again = aidrive::test::aidrive_cli("run " + run_dir + "/run.yaml --no-plot -q --out " +
                                          (dir / "again").string());
  INFO(again.out);
  REQUIRE(again.code == 0);
  CHECK(aidrive::test::file_bytes((dir / "again/log.csv").string()) ==
        aidrive::test::file_bytes(run_dir + "/log.csv"));
}

TEST_CASE("a study without gnuplot skips its figures with a warning", "[analysis][study][plot]") {
  const fs::path dir = fs::temp_directory_path() / "aidrive_study_no_gnuplot";
  auto study = oscillator_study(dir);
  aidrive::StudyOptions opt;
  opt.only = "damping-4";
  std::vector<std::string> lines;
  opt.progress = [&](const std::string& line) { lines.push_back(line); };
  setenv("AIDRIVE_GNUPLOT", "/nonexistent/gnuplot", 1);
  std::vector<aidrive::RunOutcome> out;
  CHECK_NOTHROW(out = aidrive::run_study(study, aidrive::test::all_blocks(), opt));
  unsetenv("AIDRIVE_GNUPLOT");
  REQUIRE(out.size() == 1);
  CHECK(out[0].ok);
  CHECK(out[0].figure.empty());
  REQUIRE(lines.size() == 2);
  CHECK(lines.back().find("warning: figures skipped") != std::string::npos);
  CHECK(fs::exists(study.report));
}

TEST_CASE("a run's skip_metrics leaves those metrics without a value, and must name the study's",
          "[analysis][study]") {
  const fs::path dir = fs::temp_directory_path() / "aidrive_study_skip";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string diagram = aidrive::test::source_path("examples/damped_oscillator.yaml");
  auto write = [&](const std::string& skip) {
    const std::string path = (dir / "skip.yaml").string();
    std::ofstream(path) << "study: skip\nlogs: " << (dir / "logs").string()
                        << "\nreport: " << (dir / "RESULTS.md").string()
                        << "\nfigures: " << (dir / "figures").string() << "\nruns:\n"
                        << "  - {name: all, diagram: " << diagram << ", set: [time.duration=2]}\n"
                        << "  - {name: some, diagram: " << diagram
                        << ", set: [time.duration=2], skip_metrics: [" << skip << "]}\n"
                        << "metrics:\n  - {name: final, kind: mean, signal: \"plant.out[0]\"}\n"
                        << "  - {name: peak, kind: peak, signal: \"plant.out[0]\"}\n";
    return path;
  };
  auto study = aidrive::load_study(write("final"));
  REQUIRE(study.runs[1].skip_metrics == std::vector<std::string>{"final"});
  aidrive::StudyOptions opt;
  opt.figures = false;
  const auto out = aidrive::run_study(study, aidrive::test::all_blocks(), opt);
  REQUIRE(out.size() == 2);
  CHECK(out[0].values.at("final").has_value());
  CHECK_FALSE(out[1].values.at("final").has_value());
  CHECK(out[1].values.at("peak").has_value());
  CHECK_THROWS_WITH(aidrive::load_study(write("fnal")),
                    Catch::Contains("run 'some': skip_metrics names 'fnal', not a metric"));
}
