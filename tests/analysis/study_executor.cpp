// The pieces that let another process run a study's runs (a SLURM array task)
// and this one build the report: outcome files, the study file the tasks read,
// the SLURM commands' parsing, commands without a shell, and --retry-failed.
// No cluster here: tests/slurm runs the whole on a one-node SLURM cluster.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include "analysis/slurm.hpp"
#include "analysis/study.hpp"
#include "analysis/study_parts.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/sim_helpers.hpp"

namespace fs = std::filesystem;
using namespace aidrive;

namespace {

// A small study of the damped oscillator, its files under `dir`.
std::string write_study(const fs::path& dir, const std::string& extra_run = "") {
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "s.yaml").string();
  std::ofstream(path) << "study: s\n"
                      << "logs: " << (dir / "logs").string() << "\n"
                      << "report: " << (dir / "RESULTS.md").string() << "\n"
                      << "figures: " << (dir / "figures").string() << "\n"
                      << "defaults: {diagram: "
                      << test::source_path("examples/damped_oscillator.yaml")
                      << ", set: [time.duration=3, log.rate=20]}\n"
                      << "runs:\n"
                      << "  - {name: a, set: [params.damping=0.4], group: 'g, one'}\n"
                      << "  - {name: b, set: [params.damping=1.3]}\n"
                      << "  - {name: c, set: [params.damping=4]}\n"
                      << extra_run << "metrics:\n"
                      << "  - {name: rise, kind: rise_time, signal: [nothing.out, 'plant.out[0]'], "
                         "from: 1}\n"
                      << "  - {name: over, kind: overshoot, signal: 'plant.out[0]', from: 1}\n"
                      << "  - {name: rms, kind: rms, signal: 'plant.out[1]', window: [1.5, 3]}\n"
                      << "  - {name: settle, kind: settling_time, signal: 'plant.out[0]', from: 1, "
                         "band: 0.001}\n"
                      << "  - {name: ok, kind: stable, bound: .inf}\n";
  return path;
}

StudyOptions quiet_options(std::vector<std::string>* lines = nullptr) {
  StudyOptions opt;
  opt.figures = false;
  opt.jobs = 2;
  if (lines) opt.progress = [lines](const std::string& l) { lines->push_back(l); };
  return opt;
}

}  // namespace

TEST_CASE("an outcome file reads back to the same run, every number the same double",
          "[analysis][study][slurm]") {
  const fs::path dir = fs::temp_directory_path() / "aidrive_outcome_roundtrip";
  fs::remove_all(dir);
  fs::create_directories(dir);
  RunOutcome o;
  o.name = "run: one, \"quoted\"";
  o.group = "g, one";
  o.ok = false;
  o.unstable = true;
  o.error = "diverged at t = 0.3\nsecond line";
  o.t_end = 0.1 + 0.2;
  o.wall_seconds = 1e-300;
  o.figure = "f.png";
  o.values = {{"a", 2.0 / 3.0}, {"b", std::nullopt}, {"c [%]", -123456789.125e-7}};
  const std::string path = (dir / "outcome.yaml").string();
  study_parts::write_outcome(path, o, "abc");
  const auto back = study_parts::read_outcome(path, "abc");
  REQUIRE(back);
  CHECK(back->name == o.name);
  CHECK(back->group == o.group);
  CHECK(back->ok == o.ok);
  CHECK(back->unstable == o.unstable);
  CHECK(back->error == o.error);
  CHECK(back->t_end == o.t_end);
  CHECK(back->wall_seconds == o.wall_seconds);
  CHECK(back->figure == o.figure);
  CHECK(back->values == o.values);
  // Written for another specification (other overrides, metrics): not this run's outcome.
  CHECK_FALSE(study_parts::read_outcome(path, "abd"));
  CHECK_FALSE(study_parts::read_outcome((dir / "missing.yaml").string(), "abc"));
  CHECK_FALSE(fs::exists(path + ".part"));
}

