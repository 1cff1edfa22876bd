// aidrive fit on synthetic recordings: runs of the shipped Jackal plant with known,
// changed parameters and sensor noise, fitted back from the shipped values.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include "analysis/fit.hpp"
#include "engine/simulator.hpp"
#include "tests/fit/fit_helpers.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;
using namespace aidrive::test;
namespace fs = std::filesystem;

namespace {

// PWM steps of both sides, held (the MCU's duty changes at these instants only).
const char* kCommand =
    "{type: samples, hold: true, times: [0, 0.2, 1.0, 2.0], "
    "values: [[0, 0], [0.15, 0.3], [0.45, -0.2], [-0.3, 0.1]]}";

// The plant on the box, PWM mode, with its encoders at 20 Hz: the diagram fitted.
std::string box_diagram(const std::string& command) {
  return fmt::format(R"(diagram: fit-box
time: {{duration: 3, solver: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}}
blocks:
  cmd: {}
  plant: {{type: jackal_sim, include: {}, mode: pwm, on_box: true}}
wires:
  - cmd.out -> plant.command
log: {{rate: 20, signals: [cmd.out, plant.encoders]}}
)",
                     command, source_path("diagrams/plants/jackal.yaml"));
}

// Runs `yaml` with `overrides` and writes its log as a recording: t, cmd_L, cmd_R, w_L,
// w_R. With a `lag`, the encoder columns go in rows of their own, `lag` s after the
// commands of their log row: the measurements of a recorder whose clock lags.
void record(const std::string& yaml, const std::vector<Override>& overrides,
            const std::string& csv, std::optional<double> lag = std::nullopt) {
  const RunResult run = run_yaml(yaml, overrides);
  const auto& log = run.log;
  const auto column = [&](const char* name, std::size_t i) {
    return fmt::format("{}", log.column(name)[i]);
  };
  std::vector<std::pair<double, std::string>> rows;
  for (std::size_t i = 0; i < log.rows(); ++i) {
    const double t = log.t()[i];
    const std::string cmd = column("cmd.out[0]", i) + "," + column("cmd.out[1]", i);
    const std::string w = column("plant.encoders[0]", i) + "," + column("plant.encoders[1]", i);
    if (!lag) {
      rows.emplace_back(t, fmt::format("{},{},{}\n", t, cmd, w));
      continue;
    }
    rows.emplace_back(t, fmt::format("{},{},,\n", t, cmd));
    rows.emplace_back(t + *lag, fmt::format("{},,,{}\n", t + *lag, w));
  }
  std::sort(rows.begin(), rows.end());
  std::ofstream f(csv);
  f << "t,cmd_L,cmd_R,w_L,w_R\n";
  for (const auto& r : rows) f << r.second;
}

}  // namespace

