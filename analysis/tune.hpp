// `aidrive tune`: automatic tuning of diagram parameters to a step-response
// specification (docs/tuning-auto.md). An evaluation is a study (analysis/study.hpp)
// of the stage's scenarios with the candidate's values as overrides; NLopt searches
// the parameters scaled to [0, 1], a global phase then a local one, stage by stage
// (the thesis' bottom-up procedure), with constraints as a penalty.
//
//   tune_file.cpp      the tune file (strict YAML, like study files)
//   tune_eval.cpp      a batch of evaluations: one study, metrics, objective, constraints
//   tune_journal.cpp   the CSV journal, written as it goes and replayed by --resume
//   tune_optimise.cpp  the stages, NLopt in batches, budgets, progress, interruption
//   tune_report.cpp    overlay YAML, validation runs, figures and the Markdown report
#pragma once

#include <atomic>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/plot.hpp"
#include "analysis/study.hpp"
#include "engine/loader.hpp"
#include "engine/registry.hpp"

namespace aidrive {

/// A tuned value: a diagram parameter "block.param", one element "block.param[i]"
/// of a list, or "params.name".
struct TuneParameter {
  std::string path;
  std::string block, name;  ///< "block"/"params" and the parameter's name
  int element = -1;         ///< the list element, or -1
  double min = 0, max = 0;
  bool log = false;   ///< searched on log(value) (min > 0)
  double start = 0;   ///< given, or the first scenario's diagram value (resolve_starts)
  bool start_given = false;
  std::string where;
};

/// One run of an evaluation: a diagram with overrides; several with `seeds`.
struct TuneScenario {
  std::string name, diagram;
  std::vector<Override> overrides;
  double weight = 1;
  bool noise = true;          ///< false: every noise parameter of the diagram set to 0
  std::vector<long> seeds;    ///< one run per seed (every seed parameter set to it); empty = as given
  std::string where;
};

/// weight * metric, summed over the scenarios named (empty = the stage's scenarios).
struct ObjectiveTerm {
  std::string metric;
  std::vector<std::string> scenarios;
  double weight = 1;
  std::string where;
};

/// min <= metric <= max on each scenario named (empty = the stage's scenarios).
struct TuneConstraint {
  std::string metric;
  std::vector<std::string> scenarios;
  std::optional<double> min, max;
  double scale = 0;  ///< violations are divided by this (0: |bound|, or 1 when the bound is 0)
  std::string where;
};

struct TuneBudget {
  int evaluations = 0;  ///< 0 = no limit (then seconds must be given)
  double seconds = 0;   ///< wall seconds; 0 = no limit
};

struct TuneStage {
  std::string name;
  std::vector<std::size_t> parameters;  ///< indices into TuneSpec::parameters
  std::vector<std::size_t> scenarios;   ///< indices into TuneSpec::scenarios
  std::vector<ObjectiveTerm> objective;
  std::vector<TuneConstraint> constraints;
  TuneBudget budget;
  std::string where;
};

struct TuneSpec {
  std::string name, title, path;
  std::string out_dir;      ///< journal, overlay, validation logs
  std::string report;       ///< the Markdown report (default OUT/REPORT.md)
  std::string figures_dir;  ///< convergence and before/after figures (default OUT/figures)
  std::string intro;        ///< Markdown placed before the report's own text (instead of a title)
  std::vector<TuneParameter> parameters;
  std::vector<TuneScenario> scenarios;
  std::vector<MetricSpec> metrics;
  std::vector<TuneStage> stages;
  std::vector<ComparePanel> compare;  ///< the before/after figures' panels (default: metric signals)
  /// `experiments:` a study file whose runs the validation also runs with the start
  /// and the tuned values (the thesis' 8 experiments), with its own metrics; empty: none.
  std::string experiments;
  /// Its runs to re-run (`runs:`); default every run on the first scenario's diagram.
  std::vector<std::string> experiment_runs;
  std::string global = "crs2", local = "bobyqa";  ///< crs2 | esch | none; bobyqa | sbplx | none
  double global_share = 0.5;  ///< of each stage's budget
  unsigned seed = 1;
  double penalty = 100;   ///< weight of the summed relative constraint violations
  double failed = 1e6;    ///< the objective of an evaluation whose run fails or metric is undefined
};

/// Reads a tune file (paths inside relative to the current directory); every key is
/// checked (exit 2 at file:line:col).
TuneSpec load_tune(const std::string& path);
/// Fills each parameter's start from the first scenario's diagram (after its overrides
/// and `extra`) unless given, and checks that every path names a numeric value there.
void resolve_starts(TuneSpec& spec, const Registry& registry, const std::vector<Override>& extra);

/// Overrides that set the parameters to `values` (one per TuneSpec parameter), against
/// `diagram`'s own values for list elements.
std::vector<Override> parameter_overrides(const TuneSpec& spec, const std::vector<double>& values,
                                          const LoadedDiagram& diagram);

/// One evaluation's outcome.
struct Evaluation {
  int stage = 0, index = 0;
  std::string phase;               ///< start, global, local
  std::vector<double> values;      ///< every parameter's value (physical)
  std::string status = "ok";       ///< ok | infeasible | failed
  std::string error;               ///< why it failed
  double objective = 0;            ///< the weighted sum (NaN when failed)
  double penalised = 0;            ///< what the optimiser minimises
  std::map<std::string, double> metrics;       ///< "scenario:metric" -> value (defined ones)
  std::map<std::string, double> constraints;   ///< constraint label -> value
  std::map<std::string, double> violations;    ///< constraint label -> relative violation (> 0)
  double wall_seconds = 0;  ///< of its runs, summed
  bool replayed = false;     ///< taken from the journal (--resume), not simulated
  bool input_error = false;  ///< failed on bad input (a metric's signal not logged, a bad value)
};

/// Label of a stage's constraint k on a scenario, as in the journal and report:
/// "metric@scenario<=max" or ">=min".
std::string constraint_label(const TuneConstraint& c, const std::string& scenario, bool upper);

struct TuneOptions {
  int jobs = 1;                         ///< runs of one batch in parallel (threads executor)
  Executor executor = Executor::threads;  ///< where a batch's runs execute
  SlurmOptions slurm;                   ///< with Executor::slurm: one job array per batch
  bool resume = false;                  ///< replay the journal's evaluations
  double budget_scale = 1;              ///< multiplies every stage's budget
  std::vector<Override> overrides;      ///< applied to every scenario, after its own
  /// Set (Ctrl-C): the batch in progress stops (its running runs, or its SLURM array, are
  /// cancelled); its evaluations that ended are journaled, the tune ends interrupted.
  const std::atomic<bool>* stop = nullptr;
  std::function<void(const std::string&)> progress;  ///< the progress line, redrawn
  std::function<void(const std::string&)> message;   ///< other lines
};

/// A scenario's run overrides: its own, the command line's (opt.overrides), every
/// noise parameter of `base` (the scenario's diagram) at 0 unless `noise`, and every
/// noise seed at `*seed` when given.
std::vector<Override> scenario_overrides(const TuneScenario& sc, const TuneOptions& opt,
                                         const LoadedDiagram& base, const long* seed);

/// The study options of the tune's runs (jobs, executor, SLURM, stop).
StudyOptions study_options(const TuneOptions& options);

/// Evaluates `points` (each every parameter's values) of a stage as one batch: every
/// run of every point (its scenarios, once per seed) goes through one run_study on
/// options.executor (logs in `logs_dir`, removed afterwards). `done(i, e)` gets point
/// i's evaluation as soon as its last run has ended (so in the order they end, never
/// concurrently). A failed run or an undefined metric fails only its evaluation, a bad
/// value or a metric that names no logged signal too (input_error); throws
/// StudyInterrupted when options.stop was set (the points that ended went to `done`)
/// and RuntimeError naming the runs and logs when SLURM tasks failed.
std::vector<Evaluation> evaluate_batch(const TuneSpec& spec, int stage,
                                       const std::vector<std::vector<double>>& points,
                                       const Registry& registry, const TuneOptions& options,
                                       const std::string& logs_dir,
                                       const std::function<void(std::size_t, const Evaluation&)>& done);

struct StageResult {
  std::vector<double> start, best;  ///< every parameter's value
  Evaluation best_eval;
  int evaluations = 0, simulated = 0;
  int batches = 0;  ///< batches simulated (each one run_study: one SLURM array)
  double wall_seconds = 0;
  std::vector<double> best_so_far;  ///< penalised objective after each evaluation
};

struct TuneResult {
  std::vector<StageResult> stages;
  std::vector<double> start, best;
  bool interrupted = false;
  bool feasible = true;            ///< the final stage's best satisfies every constraint
  std::string binding;             ///< the most violated constraint of the best, if any
  int simulated = 0;               ///< evaluations actually simulated (not replayed)
};

/// The journal: <out_dir>/journal.csv.
std::string journal_path(const TuneSpec& spec);
class Journal {
 public:
  /// Opens the journal; with `resume`, reads the evaluations already in it (a cut last
  /// line is dropped) and appends, else starts it afresh.
  Journal(const TuneSpec& spec, bool resume);
  /// The journaled evaluation of `values` in `stage`, if any.
  std::optional<Evaluation> find(int stage, const std::vector<double>& values) const;
  /// Appends one line and flushes it.
  void write(const Evaluation& e);
  std::size_t replayable() const { return known_.size(); }

 private:
  std::vector<std::string> columns_;
  std::map<std::string, Evaluation> known_;
  std::string path_;
};

/// Runs every stage (each from the previous one's best), writing the journal as it goes.
TuneResult run_tune(const TuneSpec& spec, const Registry& registry, const TuneOptions& options);

/// The outputs: <out>/tuned.yaml (the tuned values as a `set:` list), the validation
/// (start and tuned values on every scenario), the convergence and before/after figures
/// and the report (spec.report). Returns the report's path.
std::string write_tune_outputs(const TuneSpec& spec, const TuneResult& result,
                               const Registry& registry, const TuneOptions& options,
                               bool figures);

}  // namespace aidrive
