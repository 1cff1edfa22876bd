// Numerical faults, as a user meets them on the command line: a controller
// tuned into divergence, a plant too stiff for the solver, CVODE failing.
// Each must end promptly (never a hang) with exit code 1, an error that names
// the block, the time and (for solver failures) CVODE's own message, and a
// complete log: every row before the fault, none after it, none torn.
// Most cases raise time.bound to 1e308 so that the values reach overflow and
// the solver's own failure paths are what is tested; the first case also runs
// with the default bound (1e9), which stops the same loop much earlier.
#include <sys/wait.h>

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "engine/csv_log.hpp"
#include "tests/support/sim_helpers.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

constexpr int hang_limit_s = 60;  // a run that takes longer counts as a hang

struct Result {
  int code;
  std::string out;  // stdout and stderr
};

// Runs the CLI on `yaml` (written to a fresh directory, which also gets the log).
Result run_cli(const std::string& name, const std::string& yaml, std::string& dir) {
  dir = (fs::temp_directory_path() / ("aidrive_hardening_" + name)).string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir + "/d.yaml") << yaml;
  const std::string cmd = "timeout -k 5 " + std::to_string(hang_limit_s) + " " +
                          std::string(AIDRIVE_CLI) + " run " + dir + "/d.yaml --no-plot --out " +
                          dir + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// The time the error message names ("... at t = 12.3 s ...").
double fault_time(const std::string& message) {
  std::smatch m;
  REQUIRE(std::regex_search(message, m, std::regex(R"(t = ([-+0-9.eE]+) s)")));
  return std::stod(m[1]);
}

// The log holds every row up to the fault at the log rate, each row complete
// and finite, and nothing after the fault.
void check_complete_log(const std::string& dir, double t_fault, double log_rate) {
  const std::string path = dir + "/log.csv";
  REQUIRE(fs::exists(path));
  {
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE_FALSE(text.empty());
    CHECK(text.back() == '\n');  // no torn last row
  }
  aidrive::MemoryLog log = aidrive::read_csv_log(path);  // throws on a short or bad row
  REQUIRE(log.rows() >= 1);
  const auto& t = log.t();
  for (std::size_t k = 0; k < t.size(); ++k) {
    INFO("row " << k);
    CHECK(t[k] == Approx(static_cast<double>(k) / log_rate).margin(1e-12));
  }
  CHECK(t.back() <= t_fault);
  CHECK(t_fault - t.back() <= 1.0 / log_rate + 1e-9);
  for (const auto& column : log.columns())
    for (double v : log.column(column)) CHECK(std::isfinite(v));
}

}  // namespace

// Plant x' = u, controller u = -k x sampled at 10 Hz with k h = 5 (below: its time section).
constexpr const char* kDivergingLoop = R"(blocks:
  plant: {type: integrator, initial: 1}
  sample: {type: zoh, rate: 10}
  ctrl: {type: gain, k: [[-50]]}
wires: [plant.out -> sample.in, sample.out -> ctrl.in, ctrl.out -> plant.in]
log: {rate: 10}
)";

TEST_CASE("a sampled controller tuned into divergence stops with exit 1, the block and the time",
          "[hardening][numerical]") {
  // Plant x' = u, controller u = -k x sampled at 10 Hz: x_{k+1} = (1 - k h) x_k,
  // stable for k h < 2; k h = 5 multiplies x by -4 per sample until it overflows.
  std::string dir;
  const auto r = run_cli("diverging_controller",
                         "time: {bound: 1.0e308, duration: 1000, solver: cvode-bdf}\n" +
                             std::string(kDivergingLoop),
                         dir);
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Contains("diverged") && Contains("the log up to the failure is in"));
  CHECK_THAT(r.out, Contains("block 'ctrl' (gain): output 'out'[0] = ") &&
                        Contains("exceeds the divergence bound 1e+308"));
  const double t = fault_time(r.out);
  CHECK(t > 45);  // about 512 samples of growth by 4 reach 1e308
  CHECK(t < 55);
  check_complete_log(dir, t, 10);
}

TEST_CASE("the default divergence bound stops a diverging loop long before overflow",
          "[hardening][numerical]") {
  // The same loop as above with the default time.bound (1e9): |x| = 4^k, and the
  // controller's output 50 x passes 1e9 first, at the 13th sample (t = 1.3 s).
  std::string dir;
  const auto r = run_cli("diverging_controller_bound",
                         "time: {duration: 1000, solver: cvode-bdf}\n" + std::string(kDivergingLoop),
                         dir);
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Contains("block 'ctrl' (gain): output 'out'[0] = 3.35544e+09 exceeds "
                             "the divergence bound 1e+09 at t = 1.3 s"));
  const double t = fault_time(r.out);
  CHECK(t == 1.3);
  check_complete_log(dir, t, 10);
}

