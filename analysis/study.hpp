// A study: many runs of diagrams with overrides, their figures, and a table of
// metrics written as Markdown and CSV. `aidrive study FILE` runs one; tests
// run reduced ones through run_study().
#pragma once

#include <atomic>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/plot.hpp"
#include "engine/csv_log.hpp"
#include "engine/errors.hpp"
#include "engine/loader.hpp"
#include "engine/registry.hpp"

namespace YAML {
class Node;
}

namespace aidrive {

struct MetricSpec {
  std::string name;  ///< column title
  std::string
      kind;  ///< rise_time | settling_time | overshoot | mean | mean_error | rms | peak | stable
            ///< | growth_rate (the largest of aidrive stability at `at`, 1/s)
            ///< | iae | ise | itae (of signal - target from `from`; a signal target per sample)
  std::string signal;  ///< "block.port[i]"
  /// Further signals tried in order when `signal` is not logged (a list in the file),
  /// so one column can compare diagrams whose blocks are named differently.
  std::vector<std::string> alternatives;
  std::string target = "final";  ///< "final" (mean of the last 0.5 s), a number, or a signal
  double from = 0;               ///< step time (s) for step-response metrics
  double band = 0.02;            ///< settling band
  double window_from = -1, window_to = -1;  ///< for mean/rms/peak (default: last 2 s)
  double bound = 1e3;  ///< stable: every logged |value| (or only `signal`'s, if given) below this
  /// growth_rate: the operating time T (s) of the stability analysis; NaN = time.duration.
  double at = std::numeric_limits<double>::quiet_NaN();
  std::string where;
};

/// growth_rate or growth_rate_without_neutral: a metric of the whole diagram,
/// linearised (aidrive stability), not of a logged signal.
bool is_growth_rate(const std::string& kind);

struct RunSpec {
  std::string name, diagram, group;
  std::vector<Override> overrides;
  bool figure = true;  ///< draw this run's own figure (its diagram's plot section)
  /// Metrics of the study this run does not compute (no value): `skip_metrics`,
  /// e.g. a stability analysis that only some runs need.
  std::vector<std::string> skip_metrics;
  std::string where;
};

struct Study {
  std::string name, title, path;
  std::string figures_dir, report, csv, intro, logs_dir;
  std::vector<RunSpec> runs;
  std::vector<MetricSpec> metrics;
  /// Panels drawn once per group, each signal overlaid for every run of the group
  /// (`compare:` in the file); empty = no group figures.
  std::vector<ComparePanel> compare;
};

struct RunOutcome {
  std::string name, group;
  bool ok = false;        ///< ran to its duration without an error
  bool unstable = false;  ///< stopped by the divergence guard (time.bound, a block's bound)
  std::string error;      ///< the error, when !ok
  double t_end = 0, wall_seconds = 0;
  std::map<std::string, std::optional<double>> values;  ///< metric name -> value (empty = n/a)
  std::string figure;                                   ///< PNG path, if drawn
};

/// Where a study's runs execute: threads of this process, or the tasks of one
/// SLURM job array (docs/cluster.md). Either way each run leaves its outcome in
/// <logs>/<run>/outcome.yaml and the report is built from those files.
enum class Executor { threads, slurm };

struct SlurmOptions {
  std::string partition;            ///< sbatch --partition (empty: the cluster's default)
  int max_parallel = 0;             ///< tasks running at once (the array's %N; 0: no limit)
  int runs_per_task = 1;            ///< consecutive runs per array task
  std::vector<std::string> sbatch;  ///< further sbatch arguments, passed on as given
  /// The aidrive the tasks run: an absolute path, or a name looked up in the nodes' PATH.
  std::string aidrive;
  std::vector<std::string> task_args;  ///< arguments every task also gets (--plugin P ...)
  double poll_seconds = 1;             ///< between two looks at the queue
};

struct StudyOptions {
  int jobs = 1;
  bool figures = true;
  std::string only;                 ///< run names containing this string (empty = all)
  std::vector<Override> overrides;  ///< applied to every run, after its own
  std::function<void(const std::string&)> progress;  ///< one line per finished run
  /// Called once for each run whose outcome is written, as it is (a thread's or a SLURM
  /// task's; on SLURM seen at the next poll), with the run's index in Study::runs; calls
  /// are never concurrent. `aidrive tune` journals an evaluation when its last run ends.
  std::function<void(std::size_t run, const RunOutcome&)> finished;
  Executor executor = Executor::threads;
  SlurmOptions slurm;  ///< with Executor::slurm
  /// Run only the selected runs that have no outcome for their current specification
  /// (diagram, overrides, metrics); the others keep theirs. Without it every selected
  /// run's outcome is removed first.
  bool retry_failed = false;
  /// Set (by Ctrl-C): no run starts any more, running ones stop (their array is
  /// cancelled), finished ones keep their outcomes, and run_study throws StudyInterrupted.
  const std::atomic<bool>* stop = nullptr;
};

/// run_study was stopped through StudyOptions::stop; retry_failed resumes it.
class StudyInterrupted : public RuntimeError {
 public:
  using RuntimeError::RuntimeError;
};

/// One SLURM array task that left runs without an outcome.
struct FailedTask {
  int task = 0;                   ///< array task index
  std::string job_id, job_state;  ///< e.g. "12", "FAILED" (or "unknown": the job was forgotten)
  int exit_code = 0;              ///< its exit code (128+N: signal N; -1 unknown)
  std::vector<std::string> runs;  ///< its runs that have no outcome
  std::string log;                ///< its output (stdout and stderr)
};

/// Runs ended without an outcome (their tasks failed or were cancelled); the
/// others keep theirs, and retry_failed runs only these again.
class StudyTasksFailed : public RuntimeError {
 public:
  StudyTasksFailed(const std::string& what, std::vector<FailedTask> tasks)
      : RuntimeError(what), failed(std::move(tasks)) {}
  std::vector<FailedTask> failed;
};

/// One entry of a `metrics:` list (the study's and the tune file's), checked key by key.
MetricSpec parse_metric(const YAML::Node& entry, const std::string& file);
/// Reads a study file; paths inside are relative to the current directory.
Study load_study(const std::string& path);
/// Runs it (on options.executor); writes logs, figures (if options.figures: each run's
/// own unless its `figure` is false, and one per group when the study has `compare`
/// panels), the Markdown report and the CSV. Throws InputError before anything runs
/// when a run's diagram or overrides are bad, StudyTasksFailed when SLURM tasks left
/// runs without outcome, StudyInterrupted when options.stop was set.
std::vector<RunOutcome> run_study(const Study& study, const Registry& registry,
                                  const StudyOptions& options);
/// The work of one SLURM array task: the runs shard*runs_per_task ... of the study
/// (each written to its outcome file; no report). `aidrive study FILE --task-shard I`.
void run_study_shard(const Study& study, const Registry& registry, const StudyOptions& options,
                     int shard, int runs_per_task);
/// "ok", "UNSTABLE" (diverged) or "STOPPED" (another runtime error).
std::string status(const RunOutcome& outcome);
/// The value of one metric on one log (empty when undefined, e.g. never settles).
std::optional<double> compute_metric(const MetricSpec& m, const MemoryLog& log, bool run_ok);

}  // namespace aidrive
