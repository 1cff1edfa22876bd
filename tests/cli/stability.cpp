// aidrive stability as a user runs it: the verdict, --json, --figure, exit codes.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "tests/support/cli_helpers.hpp"
#include "tests/support/sim_helpers.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

// x_{k+1} = (1 - k h) x_k at 10 Hz, written to a file.
std::string integrator_loop_file(const std::string& dir, double k) {
  const std::string path = dir + "/loop.yaml";
  std::ofstream(path) << "diagram: loop\ntime: {duration: 1.0}\nblocks:\n"
                         "  x: {type: integrator, rate: 10, initial: [1]}\n"
                         "  k: {type: gain, k: "
                      << -k << "}\nwires: [x.out -> k.in, k.out -> x.in]\n";
  return path;
}

}  // namespace

TEST_CASE("aidrive stability prints a verdict and the modes with their states", "[cli]") {
  const auto r = aidrive::test::aidrive_cli(
      "stability " + aidrive::test::source_path("examples/damped_oscillator.yaml"));
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Contains("damped_oscillator: STABLE at t = 10 s"));
  CHECK_THAT(r.out, Contains("hyperperiod 0.05 s"));  // its 20 Hz zoh
  CHECK_THAT(r.out, Contains("sources frozen at their value at t = 10 s: force"));
  CHECK_THAT(r.out, Contains("plant.xc[1]"));
}

TEST_CASE("aidrive stability --json reports an unstable loop and exits 0", "[cli]") {
  const std::string dir = aidrive::test::fresh_dir("stability_json");
  const auto r =
      aidrive::test::aidrive_cli("stability " + integrator_loop_file(dir, 25) + " --at 0.2 --json");
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Contains("\"stable\": false"));
  CHECK_THAT(r.out, Contains("\"period\": 0.1,"));
  CHECK_THAT(r.out, Contains("\"growth_rate\": 4.05465108"));  // ln(1.5) / 0.1
  CHECK_THAT(r.out, Contains("\"frequency_hz\": 5,"));
  CHECK_THAT(r.out, Contains("\"name\": \"x.xd[0]\""));
}

TEST_CASE("aidrive stability draws the spectrum", "[cli]") {
  const std::string dir = aidrive::test::fresh_dir("stability_figure");
  const auto r = aidrive::test::aidrive_cli("stability " + integrator_loop_file(dir, 5) +
                                            " --at 0.2 --figure " + dir + "/spectrum.svg");
  CHECK(r.code == 0);
  CHECK(fs::file_size(dir + "/spectrum.svg") > 0);
}

TEST_CASE("aidrive stability --threshold --scan --figure bisects a gain and draws the growth rate against it", "[cli]") {
  const std::string dir = aidrive::test::fresh_dir("stability_threshold_cli");
  const auto r = aidrive::test::aidrive_cli("stability " + integrator_loop_file(dir, 5) +
                                            " --at 0.2 --threshold k.k=-32:-7:0.5 --scan 6"
                                            " --figure " + dir + "/growth.svg");
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Contains("threshold of k.k: stable at -19.8125, unstable at -20.125"));
  CHECK_THAT(r.out, Contains("(scan)"));
  CHECK_THAT(r.out, Contains("figure: " + dir + "/growth.svg"));
  CHECK(fs::file_size(dir + "/growth.svg") > 0);
  const auto one = aidrive::test::aidrive_cli("stability " + integrator_loop_file(dir, 5) +
                                              " --threshold k.k=-32:-7 --scan 1");
  CHECK(one.code == 2);
  CHECK_THAT(one.out, Contains("--scan 1"));
}

TEST_CASE("aidrive stability exits 2 on bad input, with the place, and 1 when the run diverges", "[cli]") {
  const std::string dir = aidrive::test::fresh_dir("stability_errors");
  const std::string bad = dir + "/bad.yaml";
  std::ofstream(bad) << "diagram: bad\nblocks:\n  x: {type: integratorr}\n";
  const auto typo = aidrive::test::aidrive_cli("stability " + bad);
  CHECK(typo.code == 2);
  CHECK_THAT(typo.out, Contains("bad.yaml:3:"));
  const std::string loop = integrator_loop_file(dir, 25);
  const auto negative = aidrive::test::aidrive_cli("stability " + loop + " --at -1");
  CHECK(negative.code == 2);
  CHECK_THAT(negative.out, Contains("--at"));
  // 1.5^k passes the divergence bound 1e9 after 52 samples.
  const auto diverged = aidrive::test::aidrive_cli("stability " + loop + " --at 10");
  CHECK(diverged.code == 1);
  CHECK_THAT(diverged.out, Contains("analyse an earlier time with --at"));
}