TEST_CASE("the study file of a SLURM task loads back to the same runs and metrics",
          "[analysis][study][slurm]") {
  const fs::path dir = fs::temp_directory_path() / "aidrive_task_study_file";
  const Study s = load_study(write_study(dir));
  StudyOptions opt = quiet_options();
  opt.overrides = {parse_override("params.omega2=9")};
  const std::vector<const RunSpec*> runs = {&s.runs[2], &s.runs[0]};
  const std::string path = (dir / "task.yaml").string();
  study_parts::write_study_file(s, runs, opt, path);
  const Study t = load_study(path);
  CHECK(t.name == s.name);
  CHECK(t.logs_dir == s.logs_dir);
  CHECK(t.report == s.report);
  CHECK(t.csv == s.csv);
  CHECK(t.figures_dir == s.figures_dir);
  REQUIRE(t.runs.size() == 2);
  CHECK(t.runs[0].name == "c");
  CHECK(t.runs[1].group == "g, one");
  // The command line's overrides are in each run's list; the task gets none of its own.
  REQUIRE(t.runs[1].overrides.size() == 4);
  CHECK(t.runs[1].overrides[3].value == "9");
  const StudyOptions task_opt = quiet_options();
  for (std::size_t i = 0; i < runs.size(); ++i)
    CHECK(study_parts::fingerprint(t, t.runs[i], task_opt) ==
          study_parts::fingerprint(s, *runs[i], opt));
  REQUIRE(t.metrics.size() == s.metrics.size());
  CHECK(t.metrics[0].alternatives == s.metrics[0].alternatives);
  CHECK(t.metrics[2].window_from == 1.5);
  CHECK(std::isinf(t.metrics[4].bound));
  // A different override is a different specification.
  StudyOptions other = opt;
  other.overrides = {parse_override("params.omega2=10")};
  CHECK(study_parts::fingerprint(s, s.runs[0], other) !=
        study_parts::fingerprint(s, s.runs[0], opt));
}

TEST_CASE("scontrol's records of an array give each task's state and exit code",
          "[analysis][slurm]") {
  const std::string text =
      "JobId=7 ArrayJobId=7 ArrayTaskId=4-6,9%2 JobName=aidrive-s JobState=PENDING "
      "Reason=JobArrayTaskLimit ExitCode=0:0 StdOut=/a b/job-7_4294967294.log\n"
      "JobId=9 ArrayJobId=7 ArrayTaskId=1 JobName=aidrive-s JobState=RUNNING Reason=None "
      "ExitCode=0:0\n"
      "JobId=8 ArrayJobId=7 ArrayTaskId=0 JobName=x JobState=COMPLETED Reason=None ExitCode=0:0\n"
      "JobId=10 ArrayJobId=7 ArrayTaskId=2 JobName=JobState=COMPLETED JobState=FAILED "
      "Reason=NonZeroExitCode ExitCode=2:0\n"
      "JobId=11 ArrayJobId=7 ArrayTaskId=3 JobName=aidrive-s JobState=CANCELLED Reason=None "
      "ExitCode=0:15\n";
  const auto tasks = slurm::parse_job_records(text);
  REQUIRE(tasks.size() == 8);
  CHECK(tasks[0].index == 4);
  CHECK(tasks[2].index == 6);
  CHECK(tasks[3].index == 9);
  CHECK(tasks[3].state == slurm::TaskState::pending);
  CHECK(tasks[4].state == slurm::TaskState::running);
  CHECK(tasks[5].state == slurm::TaskState::done);
  CHECK(tasks[6].index == 2);
  CHECK(tasks[6].job_state == "FAILED");
  CHECK(tasks[6].state == slurm::TaskState::failed);
  CHECK(tasks[6].exit_code == 2);
  CHECK(tasks[7].state == slurm::TaskState::failed);
  CHECK(tasks[7].exit_code == 128 + 15);
  CHECK(slurm::classify("TIMEOUT") == slurm::TaskState::failed);
  CHECK(slurm::classify("COMPLETING") == slurm::TaskState::running);
}

TEST_CASE("a command's arguments reach it as given, without a shell", "[analysis][slurm]") {
  const std::string nasty = "a b; echo injected $(echo x) `echo y` \"q\" 'r' > file";
  const CommandResult r = run_command({"printf", "%s|%s", nasty, "--partition=x y"});
  CHECK(r.exit_code == 0);
  CHECK(r.out == nasty + "|--partition=x y");
  const CommandResult fail = run_command({"sh", "-c", "echo out; echo err >&2; exit 3"});
  CHECK(fail.exit_code == 3);
  CHECK(fail.out == "out\n");
  CHECK(fail.err == "err\n");
  CHECK(run_command({"/nonexistent/sbatch"}).exit_code == 127);
}

