// `aidrive study --on slurm` and `aidrive tune --on slurm` on a real one-node SLURM
// cluster, which tests/slurm/with_cluster.sh starts before this program and always
// stops after it (SLURM_CONF names it). Tiny runs: the whole takes about a minute.
#include <fmt/format.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "analysis/slurm.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/sim_helpers.hpp"

namespace fs = std::filesystem;
using aidrive::test::aidrive_cli;
using aidrive::test::file_bytes;

namespace {

struct StudyDir {
  fs::path dir;
  std::string file, csv, report;
};

// A study of the damped oscillator, its files under a fresh temporary directory;
// `runs` are the lines of its runs: list.
StudyDir write_study(const std::string& name, const std::vector<std::string>& runs,
                     const std::string& extra = "") {
  StudyDir s;
  s.dir = fs::temp_directory_path() / ("aidrive_slurm_" + name);
  fs::remove_all(s.dir);
  fs::create_directories(s.dir);
  s.file = (s.dir / "study.yaml").string();
  s.csv = (s.dir / "RESULTS.csv").string();
  s.report = (s.dir / "RESULTS.md").string();
  std::ofstream f(s.file);
  f << "study: " << name << "\nlogs: " << (s.dir / "logs").string() << "\nreport: " << s.report
    << "\nfigures: " << (s.dir / "figures").string() << "\nrun_figures: false\n"
    << extra
    << "defaults: {diagram: " << aidrive::test::source_path("examples/damped_oscillator.yaml")
    << ", set: [time.duration=2, log.rate=50]}\nruns:\n";
  for (const auto& r : runs) f << "  - " << r << "\n";
  f << "metrics:\n"
       "  - {name: rise, kind: rise_time, signal: 'plant.out[0]', from: 1}\n"
       "  - {name: overshoot, kind: overshoot, signal: 'plant.out[0]', from: 1}\n"
       "  - {name: rms, kind: rms, signal: 'plant.out[1]', window: [1, 2]}\n"
       "  - {name: stable, kind: stable}\n";
  return s;
}

std::string job_of(const std::string& out) {
  std::smatch m;
  return std::regex_search(out, m, std::regex("slurm: job ([0-9]+):")) ? m[1].str() : "";
}

}  // namespace

TEST_CASE("a 20-run study through SLURM writes the local run's table and report byte for byte",
          "[slurm]") {
  std::vector<std::string> runs;
  for (int k = 1; k <= 20; ++k)
    runs.push_back(fmt::format("{{name: d{:02}, set: [params.damping={}], group: g{}{}}}", k,
                               0.15 * k, k % 3, k == 7 ? ", figure: true" : ""));
  const StudyDir s = write_study("twenty", runs);
  const auto local = aidrive_cli("study " + s.file + " -j 2");
  INFO(local.out);
  REQUIRE(local.code == 0);
  const std::string csv = file_bytes(s.csv), report = file_bytes(s.report);
  REQUIRE(std::count(csv.begin(), csv.end(), '\n') == 21);
  fs::remove(s.csv);
  fs::remove(s.report);
  const auto slurm = aidrive_cli("study " + s.file + " --on slurm");
  INFO(slurm.out);
  REQUIRE(slurm.code == 0);
  CHECK(slurm.out.find("20 tasks") != std::string::npos);
  CHECK(slurm.out.find("0 pending, 0 running, 20 done, 0 failed") != std::string::npos);
  CHECK(file_bytes(s.csv) == csv);
  CHECK(file_bytes(s.report) == report);  // with the figure a task drew, linked as locally
  CHECK(fs::exists(s.dir / "figures/d07.png"));
  CHECK(file_bytes((s.dir / "logs/study.yaml").string()).find("executor: slurm") !=
        std::string::npos);
}