TEST_CASE("aidrive fit recovers the drivetrain friction of a noisy box recording within 3 "
          "sigma and reports the floor's friction on the box as not identified",
          "[fit]") {
  const fs::path dir = fresh_dir("aidrive_fit_synthetic");
  const std::string diagram = (dir / "box.yaml").string();
  std::ofstream(diagram) << box_diagram("{type: constant, value: [0, 0]}");
  // The truth: more viscous and Coulomb friction than shipped, 0.02 rad/s encoder noise.
  const double viscous = 0.03, coulomb = 0.55;
  record(box_diagram(kCommand),
         {{"plant.drivetrain_viscous", fmt::format("{}", viscous)},
          {"plant.drivetrain_coulomb", fmt::format("{}", coulomb)},
          {"plant.seed", "7"}},
         (dir / "steps.csv").string());
  record(box_diagram("{type: samples, hold: true, times: [0, 0.5, 1.5], "
                     "values: [[0, 0], [0.3, 0.3], [0.1, -0.4]]}"),
         {{"plant.drivetrain_viscous", fmt::format("{}", viscous)},
          {"plant.drivetrain_coulomb", fmt::format("{}", coulomb)},
          {"plant.seed", "8"}},
         (dir / "held.csv").string());
  std::ofstream((dir / "fit.yaml").string()) << R"(fit: box-friction
diagram: box.yaml
recordings:
  - {file: steps.csv}
  - {file: held.csv, validation: true}
inputs:
  - {block: cmd, columns: [cmd_L, cmd_R], hold: true}
compare:
  - {signal: "plant.encoders[0]", column: w_L}
  - {signal: "plant.encoders[1]", column: w_R}
parameters:
  - {name: plant.drivetrain_viscous, bounds: [0, 0.2]}
  - {name: plant.drivetrain_coulomb, bounds: [0, 2]}
  - {name: "plant.mu_kinetic[0]", bounds: [0.3, 0.7]}
)";
  FitSpec spec = load_fit((dir / "fit.yaml").string());
  spec.out = (dir / "out").string();
  const FitResult r = fit_without_figures(spec);
  const auto& b = estimate(r, "plant.drivetrain_viscous");
  const auto& c = estimate(r, "plant.drivetrain_coulomb");
  INFO("viscous " << b.value << " +- " << b.sigma << ", coulomb " << c.value << " +- " << c.sigma);
  CHECK(b.identified);
  CHECK(c.identified);
  CHECK(std::abs(b.value - viscous) < 3 * b.sigma);
  CHECK(std::abs(c.value - coulomb) < 3 * c.sigma);
  CHECK(b.sigma < 0.2 * viscous);  // a real estimate, not a wide shrug
  CHECK(c.sigma < 0.2 * coulomb);
  // The residuals are the encoder noise: their spread estimates its 0.02 rad/s.
  CHECK(r.residual_sigma == Approx(0.02).epsilon(0.3));
  // On the box the floor's friction changes nothing: a flat direction, no number.
  const auto& mu = estimate(r, "plant.mu_kinetic[0]");
  CHECK_FALSE(mu.identified);
  CHECK_THAT(mu.note, Catch::Matchers::Contains("flat"));
  // What it wrote: the report, an overlay for the block, the journal, each recording's fit.
  const YAML::Node report = YAML::LoadFile(spec.out + "/fit.yaml");
  CHECK(report["parameters"][2]["identified"].as<bool>() == false);
  const YAML::Node overlay = YAML::LoadFile(spec.out + "/overlay.yaml");
  CHECK(overlay["include"].as<std::string>() == source_path("diagrams/plants/jackal.yaml"));
  CHECK(overlay["drivetrain_coulomb"].as<double>() == Approx(c.value));
  CHECK(fs::file_size(spec.out + "/journal.csv") > 100);
  CHECK(fs::exists(spec.out + "/steps/fit.csv"));
  CHECK(fs::exists(spec.out + "/held/fit.csv"));
  REQUIRE(r.scores.size() == 4);  // two signals of two recordings
  int held_out = 0;
  for (const auto& s : r.scores) {
    INFO(s.recording << " " << s.signal << " R^2 " << s.r2);
    CHECK(s.r2 > 0.99);
    held_out += s.validation;
  }
  CHECK(held_out == 2);
}

TEST_CASE("aidrive fit recovers a recording's delay between commands and measurements within "
          "its uncertainty, with the friction beside it",
          "[fit]") {
  const fs::path dir = fresh_dir("aidrive_fit_delay");
  const std::string diagram = (dir / "box.yaml").string();
  std::ofstream(diagram) << box_diagram("{type: constant, value: [0, 0]}");
  // The truth: the encoders recorded 0.07 s after the commands (not a multiple of their
  // 0.05 s period), more Coulomb friction than shipped, 0.02 rad/s encoder noise.
  const double lag = 0.07, coulomb = 0.55;
  record(box_diagram(kCommand),
         {{"plant.drivetrain_coulomb", fmt::format("{}", coulomb)}, {"plant.seed", "7"}},
         (dir / "steps.csv").string(), lag);
  std::ofstream((dir / "fit.yaml").string()) << R"(fit: box-delay
diagram: box.yaml
recordings:
  - {file: steps.csv, delay: {start: 0, bounds: [-0.1, 0.2]}}
inputs:
  - {block: cmd, columns: [cmd_L, cmd_R], hold: true}
compare:
  - {signal: "plant.encoders[0]", column: w_L}
  - {signal: "plant.encoders[1]", column: w_R}
parameters:
  - {name: plant.drivetrain_coulomb, bounds: [0, 2]}
)";
  FitSpec spec = load_fit((dir / "fit.yaml").string());
  spec.out = (dir / "out").string();
  const FitResult r = fit_without_figures(spec);
  const auto& d = estimate(r, "steps.delay");
  const auto& c = estimate(r, "plant.drivetrain_coulomb");
  INFO("delay " << d.value << " +- " << d.sigma << ", coulomb " << c.value << " +- " << c.sigma);
  CHECK(d.identified);
  CHECK(std::abs(d.value - lag) < 3 * d.sigma);
  CHECK(d.sigma < 0.005);  // a real estimate: a tenth of the encoders' period
  CHECK(std::abs(c.value - coulomb) < 3 * c.sigma);
  CHECK(r.residual_sigma == Approx(0.02).epsilon(0.3));  // the residuals are the noise
  // The report's recorded column is the one at the fitted delay: the fit is the noise.
  for (const auto& s : r.scores) CHECK(s.r2 > 0.99);
}
