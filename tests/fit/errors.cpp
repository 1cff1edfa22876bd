// Bad fit files: every error names the file, line and column (exit 2 from the CLI).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "analysis/fit.hpp"
#include "engine/errors.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;
using namespace aidrive::test;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// A folder with a one-block diagram and a two-column recording, and `fit` as fit.yaml.
std::string fit_file(const std::string& fit, const std::string& name) {
  const fs::path dir = fresh_dir("aidrive_fit_" + name);
  std::ofstream(dir / "d.yaml") << "diagram: d\ntime: {duration: 1}\nblocks:\n"
                                   "  src: {type: constant, value: [1]}\n"
                                   "  g: {type: gain, k: 3}\nwires:\n  - src.out -> g.in\n";
  std::ofstream(dir / "r.csv") << "t,u,y\n0,1,2\n0.5,1,2\n1,1,2\n";
  std::ofstream(dir / "fit.yaml") << fit;
  return (dir / "fit.yaml").string();
}

const char* kGood =
    "diagram: d.yaml\n"
    "recordings:\n"
    "  - {file: r.csv}\n"
    "inputs:\n"
    "  - {block: src, columns: [u]}\n"
    "compare:\n"
    "  - {signal: \"g.out[0]\", column: y}\n"
    "parameters:\n"
    "  - {name: g.k, bounds: [0, 10]}\n";

std::string error_of(const std::string& fit) {
  try {
    const FitSpec spec = load_fit(fit);
    FitOptions opt;
    opt.figures = false;
    FitSpec s = spec;
    s.out = (fs::path(fit).parent_path() / "out").string();
    run_fit(s, all_blocks(), opt);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a fit file's unknown key is an error at its line and column, with the nearest name",
          "[fit]") {
  std::string text = kGood;
  text += "optoins: {max_iterations: 3}\n";
  const std::string file = fit_file(text, "e1");
  CHECK_THAT(error_of(file), Contains(file + ":10:1") && Contains("unknown fit key 'optoins'") &&
                                 Contains("options"));
  text = kGood;
  text.replace(text.find("bounds"), 6, "bounce");
  CHECK_THAT(error_of(fit_file(text, "e2")), Contains("fit.yaml:9:17") &&
                                           Contains("unknown parameter key 'bounce'"));
}

TEST_CASE("a fit file's bad entries are errors at their place", "[fit]") {
  std::string text = kGood;
  text.replace(text.find("column: y"), 9, "column: z");
  CHECK_THAT(error_of(fit_file(text, "e3")), Contains("fit.yaml:7:5") && Contains("no column 'z'") &&
                                           Contains("t, u, y"));
  text = kGood;
  text.replace(text.find("g.out[0]"), 8, "g.outt[0]");
  CHECK_THAT(error_of(fit_file(text, "e4")), Contains("g.outt"));
  text = kGood;
  text.replace(text.find("[0, 10]"), 7, "[4, 10]");  // the diagram's k = 3 lies below
  CHECK_THAT(error_of(fit_file(text, "e5")), Contains("fit.yaml:9:5") && Contains("outside its bounds"));
  text = kGood;
  text.replace(text.find("r.csv"), 5, "missing.csv");
  CHECK_THAT(error_of(fit_file(text, "e6")), Contains("fit.yaml:3:12") && Contains("does not exist"));
}

TEST_CASE("aidrive fit exits 2 on a bad fit file and names its line", "[fit][cli]") {
  std::string text = kGood;
  text += "rate: fast\n";
  const std::string file = fit_file(text, "e7");
  const CliResult r = aidrive_cli("fit " + file);
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Contains(file + ":10:7") && Contains("rate must be a number"));
}

TEST_CASE("aidrive fit fits a gain from 3 to the recorded 2 and writes its report", "[fit][cli]") {
  const std::string file = fit_file(kGood, "e8");
  const std::string out = (fs::path(file).parent_path() / "out").string();
  const CliResult r = aidrive_cli("fit " + file + " --no-figures --out " + out);
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("g.k = 2 +- ") && Contains("(start 3)"));
  CHECK(fs::exists(out + "/fit.yaml"));
}

TEST_CASE("a recording's delay: fitted only with bounds and not when held out, and its offset "
          "is never fitted",
          "[fit]") {
  std::string text = kGood;
  text.replace(text.find("{file: r.csv}"), 13, "{file: r.csv, delay: {start: 0}}");
  CHECK_THAT(error_of(fit_file(text, "d1")),
             Contains("fit.yaml:3:26") && Contains("a fitted delay needs bounds"));
  text = kGood;
  text.replace(text.find("{file: r.csv}"), 13,
               "{file: r.csv, delay: {start: 0.5, bounds: [-0.1, 0.1]}}");
  CHECK_THAT(error_of(fit_file(text, "d2")), Contains("fit.yaml:3:34") && Contains("outside its bounds"));
  text = kGood;
  text.replace(text.find("{file: r.csv}"), 13,
               "{file: r.csv}\n  - {file: r.csv, name: held, validation: true, "
               "delay: {bounds: [0, 0.1]}}");
  CHECK_THAT(error_of(fit_file(text, "d3")), Contains("fit.yaml:4:") && Contains("held-out"));
  text = kGood;
  text.replace(text.find("{file: r.csv}"), 13, "{file: r.csv, offset: {fit: true}}");
  CHECK_THAT(error_of(fit_file(text, "d4")), Contains("fit.yaml:3:27") &&
                                           Contains("offset must be a number") &&
                                           Contains("delay"));
  text = kGood;
  text.replace(text.find("{file: r.csv}"), 13, "{file: r.csv, delay: {bound: [0, 1]}}");
  CHECK_THAT(error_of(fit_file(text, "d5")), Contains("unknown recording delay key 'bound'") &&
                                           Contains("bounds"));
}