TEST_CASE(
    "a failed SLURM task is reported with its runs, exit code and log, and --retry-failed "
    "runs only them",
    "[slurm]") {
  // bad logs no plant output, so its metrics fail in the task (exit 2), after run a of
  // the same task has finished.
  StudyDir s = write_study(
      "retry", {"{name: a, set: [params.damping=0.5]}",
                "{name: bad, set: [params.damping=1, 'log.signals=[force.out]']}",
                "{name: c, set: [params.damping=2]}", "{name: d, set: [params.damping=3]}"});
  const auto first = aidrive_cli("study " + s.file + " --no-figures --on slurm --runs-per-task 2");
  INFO(first.out);
  CHECK(first.code == 1);
  const std::string job = job_of(first.out);
  REQUIRE(!job.empty());
  const std::string log = (s.dir / "logs/slurm").string() + "/job-" + job + "_0.log";
  CHECK(first.out.find("1 of 4 runs have no outcome") != std::string::npos);
  CHECK(first.out.find("run 'bad': task 0 of job " + job + ": FAILED, exit code 2, log " + log) !=
        std::string::npos);
  CHECK(file_bytes(log).find("is not logged") != std::string::npos);
  CHECK_FALSE(fs::exists(s.csv));
  // The user fixes the run and retries: one task with the one run.
  std::string text = file_bytes(s.file);
  text.replace(text.find(", 'log.signals=[force.out]'"), 27, "");
  std::ofstream(s.file) << text;
  const auto retry =
      aidrive_cli("study " + s.file + " --no-figures --on slurm --runs-per-task 2 --retry-failed");
  INFO(retry.out);
  REQUIRE(retry.code == 0);
  CHECK(retry.out.find("1 tasks of up to 2 runs") != std::string::npos);
  CHECK(retry.out.find("1 of 4 runs ran now, 3 kept their outcomes") != std::string::npos);
  const std::string csv = file_bytes(s.csv);
  const auto local = aidrive_cli("study " + s.file + " --no-figures -j 2");
  REQUIRE(local.code == 0);
  CHECK(file_bytes(s.csv) == csv);
}

TEST_CASE("Ctrl-C cancels the array, keeps the finished runs and --retry-failed runs the rest",
          "[slurm]") {
  // Runs paced by the wall clock (1.5 s each), one task at a time: at the signal
  // (after 4 s) some have finished and one runs.
  std::vector<std::string> runs;
  for (int k = 0; k < 4; ++k)
    runs.push_back(
        fmt::format("{{name: w{}, set: [params.damping={}, time.duration=1.5, "
                    "time.clock=wall]}}",
                    k, 1 + k));
  const StudyDir s = write_study("interrupt", runs);
  const auto stopped = aidrive_cli("study " + s.file + " --no-figures --on slurm --max-parallel 1",
                                   "timeout --preserve-status -s INT 4");
  INFO(stopped.out);
  CHECK(stopped.code == 130);
  const std::string job = job_of(stopped.out);
  REQUIRE(!job.empty());
  CHECK(stopped.out.find("scancel " + job) != std::string::npos);
  for (const auto& t : aidrive::slurm::array_tasks(job))
    CHECK((t.state == aidrive::slurm::TaskState::done || t.job_state == "CANCELLED"));
  CHECK_FALSE(fs::exists(s.csv));
  int kept = 0;
  for (int k = 0; k < 4; ++k) kept += fs::exists(s.dir / fmt::format("logs/w{}/outcome.yaml", k));
  CHECK(kept < 4);
  const auto resumed = aidrive_cli("study " + s.file + " --no-figures --on slurm --retry-failed");
  INFO(resumed.out);
  REQUIRE(resumed.code == 0);
  CHECK(resumed.out.find(fmt::format("{} of 4 runs ran now, {} kept their outcomes", 4 - kept,
                                     kept)) != std::string::npos);
  CHECK(fs::exists(s.csv));
}

namespace {

struct TuneDir {
  fs::path dir;
  std::string file, journal;
};

// The toy tune (examples/tune/first_order_tune.yaml: two parameters, CRS2 then BOBYQA)
// with a budget of `evaluations`, its outputs under a fresh temporary directory.
TuneDir write_tune(const std::string& name, int evaluations) {
  TuneDir t;
  t.dir = fs::temp_directory_path() / ("aidrive_slurm_" + name);
  fs::remove_all(t.dir);
  fs::create_directories(t.dir);
  t.file = (t.dir / "tune.yaml").string();
  t.journal = (t.dir / "out/journal.csv").string();
  std::string text = file_bytes(aidrive::test::source_path("examples/tune/first_order_tune.yaml"));
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  };
  replace("out: runs/tune/first_order", "out: " + (t.dir / "out").string());
  replace("diagram: examples/tune/first_order.yaml",
          "diagram: " + aidrive::test::source_path("examples/tune/first_order.yaml"));
  replace("budget: {evaluations: 50}", fmt::format("budget: {{evaluations: {}}}", evaluations));
  std::ofstream(t.file) << text;
  return t;
}

