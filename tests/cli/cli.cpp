// The aidrive command as a user runs it: exit codes, outputs, help, signals.
#include <fmt/format.h>
#include <sys/wait.h>

#include <array>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/csv_log.hpp"
#include "engine/solvers/solver.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/sim_helpers.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

using Result = aidrive::test::CliResult;

Result sh(const std::string& args) {
  return aidrive::test::aidrive_cli(args);
}

std::string tmpdir(const std::string& name) {
  return aidrive::test::fresh_dir(name);
}

std::string example(const std::string& f) {
  return aidrive::test::source_path("examples/" + f);
}

}  // namespace

TEST_CASE("aidrive run writes a log and the diagram's figure", "[cli]") {
  auto dir = tmpdir("run");
  auto r = sh("run " + example("damped_oscillator.yaml") + " --out " + dir);
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("log: " + dir + "/log.csv"));
  auto log = aidrive::read_csv_log(dir + "/log.csv");
  CHECK(log.rows() == 1001);
  CHECK(log.columns().front() == "force.out[0]");
  CHECK(fs::file_size(dir + "/figure.png") > 10000);
}

TEST_CASE("aidrive run applies --set overrides", "[cli]") {
  auto dir = tmpdir("set");
  auto r = sh("run " + example("damped_oscillator.yaml") +
              " --set force.after=2 --set time.duration=3 --no-plot --out " + dir);
  REQUIRE(r.code == 0);
  auto log = aidrive::read_csv_log(dir + "/log.csv");
  CHECK(log.t().back() == 3.0);
  CHECK(log.column("force.out[0]").back() == 2.0);
  CHECK_FALSE(fs::exists(dir + "/figure.png"));
}

TEST_CASE("bad input exits 2 with the place named", "[cli]") {
  auto dir = tmpdir("bad");
  std::ofstream(dir + "/bad.yaml") << "blocks:\n  g: {type: gain, k: 2}\n";
  auto r = sh("run " + dir + "/bad.yaml --out " + dir);
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Contains("bad.yaml:2:3") && Contains("not connected"));
  CHECK(sh("run /nonexistent.yaml").code == 2);
  CHECK(sh("run " + example("damped_oscillator.yaml") + " --set nothing").code == 2);
  CHECK(sh("frobnicate").code == 2);
  CHECK(sh("run").code == 2);
}

TEST_CASE("a runtime failure exits 1 and keeps the log", "[cli]") {
  auto dir = tmpdir("diverge");
  std::ofstream(dir + "/d.yaml")
      << "time: {duration: 100, solver: euler, step: 0.01}\nblocks:\n  u: {type: constant, value: "
         "0}\n"
         "  grow: {type: state_space, A: [[40]], B: [[0]], C: [[1]], initial: [1]}\n"
         "wires: [u.out -> grow.in]\nlog: {rate: 10}\n";
  auto r = sh("run " + dir + "/d.yaml --out " + dir);
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Contains("block 'grow' (state_space): output 'out'[0]") &&
                        Contains("exceeds the divergence bound 1e+09") && Contains("diverged"));
  auto log = aidrive::read_csv_log(dir + "/log.csv");
  CHECK(log.rows() > 3);
}

TEST_CASE("a first-order plant made unstable exits 1 at the divergence bound, not 0", "[cli]") {
  // The reproducer on the one-layer example: each motor w' = 5 w + 100 u
  // runs away (it ended with exit 0 and values of 1e61 before the guard).
  auto dir = tmpdir("unstable_plant");
  auto r = sh("run " + example("one_layer.yaml") +
              " --set motors.A=[[5,0],[0,5]] --set time.duration=60 --no-plot --out " + dir);
  INFO(r.out);
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Contains("exceeds the divergence bound 1e+09 at t = ") &&
                        Contains("the simulation diverged") &&
                        Contains("the log up to the failure is in"));
  auto log = aidrive::read_csv_log(dir + "/log.csv");
  CHECK(log.t().back() < 10);
  for (const auto& c : log.columns())
    for (double v : log.column(c)) CHECK(std::abs(v) <= 1e9);
  // Raising the bound lets the same run go on further.
  auto raised = sh("run " + example("one_layer.yaml") +
                   " --set motors.A=[[5,0],[0,5]] --set time.duration=60 --set time.bound=1e12 "
                   "--no-plot --out " +
                   dir);
  CHECK(raised.code == 1);
  CHECK(aidrive::read_csv_log(dir + "/log.csv").t().back() > log.t().back());
}