TEST_CASE(
    "with retry_failed a study runs only the runs without an outcome and builds the same table",
    "[analysis][study][slurm]") {
  const fs::path dir = fs::temp_directory_path() / "aidrive_retry_failed";
  const Study s = load_study(write_study(dir));
  run_study(s, test::all_blocks(), quiet_options());
  const std::string csv = test::file_bytes(s.csv), report = test::file_bytes(s.report);
  REQUIRE(!csv.empty());
  // Run b lost its outcome (its task failed); a's was written for other overrides.
  fs::remove(study_parts::outcome_path(s, "b"));
  StudyOptions other = quiet_options();
  other.overrides = {parse_override("params.omega2=1")};
  other.only = "a";
  run_study(s, test::all_blocks(), other);
  std::vector<std::string> lines;
  StudyOptions retry = quiet_options(&lines);
  retry.retry_failed = true;
  const auto out = run_study(s, test::all_blocks(), retry);
  REQUIRE(out.size() == 3);
  std::vector<std::string> ran;
  for (const auto& l : lines)
    if (l.rfind("[", 0) == 0) ran.push_back(l.substr(l.find(']') + 2, 1));
  std::sort(ran.begin(), ran.end());
  CHECK(ran == std::vector<std::string>{"a", "b"});
  CHECK(lines.back() == "2 of 3 runs ran now, 1 kept their outcomes");
  CHECK(test::file_bytes(s.csv) == csv);
  CHECK(test::file_bytes(s.report) == report);
  // Nothing left to run: the report is built from the outcome files alone.
  lines.clear();
  run_study(s, test::all_blocks(), retry);
  CHECK(lines == std::vector<std::string>{"0 of 3 runs ran now, 3 kept their outcomes"});
  CHECK(test::file_bytes(s.csv) == csv);
}

TEST_CASE("a study stopped by its stop flag keeps nothing half-done and resumes",
          "[analysis][study][slurm]") {
  const fs::path dir = fs::temp_directory_path() / "aidrive_study_stop";
  const Study s = load_study(write_study(dir));
  std::atomic<bool> stop{false};
  StudyOptions opt = quiet_options();
  opt.jobs = 1;
  opt.stop = &stop;
  // The flag goes up when the first run has finished.
  opt.progress = [&](const std::string&) { stop = true; };
  CHECK_THROWS_AS(run_study(s, test::all_blocks(), opt), StudyInterrupted);
  CHECK(fs::exists(study_parts::outcome_path(s, "a")));
  CHECK_FALSE(fs::exists(study_parts::outcome_path(s, "b")));
  CHECK_FALSE(fs::exists(s.csv));
  stop = false;
  std::vector<std::string> lines;
  StudyOptions retry = quiet_options(&lines);
  retry.retry_failed = true;
  CHECK(run_study(s, test::all_blocks(), retry).size() == 3);
  CHECK(lines.back() == "2 of 3 runs ran now, 1 kept their outcomes");
}

TEST_CASE("a study on SLURM checks every run before submitting and names a missing sbatch",
          "[analysis][study][slurm]") {
  const fs::path dir = fs::temp_directory_path() / "aidrive_slurm_no_sbatch";
  const std::string file = write_study(dir);
  // A bad override is bad input (exit 2) before sbatch is looked for.
  const auto bad = test::aidrive_cli("study " + file + " --on slurm --set plant.nosuch=1",
                                     "env PATH=/nonexistent");
  CHECK(bad.code == 2);
  CHECK(bad.out.find("nosuch") != std::string::npos);
  const auto none = test::aidrive_cli("study " + file + " --on slurm", "env PATH=/nonexistent");
  CHECK(none.code == 1);
  CHECK(none.out.find("sbatch is not on PATH") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "logs/a/outcome.yaml"));
}

TEST_CASE("a run stopped half-way keeps its log and a record that says so, without an outcome",
          "[analysis][study][slurm]") {
  const fs::path dir = fs::temp_directory_path() / "aidrive_study_stop_mid_run";
  const Study s = load_study(write_study(dir));
  std::atomic<bool> stop{false};
  StudyOptions opt = quiet_options();
  opt.only = "b";
  opt.overrides = {parse_override("time.clock=wall"), parse_override("time.duration=20")};
  opt.stop = &stop;
  // The flag goes up once the run has started logging (paced by the wall clock, it
  // would take 20 s).
  std::thread stopper([&] {
    while (!fs::exists(dir / "logs/b/log.csv"))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop = true;
  });
  CHECK_THROWS_AS(run_study(s, test::all_blocks(), opt), StudyInterrupted);
  stopper.join();
  CHECK_FALSE(fs::exists(study_parts::outcome_path(s, "b")));
  const std::string record = test::file_bytes((dir / "logs/b/run.yaml").string());
  CHECK(record.find("exit: 130") != std::string::npos);
  CHECK(record.find("interrupted at t = ") != std::string::npos);
}