TEST_CASE("a continuous plant with a divergent feedback stops with exit 1 under every solver",
          "[hardening][numerical]") {
  for (const char* solver : {"cvode-bdf", "cvode-adams", "euler"}) {
    INFO(solver);
    std::string dir;
    const auto r = run_cli(
        std::string("diverging_plant_") + solver,
        std::string("time: {bound: 1.0e308, duration: 100, step: 0.001, solver: ") + solver +
            R"(}
blocks:
  ref: {type: constant, value: 0}
  err: {type: sum, signs: "+-"}
  ctrl: {type: gain, k: -300}
  plant: {type: state_space, A: [[0, 1], [-1, -0.5]], B: [[0], [1]], C: [[1, 0]], initial: [0.1, 0]}
wires: [ref.out -> err.in1, plant.out -> err.in2, err.out -> ctrl.in, ctrl.out -> plant.in]
log: {rate: 20}
)",
        dir);
    INFO(r.out);
    CHECK(r.code == 1);
    // u = 300 y: the loop's eigenvalue is about +17/s, 1e308 is reached near t = 41 s.
    CHECK_THAT(r.out, Contains("block 'plant' (state_space) returned non-finite derivatives"));
    if (std::string(solver) != "euler")
      CHECK_THAT(r.out, Contains("solver " + std::string(solver) + " failed at t = ") &&
                            Contains("CVode (CVODE): At t = "));
    const double t = fault_time(r.out);
    CHECK(t > 35);
    CHECK(t < 45);
    check_complete_log(dir, t, 20);
  }
}

TEST_CASE("a spring too stiff for the solver fails with CVODE's message and the stiff block",
          "[hardening][numerical]") {
  // A spring of stiffness 1e16 (per unit mass) with almost no damping rings at
  // 1e8 rad/s: either method must resolve it and runs out of its step budget
  // (mxstep) within the first log interval. The calm oscillator beside it is
  // not to blame. With a stiffness of 1e4 the same diagram runs.
  for (const char* solver : {"cvode-adams", "cvode-bdf"}) {
    for (const char* stiffness : {"1.0e16", "1.0e4"}) {
      INFO(solver << ", stiffness " << stiffness);
      std::string dir;
      const auto r =
          run_cli(std::string("stiff_") + solver + "_" + stiffness,
                  std::string("time: {bound: 1.0e308, duration: 2, solver: ") + solver + R"(}
blocks:
  u: {type: constant, value: 1}
  calm: {type: state_space, A: [[0, 1], [-4, -0.4]], B: [[0], [1]], C: [[1, 0]]}
  spring: {type: state_space, A: [[0, 1], [-)" +
                      stiffness + R"(, -0.1]], B: [[0], [1]], C: [[1, 0]], initial: [1, 0]}
wires: [u.out -> calm.in, u.out -> spring.in]
log: {rate: 100}
)",
                  dir);
      INFO(r.out);
      if (std::string(stiffness) == "1.0e4") {
        CHECK(r.code == 0);
        continue;
      }
      CHECK(r.code == 1);
      CHECK_THAT(r.out, Contains("solver " + std::string(solver) + " failed at t = "));
      CHECK_THAT(r.out, Contains("mxstep steps taken before reaching tout"));  // CVODE's words
      CHECK_THAT(r.out, Contains("largest local error in block 'spring' (state_space)"));
      const double t = fault_time(r.out);
      CHECK(t < 0.01);
      check_complete_log(dir, t, 100);
    }
  }
}

TEST_CASE("CVODE failing at its first right-hand side names the block, the time and the cause",
          "[hardening][numerical]") {
  // x' = 1e308 x with x(0) = 10 overflows in the very first evaluation.
  std::string dir;
  const auto r = run_cli("first_rhs", R"(
time: {bound: 1.0e308, duration: 1, solver: cvode-bdf}
blocks:
  u: {type: constant, value: 0}
  blowup: {type: state_space, A: [[1.0e308]], B: [[0]], C: [[1]], initial: [10]}
wires: [u.out -> blowup.in]
log: {rate: 100}
)",
                         dir);
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Contains("solver cvode-bdf failed at t = 0 s"));
  CHECK_THAT(r.out, Contains("right-hand side routine failed at the first call"));
  CHECK_THAT(r.out, Contains("block 'blowup' (state_space) returned non-finite derivatives"));
  check_complete_log(dir, fault_time(r.out), 100);
}

TEST_CASE("CVODE failing in mid-run names the block, the time and the solver's message",
          "[hardening][numerical]") {
  // The input jumps to 1e308 at t = 5 s, so the derivative 10 u overflows in
  // the first evaluation after the step event.
  std::string dir;
  const auto r = run_cli("mid_run_rhs", R"(
time: {bound: 1.0e308, duration: 10, solver: cvode-bdf}
blocks:
  surge: {type: step, time: 5, before: 1, after: 1.0e308}
  plant: {type: state_space, A: [[-1]], B: [[10]], C: [[1]]}
wires: [surge.out -> plant.in]
log: {rate: 10}
)",
                         dir);
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Contains("solver cvode-bdf failed at t = 5 s") &&
                        Contains("right-hand side routine failed at the first call") &&
                        Contains("block 'plant' (state_space) returned non-finite derivatives"));
  check_complete_log(dir, fault_time(r.out), 10);
}

TEST_CASE("an ill-scaled plant that breaks CVODE's Newton iteration is named with the time",
          "[hardening][numerical]") {
  // x1' = 1e306 x2: the difference-quotient Jacobian (time.jacobian: difference;
  // state_space's own is exact) overflows, so the corrector cannot converge even
  // at the smallest step.
  std::string dir;
  const auto r = run_cli("ill_scaled", R"(
time: {bound: 1.0e308, duration: 10, solver: cvode-bdf, jacobian: difference}
blocks:
  u: {type: constant, value: 1}
  ramp: {type: state_space, A: [[0, 1.0e306], [0, 0]], B: [[0], [1]], C: [[0, 1]]}
wires: [u.out -> ramp.in]
log: {rate: 1}
)",
                         dir);
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Contains("solver cvode-bdf failed at t = ") &&
                        Contains("the corrector convergence test failed repeatedly") &&
                        Contains("block 'ramp' (state_space)"));
  check_complete_log(dir, fault_time(r.out), 1);
}