TEST_CASE("a --set of a name the diagram does not define exits 2 with the nearest name", "[cli]") {
  auto r = sh("run " + example("damped_oscillator.yaml") + " --set params.dampnig=0.4 --no-plot");
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Contains("--set params.dampnig=0.4") && Contains("did you mean 'damping'?"));
  auto b = sh("blocks integrater");
  CHECK(b.code == 2);
  CHECK_THAT(b.out, Contains("did you mean 'integrator'?"));
}

TEST_CASE("SIGINT stops a run with exit 130 and a log whose rows are all complete", "[cli]") {
  auto dir = tmpdir("sigint");
  CHECK(aidrive::test::interrupted_example_run(dir) == 130);
  std::ifstream in(dir + "/log.csv");
  std::string line;
  std::getline(in, line);
  const auto commas = std::count(line.begin(), line.end(), ',');
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    CHECK(std::count(line.begin(), line.end(), ',') == commas);
  }
  CHECK(rows > 20);    // about 1 s of a 100 Hz log
  CHECK(rows < 1000);  // and not the whole 30 s
}

TEST_CASE("aidrive check prints blocks, rates, state sizes and the order", "[cli]") {
  auto r = sh("check " + example("damped_oscillator.yaml"));
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("execution order") && Contains("sampled") && Contains("20 Hz") &&
                        Contains("xc 2") && Contains("2 continuous states"));
  CHECK(r.out.find("force") < r.out.find("plant       "));
}

TEST_CASE("aidrive check gives the old solver name ros2 its new name and one deprecation warning",
          "[cli][solver]") {
  auto r = sh("check " + example("damped_oscillator.yaml") + " --set time.solver=ros2");
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("solver rosenbrock2 (step ") &&
                        Contains("warning: --set time.solver=ros2: time.solver: solver 'ros2' is "
                                 "deprecated"));
  CHECK(r.out.find("deprecated") == r.out.rfind("deprecated"));
  const auto named = sh("check " + example("damped_oscillator.yaml")).out;
  CHECK_THAT(named, !Contains("deprecated"));
  CHECK_THAT(named, Contains("solver cvode-bdf: time.solver\n"));  // the choice and why
}

TEST_CASE("aidrive check names the default rule's solver and why when time.solver is deleted",
          "[cli][solver]") {
  // The thesis diagram: the 500 Hz controller's held outputs drive the plant.
  const auto hybrid = sh("check " + aidrive::test::source_path("diagrams/hierarchical.yaml") +
                         " --set time.solver=~");
  INFO(hybrid.out);
  REQUIRE(hybrid.code == 0);
  CHECK_THAT(hybrid.out, Contains("solver rosenbrock3: a discrete output drives continuous states"));
  // A plant without any discrete block: variable-order BDF.
  const auto plain = sh("check " + example("damped_oscillator.yaml") + " --set time.solver=~");
  INFO(plain.out);
  CHECK_THAT(plain.out, Contains("solver cvode-bdf: the default for a diagram whose continuous"));
}

TEST_CASE("run --help and check --help list every registered solver", "[cli][solver]") {
  const auto run_help = sh("run --help").out, check_help = sh("check --help").out;
  for (const aidrive::SolverInfo* s : aidrive::solvers()) {
    CHECK_THAT(run_help, Contains(fmt::format("  {:<12} {}", s->name, s->summary)));
    CHECK_THAT(check_help, Contains(s->name));
  }
}

