// The friction terms a fit can switch on (docs/plant.md): off, the plant is exactly the
// model before them; on, each changes the drive.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/csv_log.hpp"
#include "tests/plant/jackal_diagram.hpp"

using namespace aidrive;
using namespace aidrive::test;

namespace {

// A PWM turn on the ground (drive and yaw, so every contact term acts) and a velocity
// pivot (the MCU), as logged by the model before the friction terms:
// tests/data/plant_friction_off_*.csv were written by `aidrive run` of these diagrams
// at the commit before them, and recorded again when the engine's dense LU replaced
// Eigen's: CVODE's steps follow the LU's rounding, which moved the turn's states by
// up to 1.7e-5 and its accelerometers by up to 4e-4 of 1 + |value| (the pivot by
// 8e-12). The first recordings stay as *_before_friction_terms.csv, checked to the
// solver's accuracy; the new ones hold the model bit for bit from here on.
JackalRun turn() {
  JackalRun r;
  r.command = "{type: step, time: 0.1, before: [0, 0], after: [0.3, 0.6]}";
  r.duration = 1;
  r.log_rate = 50;
  return r;
}
JackalRun pivot() {
  JackalRun r;
  r.mode = "velocity";
  r.command = "{type: step, time: 0.1, before: [0, 0], after: [-1.0, 2.0]}";
  r.duration = 0.5;
  r.log_rate = 50;
  return r;
}

// The largest difference between two logs' common columns, relative to 1 + |reference|.
double largest_pointwise_difference(const MemoryLog& a, const MemoryLog& reference) {
  REQUIRE(a.rows() == reference.rows());
  double worst = 0;
  for (const auto& c : reference.columns()) {
    const auto& x = a.column(c);
    const auto& y = reference.column(c);
    for (std::size_t i = 0; i < y.size(); ++i)
      worst = std::max(worst, std::abs(x[i] - y[i]) / (1 + std::abs(y[i])));
  }
  return worst;
}

}  // namespace

TEST_CASE("jackal_sim with its friction terms off logs what the model before them logged",
          "[plant][friction]") {
  for (const auto& [run, file] : {std::pair{turn(), "tests/data/plant_friction_off_turn.csv"},
                                  std::pair{pivot(), "tests/data/plant_friction_off_pivot.csv"}}) {
    INFO(file);
    const MemoryLog reference = read_csv_log(source_path(file));
    const RunResult now = run_yaml(jackal_yaml(run));
    CHECK(largest_pointwise_difference(now.log, reference) <= 1e-12);
  }
  // Against the model before the friction terms, through another LU: within what
  // CVODE's rtol 1e-6 allows (measured on the turn: 1.7e-5 on the states, 4e-4 on
  // the accelerometers, whose readings are derivatives; the pivot 8e-12).
  for (const auto& [run, file] :
       {std::pair{turn(), "tests/data/plant_friction_off_turn_before_friction_terms.csv"},
        std::pair{pivot(), "tests/data/plant_friction_off_pivot_before_friction_terms.csv"}}) {
    INFO(file);
    const MemoryLog before = read_csv_log(source_path(file));
    const MemoryLog now = run_yaml(jackal_yaml(run)).log;
    CHECK(largest_pointwise_difference(now, before) <= 1e-3);
    double states = 0;  // the same without the IMU's columns
    for (const auto& c : before.columns()) {
      if (c.rfind("plant.imu", 0) == 0) continue;
      const auto& x = now.column(c);
      const auto& y = before.column(c);
      for (std::size_t i = 0; i < y.size(); ++i)
        states = std::max(states, std::abs(x[i] - y[i]) / (1 + std::abs(y[i])));
    }
    CHECK(states <= 1e-4);
  }
}

TEST_CASE("jackal_sim: each friction term, switched on, changes the drive", "[plant][friction]") {
  const MemoryLog reference = read_csv_log(source_path("tests/data/plant_friction_off_turn.csv"));
  for (const char* term : {", drivetrain_stribeck_peak: 0.3", ", front_load_fraction: 0.6",
                           ", com_height: 0.2", ", stribeck_velocity: [0.02, 0.2]"}) {
    INFO(term);
    JackalRun r = turn();
    r.plant_extra = term;
    CHECK(largest_pointwise_difference(run_yaml(jackal_yaml(r)).log, reference) > 1e-4);
  }
}
