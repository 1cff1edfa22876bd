// The tune file: strict keys with file:line:col, parameter paths and their start
// values from the diagram, and the overrides that set them.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "analysis/tune.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/sim_helpers.hpp"

#ifdef AIDRIVE_WITH_TUNE
using namespace aidrive;

namespace {

std::string tune_file(const std::string& name, const std::string& body) {
  const std::string dir = test::fresh_dir(name);
  const std::string path = dir + "/tune.yaml";
  std::ofstream(path) << body;
  return path;
}

std::string toy_body(const std::string& parameters, const std::string& extra = "") {
  return fmt::format(R"(tune: t
parameters:
{}
scenarios:
  - {{name: step, diagram: {}}}
metrics:
  - {{name: iae, kind: iae, signal: "motor.out[0]", target: "cmd.out[0]", from: 0.2}}
objective:
  - {{metric: iae}}
budget: {{evaluations: 3}}
{})",
                     parameters, test::source_path("examples/tune/first_order.yaml"), extra);
}

std::string error_of(const std::string& path) {
  try {
    load_tune(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a tune file's unknown key is an error at its file:line:col with the nearest key",
          "[analysis][tune]") {
  const std::string top = tune_file(
      "tune_key_top", toy_body("  - {path: layer.kappa_a, min: 0.001, max: 0.1}", "budgte: 3\n"));
  const std::string e1 = error_of(top);
  CHECK(e1.find(top + ":11:1") != std::string::npos);
  CHECK(e1.find("unknown tune key 'budgte'") != std::string::npos);
  CHECK(e1.find("did you mean 'budget'") != std::string::npos);
  const std::string nested = tune_file(
      "tune_key_nested", toy_body("  - {path: layer.kappa_a, min: 0.001, max: 0.1, scal: log}"));
  const std::string e2 = error_of(nested);
  CHECK(e2.find(nested + ":3:") != std::string::npos);
  CHECK(e2.find("unknown parameter key 'scal'") != std::string::npos);
  const std::string metric = tune_file(
      "tune_key_metric",
      toy_body("  - {path: layer.kappa_a, min: 0.001, max: 0.1}",
               "constraints:\n  - {metric: overshot, max: 5}\n"));
  CHECK(error_of(metric).find("there is no metric 'overshot'") != std::string::npos);
  const std::string bounds =
      tune_file("tune_bounds", toy_body("  - {path: layer.kappa_a, min: 0, max: 0.1, scale: log}"));
  CHECK(error_of(bounds).find("a log scale needs min > 0") != std::string::npos);
}

TEST_CASE("a tune file's experiments must name a study and its runs, at file:line:col",
          "[analysis][tune]") {
  const std::string dir = test::fresh_dir("tune_experiments_keys");
  const std::string study = dir + "/exp.yaml";
  std::ofstream(study) << "study: exp\nruns:\n  - {name: a, diagram: "
                       << test::source_path("examples/tune/first_order.yaml")
                       << "}\nmetrics:\n  - {name: p, kind: peak, signal: \"motor.out[0]\"}\n";
  const std::string param = "  - {path: layer.kappa_a, min: 0.001, max: 0.1}";
  const std::string good = tune_file(
      "tune_experiments_good", toy_body(param, "experiments: {study: " + study + ", runs: [a]}\n"));
  CHECK(load_tune(good).experiment_runs == std::vector<std::string>{"a"});
  const std::string unknown_run = tune_file(
      "tune_experiments_run", toy_body(param, "experiments: {study: " + study + ", runs: [a, b]}\n"));
  const std::string e1 = error_of(unknown_run);
  CHECK(e1.find(unknown_run + ":11:") != std::string::npos);
  CHECK(e1.find("has no run 'b'") != std::string::npos);
  const std::string typo = tune_file(
      "tune_experiments_typo", toy_body(param, "experiments: {study: " + study + ", run: [a]}\n"));
  CHECK(error_of(typo).find("unknown experiments key 'run'") != std::string::npos);
}

TEST_CASE("tune parameters start at the diagram's values and set whole lists element-wise",
          "[analysis][tune]") {
  const std::string path =
      tune_file("tune_starts", toy_body("  - {path: layer.kappa_a, min: 0.001, max: 0.1}\n"
                                        "  - {path: \"layer.sigma_y[1]\", min: 1, max: 1000, scale: log}\n"
                                        "  - {path: layer.tau, min: 0.01, max: 1, start: 0.2}"));
  TuneSpec spec = load_tune(path);
  REQUIRE(spec.parameters.size() == 3);
  CHECK(spec.parameters[1].element == 1);
  resolve_starts(spec, test::all_blocks(), {});
  CHECK(spec.parameters[0].start == 0.003);  // examples/tune/first_order.yaml
  CHECK(spec.parameters[1].start == 100);
  CHECK(spec.parameters[2].start == 0.2);    // given
  const LoadedDiagram d = load_diagram_file(test::source_path("examples/tune/first_order.yaml"),
                                            test::all_blocks());
  const auto sets = parameter_overrides(spec, {0.02, 7, 0.3}, d);
  REQUIRE(sets.size() == 3);
  CHECK(sets[0].key == "layer.kappa_a");
  CHECK(std::stod(sets[0].value) == 0.02);
  CHECK(sets[2].key == "layer.sigma_y");
  CHECK(sets[2].value == "[0.01, 7]");
  // Two elements of one list: each starts at its own value, and one override sets both.
  const std::string two =
      tune_file("tune_two_elements",
                toy_body("  - {path: \"layer.sigma_y[0]\", min: 0.001, max: 1, scale: log}\n"
                         "  - {path: \"layer.sigma_y[1]\", min: 1, max: 1000, scale: log}"));
  TuneSpec pair = load_tune(two);
  resolve_starts(pair, test::all_blocks(), {});
  CHECK(pair.parameters[0].start == 0.01);
  CHECK(pair.parameters[1].start == 100);
  const auto both = parameter_overrides(pair, {0.5, 7}, d);
  REQUIRE(both.size() == 1);
  CHECK(both[0].value == "[0.5, 7]");
  // An element beyond the list: the error says what the diagram's value is.
  const std::string beyond =
      tune_file("tune_beyond", toy_body("  - {path: \"layer.sigma_y[2]\", min: 1, max: 1000}"));
  TuneSpec past = load_tune(beyond);
  CHECK_THROWS_WITH(resolve_starts(past, test::all_blocks(), {}),
                    Catch::Contains("is a list of 2 elements, so it has no element 2"));
  // A parameter the diagram leaves to its default needs a start.
  const std::string no_value =
      tune_file("tune_no_value", toy_body("  - {path: layer.kappa_v, min: 0.1, max: 10}"));
  TuneSpec missing = load_tune(no_value);
  CHECK_THROWS_WITH(resolve_starts(missing, test::all_blocks(), {}),
                    Catch::Contains("give its start"));
}
#endif
