// Diagram text for the jackal_sim tests: a command source wired to the plant,
// which pulls its parameters from diagrams/plants/jackal.yaml (absolute path,
// since run_yaml's diagrams have no file of their own).
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tests/support/sim_helpers.hpp"

namespace aidrive::test {

struct JackalRun {
  std::string mode = "pwm";
  std::string command = "{type: constant, value: [0, 0]}";  ///< the `cmd` block
  double duration = 2.0;
  std::string plant_extra;  ///< more plant parameters, ", on_box: true"
  double log_rate = 100;
  std::string signals = "[plant.truth, plant.encoders, plant.imu]";
  std::string time_extra;  ///< more time settings, ", rtol: 1.0e-8"
};

inline std::string jackal_yaml(const JackalRun& r) {
  return fmt::format(R"(
diagram: jackal-test
time: {{duration: {}, solver: cvode-bdf{}}}
blocks:
  cmd: {}
  plant: {{type: jackal_sim, include: {}, mode: {}{}}}
wires:
  - cmd.out -> plant.command
log: {{rate: {}, signals: {}}}
)",
                     r.duration, r.time_extra, r.command,
                     source_path("diagrams/plants/jackal.yaml"), r.mode, r.plant_extra, r.log_rate,
                     r.signals);
}

/// Mean of a log column over t in [from, to].
inline double mean_over(const MemoryLog& log, const std::string& column, double from,
                        double to = 1e300) {
  const auto& t = log.t();
  const auto& x = log.column(column);
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= from && t[i] <= to) sum += x[i], ++n;
  return n ? sum / n : NAN;
}

/// Values of a column over t in [from, to].
inline std::vector<double> window(const MemoryLog& log, const std::string& column, double from,
                                  double to = 1e300) {
  std::vector<double> out;
  const auto& t = log.t();
  const auto& x = log.column(column);
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= from && t[i] <= to) out.push_back(x[i]);
  return out;
}

}  // namespace aidrive::test