// The "  path = value (start ...)" lines: the tuned values as printed.
std::string tuned_values(const std::string& out) {
  std::string lines;
  std::istringstream in(out);
  for (std::string l; std::getline(in, l);)
    if (l.rfind("  layer.", 0) == 0) lines += l + "\n";
  return lines;
}

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("a tune through SLURM, a job array per batch, ends with the local tune's best point "
          "and journal",
          "[slurm][tune]") {
  const TuneDir t = write_tune("tune", 8);
  const auto local = aidrive_cli("tune " + t.file + " --no-figures -j 2 2>&1");
  INFO(local.out);
  REQUIRE((local.code == 0 || local.code == 3));
  const auto rows = aidrive::test::journal_rows_without_wall_time(t.journal);
  REQUIRE(rows.size() >= 5);
  fs::remove_all(t.dir / "out");
  const auto slurm = aidrive_cli("tune " + t.file + " --no-figures --on slurm 2>&1");
  INFO(slurm.out);
  CHECK(slurm.code == local.code);
  CHECK(tuned_values(slurm.out) == tuned_values(local.out));
  CHECK(!tuned_values(slurm.out).empty());
  CHECK(aidrive::test::journal_rows_without_wall_time(t.journal) == rows);
  // Fewer arrays than evaluations (the global phase's points went as one), plus the
  // validation's.
  const int arrays = count_of(slurm.out, " tasks of up to 1 runs");
  CHECK(arrays >= 3);
  CHECK(arrays < static_cast<int>(rows.size()) + 1);
}

TEST_CASE("a tune whose SLURM task fails names the run and its log, exit 1", "[slurm][tune]") {
  const TuneDir t = write_tune("tune_fail", 8);
  const auto r =
      aidrive_cli("tune " + t.file + " --no-figures --on slurm --slurm-aidrive /bin/false 2>&1");
  INFO(r.out);
  CHECK(r.code == 1);
  const std::string job = job_of(r.out);
  REQUIRE(!job.empty());
  const std::string log = (t.dir / "out/evaluation-0/slurm").string() + "/job-" + job + "_0.log";
  CHECK(r.out.find("run 'p0-step': task 0 of job " + job + ": FAILED, exit code 1, log " + log) !=
        std::string::npos);
  CHECK(fs::exists(log));
  CHECK(r.out.find("--resume") != std::string::npos);
}

TEST_CASE("Ctrl-C of a tune on SLURM cancels the array, keeps a consistent journal, and "
          "--resume ends as an uninterrupted tune",
          "[slurm][tune]") {
  const TuneDir t = write_tune("tune_interrupt", 10);
  // Runs paced by the wall clock (0.6 s each), one task at a time: at the signal the
  // global phase's batch of 4 is under way.
  const std::string sets = " --set time.duration=0.6";
  const auto reference = aidrive_cli("tune " + t.file + " --no-figures -j 2" + sets + " 2>&1");
  INFO(reference.out);
  REQUIRE((reference.code == 0 || reference.code == 3));
  const auto rows = aidrive::test::journal_rows_without_wall_time(t.journal);
  fs::remove_all(t.dir / "out");
  const std::string slurm = " --no-figures --on slurm --max-parallel 1" + sets +
                            " --set time.clock=wall";
  const auto stopped =
      aidrive_cli("tune " + t.file + slurm + " 2>&1", "timeout --preserve-status -s INT 4");
  INFO(stopped.out);
  CHECK(stopped.code == 130);
  CHECK(stopped.out.find("slurm: interrupted: scancel") != std::string::npos);
  CHECK(stopped.out.find("--resume` continues") != std::string::npos);
  // Every journaled row is whole and one of the uninterrupted tune's.
  const auto kept = aidrive::test::journal_rows_without_wall_time(t.journal);
  CHECK(kept.size() >= 1);
  CHECK(kept.size() < rows.size());
  for (const auto& row : kept) CHECK(std::binary_search(rows.begin(), rows.end(), row));
  // Resumed unpaced (the clock paces the runs, it does not change them): faster.
  const auto resumed =
      aidrive_cli("tune " + t.file + " --no-figures --on slurm" + sets + " --resume 2>&1");
  INFO(resumed.out);
  CHECK(resumed.code == reference.code);
  CHECK(resumed.out.find(fmt::format("resuming: {} journaled evaluations", kept.size())) !=
        std::string::npos);
  CHECK(resumed.out.find(fmt::format("{} evaluations simulated", rows.size() - kept.size())) !=
        std::string::npos);
  CHECK(aidrive::test::journal_rows_without_wall_time(t.journal) == rows);
  CHECK(tuned_values(resumed.out) == tuned_values(reference.out));
}