TEST_CASE("aidrive blocks documents every registered type", "[cli]") {
  auto r = sh("blocks");
  REQUIRE(r.code == 0);
  for (const auto& type : aidrive::test::all_blocks().types())
    CHECK_THAT(r.out, Contains(type + "\n"));
  auto one = sh("blocks gain");
  CHECK_THAT(one.out, Contains("k") && Contains("inputs"));
  CHECK(sh("blocks nosuch").code == 2);
}

TEST_CASE("aidrive blocks shows a port's unit and element labels, as its BlockDoc declares them",
          "[cli]") {
  auto r = sh("blocks jackal_sim");
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("elements: 0 v_x [m/s], 1 v_y [m/s], 2 yaw rate [rad/s]"));
  CHECK_THAT(r.out, Contains("elements: 0 w_L [rad/s], 1 w_R [rad/s]"));
  CHECK_THAT(sh("blocks layer").out, Contains("F_h (eq. 5.1); direct feedthrough of prior and y [nats]"));
}

TEST_CASE("aidrive plot draws chosen signals, and names unknown ones", "[cli]") {
  auto dir = tmpdir("plot");
  REQUIRE(sh("run " + example("damped_oscillator.yaml") + " --no-plot --out " + dir).code == 0);
  auto r = sh("plot " + dir + "/log.csv --signals plant.out,force.out[0] --out " + dir + "/p.png");
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK(fs::file_size(dir + "/p.png") > 10000);
  auto bad = sh("plot " + dir + "/log.csv --signals plant.nope");
  CHECK(bad.code == 2);
  CHECK_THAT(bad.out, Contains("plant.nope"));
  // Against another signal instead of t (an x-y panel, e.g. a robot's path).
  auto xy = sh("plot " + dir + "/log.csv --x plant.out[0] --signals plant.out[1] --out " + dir +
               "/xy.png");
  INFO(xy.out);
  CHECK(xy.code == 0);
  CHECK(fs::file_size(dir + "/xy.png") > 10000);
  auto bad_x = sh("plot " + dir + "/log.csv --x plant.out --signals plant.out[1]");
  CHECK(bad_x.code == 2);
  CHECK_THAT(bad_x.out, Contains("not one column"));
}

TEST_CASE("the top-level --help tells every subcommand", "[cli]") {
  auto r = sh("--help");
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Contains("run") && Contains("check") && Contains("blocks") && Contains("plot"));
  CHECK_THAT(sh("run --help").out, Contains("--set") && Contains("--out"));
}

TEST_CASE("a plugin the diagram names but that is missing exits 2 naming the diagram place",
          "[cli][plugins]") {
  auto dir = tmpdir("plugin_missing");
  std::ofstream(dir + "/p.yaml") << "plugins: [libnope.so]\nblocks:\n  c: {type: constant, "
                                    "value: 1}\n";
  auto r = sh("check " + dir + "/p.yaml");
  INFO(r.out);
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Contains(dir + "/p.yaml:1:11") && Contains(dir + "/libnope.so") &&
                        Contains("does not exist"));
}

TEST_CASE("the --plugin option takes one library per use and leaves the other arguments alone",
          "[cli][plugins]") {
  // A greedy --plugin would take the block type or the diagram file for another library.
  const std::string plugin = std::string(" --plugin ") + AIDRIVE_FIXTURE_REGISTER_COUNT;
  auto r = sh("blocks" + plugin + " gain");
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Contains("gain"));
  auto c = sh("check" + plugin + plugin + " " + example("damped_oscillator.yaml"));
  INFO(c.out);
  CHECK(c.code == 0);
}

TEST_CASE("a study loads the plugins its diagrams name", "[cli][plugins]") {
  auto dir = tmpdir("plugin_study");
  std::ofstream(dir + "/p.yaml") << "plugins: [libnope.so]\nblocks:\n  c: {type: constant, "
                                    "value: 1}\n";
  std::ofstream(dir + "/s.yaml") << "study: s\ndefaults: {diagram: " << dir
                                 << "/p.yaml}\nruns:\n  - {name: one}\n";
  auto r = sh("study " + dir + "/s.yaml --no-figures -j 1");
  INFO(r.out);
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Contains(dir + "/p.yaml:1:11") && Contains(dir + "/libnope.so"));
}
