// aidrive: run, check and plot block diagrams; list the block types.
// Exit codes: 0 ok, 1 runtime error, 2 bad input, 130 interrupted (log kept);
// `tune` also 3 (the best point found violates a constraint).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <set>
#include <optional>
#include <thread>

#include <unistd.h>

#ifdef AIDRIVE_WITH_FIT
#include "analysis/fit.hpp"
#endif
#include "analysis/plot.hpp"
#include "analysis/run_record.hpp"
#include "analysis/stability.hpp"
#include "analysis/study.hpp"
#ifdef AIDRIVE_WITH_TUNE
#include "analysis/tune.hpp"
#endif
#include "blocks/ai/register.hpp"
#include "blocks/generic/register.hpp"
#include "engine/csv_log.hpp"
#include "engine/errors.hpp"
#include "engine/loader.hpp"
#include "engine/plugins.hpp"
#include "engine/process_exit.hpp"
#include "engine/solvers/solver.hpp"
#include "engine/version.hpp"
#include "engine/suggest.hpp"
#include "plant/register.hpp"
#ifdef AIDRIVE_WITH_ROS
#include "plant/ros/register.hpp"
#endif
#ifdef AIDRIVE_WITH_ROS2
#include "plant/ros2/register.hpp"
#endif

namespace {

using namespace aidrive;
namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
  g_stop.store(true);
}

Registry make_registry() {
  Registry r;
  register_generic_blocks(r);
  register_ai_blocks(r);
  register_plant_blocks(r);
#ifdef AIDRIVE_WITH_ROS
  register_ros_blocks(r);
#endif
#ifdef AIDRIVE_WITH_ROS2
  register_ros2_blocks(r);
#endif
  return r;
}

// The stock block types plus those of the plugins named by --plugin (relative to the
// working directory) and by the diagram's `plugins:` list (relative to the diagram).
Registry make_registry(const std::vector<std::string>& plugins, const std::string& diagram) {
  Registry r = make_registry();
  for (const auto& p : plugins) load_plugin({p, "--plugin " + p}, r);
  if (!diagram.empty())
    for (const auto& ref : diagram_plugins(diagram)) load_plugin(ref, r);
  return r;
}

std::vector<Override> parse_overrides(const std::vector<std::string>& sets) {
  std::vector<Override> out;
  for (const auto& s : sets) out.push_back(parse_override(s));
  return out;
}

// The command line as typed, for the run record.
std::string g_command;

void print_summary(const LoadedDiagram& d, const RunStats& stats, double wall_s,
                   const std::string& log_path) {
  std::cout << fmt::format(
      "{}: simulated {:.3f} s in {:.3f} s wall ({:.1f}x real time), {} "
      "sample hits, {} solver restarts\n",
      d.name, stats.t_end, wall_s, stats.t_end / std::max(wall_s, 1e-9), stats.sample_hits,
      stats.solver_restarts);
  if (stats.solver_steps > 0)
    std::cout << fmt::format(
        "solver: {} steps, {} RHS evaluations, {} Jacobians, {} LU factorisations, {} error-test "
        "and {} convergence failures\n",
        stats.solver_steps, stats.rhs_evals, stats.jacobians, stats.linear_setups,
        stats.error_test_fails, stats.convergence_fails);
  if (stats.wall_clock)
    std::cout << fmt::format(
        "wall clock: {} overruns, max lateness {:.3f} ms{}\n", stats.overruns,
        stats.max_lateness * 1e3,
        stats.triggered_hits > 0
            ? fmt::format(", {} hits released early by a trigger", stats.triggered_hits)
            : "");
  for (const auto& line : stats.reports) std::cout << line << "\n";
  std::cout << "log: " << log_path << "\n";
}

// Passes rows on to the log and keeps the last simulated time, for the progress line.
class ProgressSink : public LogSink {
 public:
  explicit ProgressSink(LogSink& inner) : inner_(inner) {}
  void describe(const std::vector<LogColumn>& c) override { inner_.describe(c); }
  void header(const std::vector<std::string>& c) override { inner_.header(c); }
  void row(double t, const std::vector<double>& v) override {
    inner_.row(t, v);
    t_.store(t, std::memory_order_relaxed);
  }
  void flush() override { inner_.flush(); }
  double t() const { return t_.load(std::memory_order_relaxed); }

 private:
  LogSink& inner_;
  std::atomic<double> t_{0.0};
};

// On a terminal, once a run has taken more than ~2 s ($AIDRIVE_PROGRESS_AFTER
// seconds), a line of simulated time, rate and ETA on stderr, redrawn in place.
class ProgressLine {
 public:
  ProgressLine(const ProgressSink& sink, double duration, bool enabled)
      : sink_(sink), duration_(duration) {
    if (!enabled || !isatty(STDERR_FILENO)) return;
    const char* after = std::getenv("AIDRIVE_PROGRESS_AFTER");
    const double delay = after ? std::atof(after) : 2.0;
    thread_ = std::thread([this, delay] { loop(delay); });
  }
  ~ProgressLine() {
    done_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  void loop(double delay) {
    const auto t0 = std::chrono::steady_clock::now();
    bool shown = false;
    while (!done_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (done_ || wall < delay) continue;
      const double t = sink_.t(), rate = t / std::max(wall, 1e-9);
      std::cerr << fmt::format("\r{:.1f} / {:.1f} s simulated, {:.1f}x real time, ETA {:.0f} s\033[K",
                               t, duration_, rate, rate > 0 ? (duration_ - t) / rate : 0.0)
                << std::flush;
      shown = true;
    }
    if (shown) std::cerr << "\r\033[K" << std::flush;  // the line goes, the summary follows
  }

  const ProgressSink& sink_;
  double duration_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

// Draws the diagram's figure of what was logged; without gnuplot, a warning.
void draw_run_figure(const LoadedDiagram& d, const std::string& log_path,
                     const std::string& out_dir, bool quiet) {
  if (d.plot.empty()) return;
  std::string fig = out_dir + "/figure.png";
  try {
    plot_log(log_path, d.plot, fig, d.name);
  } catch (const PlotterMissing& e) {
    std::cerr << "aidrive: warning: figure skipped: " << e.what() << "\n";
    return;
  }
  if (!quiet) std::cout << "figure: " << fig << "\n";
}

int cmd_run(const std::string& file, const std::vector<std::string>& sets,
            const std::vector<std::string>& plugins, std::string out_dir, bool no_plot, bool wall,
            bool quiet) {
  Registry registry = make_registry(plugins, file);
  std::vector<Override> overrides = parse_overrides(sets);
  if (wall) overrides.push_back({"time.clock", "wall"});  // so that the record says so
  LoadedDiagram d = load_diagram_file(file, registry, overrides);
  if (out_dir.empty()) out_dir = "runs/" + d.name;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec)
    throw RuntimeError(
        fmt::format("cannot create output directory '{}': {}", out_dir, ec.message()));
  const std::string log_path = out_dir + "/log.csv", record_path = out_dir + "/run.yaml";
  RunRecord record;
  record.command = g_command;
  record.source = file;
  record.overrides = sets;
  record.wall_clock = wall;
  record.started = utc_now();
  write_run_record(record_path, d, record);  // status "running" until it ends
  auto t0 = std::chrono::steady_clock::now();
  auto finish = [&](const RunStats* stats, int exit_status, const std::string& message) {
    record.stats = stats;
    record.exit_status = exit_status;
    record.message = message;
    record.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_run_record(record_path, d, record);
  };
  std::optional<CsvLog> log;
  std::optional<ProgressSink> progress;
  std::optional<Simulator> sim;
  RunStats stats;
  try {
    log.emplace(log_path);
    sim.emplace(*d.diagram, d.time);
    progress.emplace(*log);
    sim->set_log(&*progress, d.log);
    sim->set_stop_flag(&g_stop);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    ProgressLine line(*progress, d.time.duration, !quiet);
    stats = sim->run();
  } catch (const std::exception& e) {
    const bool input = dynamic_cast<const InputError*>(&e) != nullptr;
    finish(sim ? &sim->stats() : nullptr, input ? 2 : 1, e.what());
    if (log) std::cerr << fmt::format("aidrive: the log up to the failure is in {}\n", log_path);
    throw;
  }
  double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!quiet) print_summary(d, stats, wall_s, log_path);
  const std::string message =
      stats.interrupted ? fmt::format("interrupted at t = {:.3f} s", stats.t_end) : "";
  finish(&stats, stats.interrupted ? 130 : 0, message);
  if (!no_plot) draw_run_figure(d, log_path, out_dir, quiet);
  if (stats.interrupted) {
    std::cerr << fmt::format("aidrive: {}; log kept in {}\n", message, log_path);
    return 130;
  }
  return 0;
}

std::string sample_time_text(const Block& b) {
  const SampleTime& st = b.sample_time();
  if (!st.is_discrete()) return "continuous";
  return st.offset != 0 ? fmt::format("{} Hz (offset {} s)", st.rate, st.offset)
                        : fmt::format("{} Hz", st.rate);
}

int cmd_check(const std::string& file, const std::vector<std::string>& sets,
              const std::vector<std::string>& plugins) {
  Registry registry = make_registry(plugins, file);
  LoadedDiagram d = load_diagram_file(file, registry, parse_overrides(sets));
  const Diagram& g = *d.diagram;
  std::cout << fmt::format("diagram '{}' ({}): {} blocks, {} continuous states\n", d.name, file,
                           g.slots.size(), g.xc_total);
  std::cout << fmt::format("time: duration {} s, solver {}{}, {} clock\n", d.time.duration,
                           d.time.solver, find_solver(d.time.solver).fixed_step
                               ? fmt::format(" (step {} s)", d.time.step)
                               : fmt::format(" (rtol {}, atol {})", d.time.rtol, d.time.atol),
                           d.time.wall_clock ? "wall" : "simulated");
  std::cout << fmt::format("solver {}: {}\n", d.time.solver, d.time.solver_why);
  std::cout << "blocks (execution order):\n";
  for (int s : g.order) {
    const auto& slot = g.slots[s];
    std::string ports;
    for (std::size_t i = 0; i < slot.in_sizes.size(); ++i)
      ports += fmt::format("{}{}[{}]", ports.empty() ? "" : " ", slot.block->inputs()[i].name,
                           slot.in_sizes[i]);
    ports += " ->";
    for (std::size_t i = 0; i < slot.out_sizes.size(); ++i)
      ports += fmt::format(" {}[{}]", slot.block->outputs()[i].name, slot.out_sizes[i]);
    std::cout << fmt::format("  {:<24} {:<20} {:<18} xc {:<3} xd {:<3} {}\n", slot.name, slot.type,
                             sample_time_text(*slot.block), slot.xc_size, slot.xd_size, ports);
  }
  std::cout << fmt::format("log: {} Hz, {}\n", d.log.rate,
                           d.log.signals.empty()
                               ? std::string("every output")
                               : fmt::format("{}", fmt::join(d.log.signals, ", ")));
  std::cout << "ok\n";
  return 0;
}

int cmd_blocks(const std::string& only, const std::vector<std::string>& plugins) {
  Registry registry = make_registry(plugins, "");
  if (!only.empty() && !registry.find(only))
    throw InputError(fmt::format("unknown block type '{}'{}; known types: {}", only,
                                 did_you_mean(only, registry.types()),
                                 fmt::join(registry.types(), ", ")));
  for (const auto& [type, entry] : registry.entries()) {
    if (!only.empty() && type != only) continue;
    const BlockDoc& doc = entry.doc;
    std::cout << fmt::format("{}\n  {}\n", type, doc.summary);
    if (!doc.params.empty()) std::cout << "  parameters:\n";
    // Column widths from the longest entries of this block.
    std::size_t name_w = 8, value_w = 10;
    for (const auto& p : doc.params) {
      name_w = std::max(name_w, p.name.size());
      value_w = std::max(value_w, p.fallback.size() + 2);
    }
    for (const auto* list : {&doc.inputs, &doc.outputs})
      for (const auto& p : *list) {
        name_w = std::max(name_w, p.name.size());
        value_w = std::max(value_w, p.size.size() + 2);
      }
    value_w = std::min<std::size_t>(value_w, 24);
    for (const auto& p : doc.params)
      std::cout << fmt::format("    {:<{}} {:<{}} {}\n", p.name, name_w,
                               p.fallback.empty() ? "(required)" : "= " + p.fallback, value_w,
                               p.doc);
    auto ports = [&](const char* what, const std::vector<PortDoc>& list) {
      if (list.empty()) return;
      std::cout << fmt::format("  {}:\n", what);
      for (const auto& p : list) {
        std::cout << fmt::format("    {:<{}} {:<{}} {}{}\n", p.name, name_w,
                                 p.size.empty() ? "" : "[" + p.size + "]", value_w, p.doc,
                                 p.unit.empty() ? "" : " [" + p.unit + "]");
        // The elements, as figures label them: "0 v_x [m/s], 1 v_y [m/s], ...".
        std::vector<std::string> parts;
        const PortInfo info = p.info();
        for (std::size_t i = 0; i < p.components.size(); ++i) {
          const std::string unit = info.unit_of(static_cast<int>(i));
          parts.push_back(fmt::format("{} {}{}", i, p.components[i].label,
                                      unit.empty() ? "" : " [" + unit + "]"));
        }
        if (!parts.empty())
          std::cout << fmt::format("    {:<{}} {:<{}} elements: {}\n", "", name_w, "", value_w,
                                   fmt::join(parts, ", "));
      }
    };
    ports("inputs", doc.inputs);
    ports("outputs", doc.outputs);
    std::cout << "\n";
  }
  return 0;
}

// Several logs: every signal drawn once per log, labelled (default: the log's folder name).
int cmd_plot(const std::vector<std::string>& logs, const std::string& signals,
             const std::string& labels, const std::string& x, std::string out,
             const std::string& title) {
  auto split = [](const std::string& text) {
    std::vector<std::string> parts;
    std::stringstream ss(text);
    for (std::string s; std::getline(ss, s, ',');)
      if (!s.empty()) parts.push_back(s);
    return parts;
  };
  const std::vector<std::string> sigs = split(signals), names = split(labels);
  if (out.empty()) out = (fs::path(logs[0]).parent_path() / "figure.png").string();
  if (logs.size() == 1) {
    std::vector<PlotPanel> panels;
    for (const auto& s : sigs) panels.push_back({"", {s}, x});
    plot_log(logs[0], panels, out, title);
  } else {
    if (!x.empty()) throw InputError("--x draws one log; give a single log with --x");
    if (!names.empty() && names.size() != logs.size())
      throw InputError(fmt::format("--labels gives {} names for {} logs", names.size(),
                                   logs.size()));
    std::vector<std::pair<std::string, std::string>> runs;
    for (std::size_t i = 0; i < logs.size(); ++i)
      runs.emplace_back(
          names.empty() ? fs::absolute(logs[i]).parent_path().filename().string() : names[i],
          logs[i]);
    std::vector<ComparePanel> panels;
    for (const auto& s : sigs) panels.push_back({"", {s}});
    plot_compare(runs, panels, out, title);
  }
  std::cout << "figure: " << out << "\n";
  return 0;
}

// The default of -j: every core.
int default_jobs() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

// Where the runs of `aidrive study` and `aidrive tune` execute (--on and the SLURM options).
struct ExecutorCli {
  std::string on = "local";
  SlurmOptions slurm;
};

// The options of `aidrive study`.
struct StudyCli {
  int jobs = 0;
  std::string only;
  bool no_figures = false, retry_failed = false;
  ExecutorCli where;
  int task_shard = -1;  ///< the internal mode of a SLURM array task (hidden options)
  std::string task_of;  ///< ... and the study file it comes from, for the run records
};

// --on and the SLURM options, the same for study and tune; `on_help` says what runs where.
void add_executor_options(CLI::App* cmd, ExecutorCli& cli, const std::string& on_help) {
  cmd->add_option("--on", cli.on, on_help)->check(CLI::IsMember({"local", "slurm"}));
  cmd->add_option("--partition", cli.slurm.partition,
                  "SLURM partition (default: the cluster's default)");
  cmd->add_option("--max-parallel", cli.slurm.max_parallel,
                  "SLURM: at most N tasks running at once (the array's %N; default: no limit)");
  cmd->add_option("--runs-per-task", cli.slurm.runs_per_task,
                  "SLURM: consecutive runs per array task (default 1)");
  cmd->add_option("--sbatch", cli.slurm.sbatch,
                  "SLURM: one more sbatch argument, passed on as given, e.g. "
                  "--sbatch=--time=00:10:00 --sbatch=--mem-per-cpu=2G; repeatable")
      ->allow_extra_args(false);
  cmd->add_option("--slurm-aidrive", cli.slurm.aidrive,
                  "SLURM: the aidrive the tasks run (default: this executable's absolute path; "
                  "a bare name is looked up in the nodes' PATH)");
}

// Where the runs execute, from --on and the SLURM options (which need --on slurm, except
// in a SLURM task, which gets --runs-per-task).
void apply_executor(const ExecutorCli& cli, const std::vector<std::string>& plugins, bool task,
                    Executor& executor, SlurmOptions& slurm) {
  const bool slurm_options = !cli.slurm.partition.empty() || cli.slurm.max_parallel != 0 ||
                             cli.slurm.runs_per_task != 1 || !cli.slurm.sbatch.empty() ||
                             !cli.slurm.aidrive.empty();
  if (cli.on != "slurm" && !task && slurm_options)
    throw InputError("--partition, --max-parallel, --runs-per-task, --sbatch and --slurm-aidrive "
                     "need --on slurm");
  if (cli.slurm.runs_per_task < 1 || cli.slurm.max_parallel < 0)
    throw InputError("--runs-per-task must be at least 1 and --max-parallel not negative");
  if (cli.on != "slurm") return;
  executor = Executor::slurm;
  slurm = cli.slurm;
  for (const auto& p : plugins) slurm.task_args.insert(slurm.task_args.end(), {"--plugin", p});
}

int cmd_study(const std::string& file, const std::vector<std::string>& sets,
              const std::vector<std::string>& plugins, const StudyCli& cli) {
  Study study = load_study(file);
  if (!cli.task_of.empty()) study.path = cli.task_of;  // a SLURM task: records name the user's file
  // --plugin, then the plugins: list of every diagram the study runs (each read once).
  Registry registry = make_registry(plugins, "");
  std::set<std::string> diagrams;
  for (const auto& r : study.runs)
    if (diagrams.insert(r.diagram).second)
      for (const auto& ref : diagram_plugins(r.diagram)) load_plugin(ref, registry);
  StudyOptions opt;
  opt.jobs = cli.jobs > 0 ? cli.jobs : default_jobs();
  opt.figures = !cli.no_figures;
  opt.only = cli.only;
  opt.overrides = parse_overrides(sets);
  opt.retry_failed = cli.retry_failed;
  apply_executor(cli.where, plugins, cli.task_shard >= 0, opt.executor, opt.slurm);
  // Ctrl-C (or scancel's SIGTERM): finished runs keep their outcomes; exit 130.
  opt.stop = &g_stop;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  auto t0 = std::chrono::steady_clock::now();
  // On a terminal each "[done/total] ..." line also tells the rate and the ETA.
  const bool terminal = isatty(STDOUT_FILENO);
  opt.progress = [terminal, t0](const std::string& line) {
    int done = 0, total = 0;
    std::string eta;
    if (terminal && std::sscanf(line.c_str(), "[%d/%d]", &done, &total) == 2 && done > 0) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      eta = fmt::format("; {:.2f} runs/s, ETA {:.0f} s", done / std::max(wall, 1e-9),
                        wall / done * (total - done));
    }
    std::cout << line << eta << std::endl;
  };
  std::vector<RunOutcome> outcomes;
  try {
    if (cli.task_shard >= 0) {
      // One SLURM array task: its runs on the CPUs SLURM gave it; no report.
      const char* cpus = std::getenv("SLURM_CPUS_PER_TASK");
      opt.jobs = cli.jobs > 0 ? cli.jobs : std::max(1, cpus ? std::atoi(cpus) : 1);
      run_study_shard(study, registry, opt, cli.task_shard, cli.where.slurm.runs_per_task);
      return 0;
    }
    outcomes = run_study(study, registry, opt);
  } catch (const StudyInterrupted& e) {
    std::cerr << "aidrive: " << e.what() << "\n";
    return 130;
  }
  int stopped = 0, unstable = 0;
  for (const auto& o : outcomes) stopped += !o.ok, unstable += o.unstable;
  std::cout << fmt::format(
      "study '{}': {} runs ({} stopped early, {} of them unstable) in {:.1f} s\nreport: {}\n"
      "table: {}\n",
      study.name, outcomes.size(), stopped, unstable,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), study.report,
      study.csv);
  if (!cli.no_figures) std::cout << "figures: " << study.figures_dir << "/\n";
  return 0;
}

#ifdef AIDRIVE_WITH_FIT
// aidrive fit: the estimates, each recording's R^2 and where the outputs went.
int cmd_fit(const std::string& file, const std::vector<std::string>& plugins, int jobs,
            const std::string& out, bool no_figures) {
  const FitSpec spec = load_fit(file);
  Registry registry = make_registry(plugins, spec.diagram);
  FitOptions opt;
  opt.jobs = jobs > 0 ? jobs : default_jobs();
  opt.figures = !no_figures;
  opt.out = out;
  opt.progress = [](const std::string& line) { std::cout << line << std::endl; };
  const FitResult r = run_fit(spec, registry, opt);
  std::cout << fmt::format("fit '{}': {} iterations, cost {:.6g} -> {:.6g} ({})\n", spec.name,
                           r.iterations, r.cost_start, r.cost, r.termination);
  for (const auto& e : r.estimates)
    std::cout << (e.identified ? fmt::format("  {} = {:.6g} +- {:.2g} (start {:.6g}){}\n", e.name,
                                             e.value, e.sigma, e.start,
                                             e.at_bound ? ", on a bound" : "")
                               : fmt::format("  {} = {:.6g} NOT IDENTIFIED: {} (start {:.6g})\n",
                                             e.name, e.value, e.note, e.start));
  for (const auto& s : r.scores)
    std::cout << fmt::format("  R^2 {:.4f}  {} {} against {}{}\n", s.r2, s.recording, s.signal,
                             s.column, s.validation ? " (held out)" : "");
  for (const auto& w : r.warnings) std::cout << "warning: " << w << "\n";
  std::cout << fmt::format("report: {0}/fit.yaml\noverlay: {0}/overlay*.yaml\njournal: "
                           "{0}/journal.csv\n",
                           r.out);
  return 0;
}
#endif

int cmd_stability(const std::string& file, const std::vector<std::string>& sets,
                  const std::vector<std::string>& plugins, double at, bool json,
                  const std::string& figure, int max_modes, const std::string& threshold,
                  int scan) {
  Registry registry = make_registry(plugins, file);
  StabilityOptions options;
  options.at = at;
  if (!threshold.empty()) {
    // KEY=LO:HI[:TOL]
    const auto eq = threshold.find('=');
    double lo = 0, hi = 0, tol = 0;
    char extra = 0;
    const int n = eq == std::string::npos
                      ? 0
                      : std::sscanf(threshold.c_str() + eq + 1, "%lf:%lf:%lf%c", &lo, &hi, &tol, &extra);
    if (n != 2 && n != 3)
      throw InputError(fmt::format(
          "--threshold '{}': expected block.param=LO:HI or block.param=LO:HI:TOLERANCE", threshold));
    if (n == 2) tol = 0.01 * std::abs(hi - lo);
    const ThresholdResult t = find_threshold(file, registry, parse_overrides(sets),
                                             threshold.substr(0, eq), lo, hi, tol, options, scan);
    std::cout << (json ? threshold_json(t) : threshold_text(t));
    if (!figure.empty()) {
      plot_threshold(t, figure);
      if (!json) std::cout << "figure: " << figure << "\n";
    }
    return 0;
  }
  const StabilityResult r = analyse_stability(file, registry, parse_overrides(sets), options);
  std::cout << (json ? stability_json(r) : stability_text(r, max_modes));
  if (!figure.empty()) {
    plot_stability_spectrum(r, figure);
    if (!json) std::cout << "figure: " << figure << "\n";
  }
  return 0;
}

#ifdef AIDRIVE_WITH_TUNE
// Exit 0 when the result meets every constraint, 3 when the best point found violates
// one (the report names it), 130 when interrupted (journal kept: --resume continues).
int cmd_tune(const std::string& file, const std::vector<std::string>& sets,
             const std::vector<std::string>& plugins, int jobs, bool resume, double budget_scale,
             bool no_figures, const ExecutorCli& where) {
  TuneSpec spec = load_tune(file);
  Registry registry = make_registry(plugins, "");
  std::set<std::string> diagrams;
  for (const auto& s : spec.scenarios)
    if (diagrams.insert(s.diagram).second)
      for (const auto& ref : diagram_plugins(s.diagram)) load_plugin(ref, registry);
  TuneOptions opt;
  opt.jobs = jobs > 0 ? jobs : default_jobs();
  apply_executor(where, plugins, false, opt.executor, opt.slurm);
  opt.resume = resume;
  if (!(budget_scale > 0)) throw InputError("--budget-scale must be positive");
  opt.budget_scale = budget_scale;
  opt.overrides = parse_overrides(sets);
  resolve_starts(spec, registry, opt.overrides);
  opt.stop = &g_stop;
  const bool terminal = isatty(STDOUT_FILENO);
  opt.progress = [terminal](const std::string& line) {
    if (terminal)
      std::cout << "\r" << line << "\033[K" << std::flush;
    else
      std::cout << line << "\n";
  };
  opt.message = [terminal](const std::string& line) {
    std::cout << (terminal ? "\r\033[K" : "") << line << std::endl;
  };
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto t0 = std::chrono::steady_clock::now();
  const TuneResult r = run_tune(spec, registry, opt);
  if (terminal) std::cout << "\n";
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << fmt::format("tune '{}': {} evaluations simulated in {:.1f} s; journal: {}\n",
                           spec.name, r.simulated, wall, journal_path(spec));
  if (r.interrupted) {
    std::cerr << "aidrive: interrupted; the journal holds every evaluation that ended: "
                 "`aidrive tune " << file << " --resume` continues\n";
    return 130;
  }
  const std::string report = write_tune_outputs(spec, r, registry, opt, !no_figures);
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    std::cout << fmt::format("  {} = {:.6g} (start {:.6g})\n", spec.parameters[i].path, r.best[i],
                             r.start[i]);
  std::cout << fmt::format("overlay: {}/tuned.yaml\nreport: {}\n", spec.out_dir, report);
  if (!r.feasible) {
    std::cerr << fmt::format("aidrive: infeasible: the best point found violates {}; see {}\n",
                             r.binding, report);
    return 3;
  }
  return 0;
}
#endif

/// The exit code, honouring a block's request to skip static teardown
/// (engine/process_exit.hpp): the log is closed by now (cmd_run's scope).
int end_program(int code) {
  if (!exit_without_teardown_requested()) return code;
  std::cerr << fmt::format("aidrive: ending without library teardown ({})\n",
                           exit_without_teardown_reason());
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  std::_Exit(code);
}

// The --help footer of run and check: the registered solvers.
std::string solvers_help() {
  std::string text =
      "Solvers (time.solver; without it the default rule picks rosenbrock3 where a discrete "
      "output drives continuous states, else cvode-bdf, and `aidrive check` says which):";
  for (const SolverInfo* s : solvers()) text += fmt::format("\n  {:<12} {}", s->name, s->summary);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "aidrive: block diagrams for active inference controllers, run headless or on "
      "the robot.\nExit codes: 0 ok, 1 runtime error, 2 bad input, 130 interrupted "
      "(tune: 3 infeasible)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_line(), "print the version and the git commit it was built from");
  for (int i = 0; i < argc; ++i) g_command += (i ? " " : "") + std::string(argv[i]);

  std::string file, out_dir, only, signals, title, plot_x, labels;
  std::vector<std::string> logs;
  std::vector<std::string> sets, plugins;
  const char* plugin_help =
      "load block types from this shared library (a plugin, docs/extending.md); repeatable";
  bool no_plot = false, wall = false, quiet = false;

  auto* run = app.add_subcommand("run",
                                 "Run a diagram; writes DIR/log.csv, DIR/run.yaml (the run's "
                                 "record, which `aidrive run DIR/run.yaml` runs again) and "
                                 "DIR/figure.png when the diagram has a plot section");
  run->add_option("file", file, "diagram file (YAML)")->required();
  run->add_option("--set", sets,
                  "override a value: block.param=value, time.duration=20, log.rate=100, "
                  "params.name=value; vectors as [0.2,0,0.4]; block.param=~ deletes it (the "
                  "default applies); repeatable")
      ->take_all();
  run->add_option("--out", out_dir, "output directory (default runs/<diagram>/)");
  run->add_flag("--no-plot", no_plot, "do not draw the figure");
  run->add_flag("--wall-clock", wall, "pace simulated time to the wall clock (as on hardware)");
  run->add_flag("-q,--quiet", quiet,
                "print nothing but errors and warnings (and no progress line)");
  run->add_option("--plugin", plugins, plugin_help)->allow_extra_args(false);
  run->footer(solvers_help());

  auto* check = app.add_subcommand("check",
                                   "Validate a diagram; print blocks, rates, state "
                                   "sizes and the execution order");
  check->add_option("file", file, "diagram file (YAML)")->required();
  check->add_option("--set", sets, "override a value, as for run")->take_all();
  check->add_option("--plugin", plugins, plugin_help)->allow_extra_args(false);
  check->footer(solvers_help());

  auto* blocks = app.add_subcommand("blocks",
                                    "List every block type with its parameters, ports "
                                    "and a line of doc (every block also takes `bound`, its "
                                    "divergence bound, replacing time.bound)");
  blocks->add_option("type", only, "only this block type");
  blocks->add_option("--plugin", plugins, plugin_help)->allow_extra_args(false);

  auto* plot = app.add_subcommand("plot",
                                  "Draw signals of a log into a figure (gnuplot; PNG, "
                                  "SVG or PDF by the --out extension), one panel per "
                                  "signal group");
  plot->add_option("logs", logs,
                   "log.csv written by aidrive run; several logs are overlaid, each signal "
                   "once per log")
      ->required();
  plot->add_option("--signals", signals,
                   "comma-separated signals: block.port (every element) "
                   "or block.port[i]")
      ->required();
  plot->add_option("--out", out_dir,
                   "figure file, .png, .svg or .pdf (default: figure.png beside the log)");
  plot->add_option("--title", title, "figure title");
  plot->add_option("--labels", labels,
                   "comma-separated legend names of the logs, in order (default: each log's "
                   "folder name)");
  plot->add_option("--x", plot_x,
                   "draw against this element (block.port[i]) instead of t, e.g. the "
                   "robot's path: --x plant.truth[5] --signals plant.truth[6]");

  StudyCli study_cli;
  auto* study = app.add_subcommand("study",
                                   "Run a study file (many diagram runs with overrides), on "
                                   "this machine or as a SLURM job array (--on slurm, "
                                   "docs/cluster.md); write figures, a Markdown report and a "
                                   "CSV table of metrics. Ctrl-C keeps the finished runs' "
                                   "outcomes (exit 130); --retry-failed runs the others");
  study->add_option("file", file, "study file (YAML)")->required();
  study->add_option("--set", sets, "override applied to every run, as for run")->take_all();
  study->add_option("-j,--jobs", study_cli.jobs,
                    "runs in parallel (default: number of cores; in a SLURM task: "
                    "SLURM_CPUS_PER_TASK, else 1)");
  study->add_option("--only", study_cli.only, "only runs whose name contains this text");
  study->add_flag("--no-figures", study_cli.no_figures, "skip the figures");
  study->add_option("--plugin", plugins, plugin_help)->allow_extra_args(false);
  study->add_flag("--retry-failed", study_cli.retry_failed,
                  "run only the selected runs without an outcome (<logs>/<run>/outcome.yaml) "
                  "for their current diagram, overrides and metrics: those of failed or "
                  "cancelled SLURM tasks, or not reached before Ctrl-C; then write the report");
  add_executor_options(study, study_cli.where,
                       "where the runs execute: local (threads of this process; default) or "
                       "slurm (one job array; sbatch, scontrol and scancel on PATH)");
  // The internal mode of one array task (analysis/study_slurm.cpp writes its command line).
  study->add_option("--task-shard", study_cli.task_shard)->group("");
  study->add_option("--task-of", study_cli.task_of)->group("");

#ifdef AIDRIVE_WITH_FIT
  int fit_jobs = 0;  // its own options: independent of the other subcommands'
  bool fit_no_figures = false;
  std::string fit_out;
  auto* fit = app.add_subcommand(
      "fit",
      "Estimate a diagram's parameters from recordings (a fit file, docs/fitting.md): each "
      "with its standard uncertainty, or NOT IDENTIFIED when the data do not determine it; "
      "R^2 per signal on fitted and held-out recordings; writes fit.yaml, overlay.yaml, "
      "journal.csv and a figure per recording");
  fit->add_option("file", file, "fit file (YAML)")->required();
  fit->add_option("-j,--jobs", fit_jobs, "simulations in parallel (default: number of cores)");
  fit->add_option("--out", fit_out, "output folder (default: the fit file's out, runs/<fit>)");
  fit->add_flag("--no-figures", fit_no_figures, "skip the figures");
  fit->add_option("--plugin", plugins, plugin_help)->allow_extra_args(false);
#endif

  double at = std::numeric_limits<double>::quiet_NaN();
  bool json = false;
  std::string figure, threshold;
  int max_modes = 10, scan = 0;
  auto* stability = app.add_subcommand(
      "stability",
      "Linearise a diagram at time T of a deterministic run (every noise parameter 0, "
      "sources frozen at their value at T): eigenvalues of the continuous Jacobian, or, "
      "with discrete blocks, Floquet multipliers of the full state over the hyperperiod; "
      "prints the verdict and the least stable modes with the states that carry them. "
      "Exit 0 stable or not, 1 when the run to T fails (diverges), 2 bad input");
  stability->add_option("file", file, "diagram file (YAML)")->required();
  stability->add_option("--set", sets, "override a value, as for run")->take_all();
  stability->add_option("--at", at,
                        "the operating time T in s (default: time.duration); rounded down "
                        "to the diagram's time base");
  stability->add_flag("--json", json,
                      "print JSON instead: stable, growth_rate (the largest, 1/s), period (s; "
                      "0 for continuous eigenvalues), at, fixed_point, drift, modes [{growth_rate, "
                      "frequency_hz, damping_ratio, eigenvalue, states [{name, weight}]}]");
  stability->add_option("--figure", figure,
                        "also draw the spectrum (.png, .svg, .pdf; gnuplot): eigenvalues in the "
                        "complex plane, or multipliers with the unit circle; with --threshold, "
                        "the largest growth rate against the parameter at every value tried");
  stability->add_option("--modes", max_modes, "how many modes to list (default 10)");
  stability->add_option("--threshold", threshold,
                        "block.param=LO:HI[:TOL]: instead, bisect the parameter between LO and "
                        "HI (which must differ in verdict) on the sign of the largest growth "
                        "rate until the bracket is narrower than TOL (default 1 % of HI - LO); "
                        "prints the bracket and every value tried with its growth rate");
  stability->add_option("--scan", scan,
                        "with --threshold: first analyse N evenly spaced values from LO to HI "
                        "(drawn as a line in the figure), then bisect the first change of "
                        "verdict between neighbours (default 0: bisect LO:HI directly)");
  stability->add_option("--plugin", plugins, plugin_help)->allow_extra_args(false);

#ifdef AIDRIVE_WITH_TUNE
  int tune_jobs = 0;  // its own options: independent of the other subcommands'
  bool resume = false, tune_no_figures = false;
  double budget_scale = 1;
  ExecutorCli tune_where;
  auto* tune = app.add_subcommand(
      "tune",
      "Tune diagram parameters to a specification (docs/tuning-auto.md): stage by stage, "
      "NLopt (a seeded global phase, then a local one) minimises a weighted sum of study "
      "metrics over scenarios, constraints as a penalty. The points NLopt asks for without "
      "needing each other's values (the global phase's population) are simulated as one "
      "batch: all their runs at once, here or as one SLURM job array (--on slurm). Writes "
      "OUT/journal.csv as it goes, "
      "OUT/tuned.yaml, the report (default OUT/REPORT.md) with the convergence and before/after "
      "figures, and the "
      "validation of start and tuned values on every scenario. Exit 0 when every constraint "
      "holds at the result, 3 when the best point found violates one (the report names it), "
      "1 runtime error, 2 bad input, 130 interrupted (--resume continues)");
  tune->add_option("file", file, "tune file (YAML)")->required();
  tune->add_option("--set", sets, "override applied to every scenario, as for run")->take_all();
  tune->add_option("-j,--jobs", tune_jobs,
                   "runs of one batch (every scenario and seed of each of its evaluations) in "
                   "parallel (default: number of cores; not passed to SLURM tasks); the result "
                   "does not depend on it");
  tune->add_flag("--resume", resume,
                 "continue from OUT/journal.csv: journaled evaluations are replayed (same "
                 "parameters, same result, no simulation), the rest is simulated");
  tune->add_option("--budget-scale", budget_scale,
                   "multiply every stage's budget (evaluations and seconds) by this")
      ->check(CLI::PositiveNumber);
  tune->add_flag("--no-figures", tune_no_figures, "skip the figures");
  tune->add_option("--plugin", plugins, plugin_help)->allow_extra_args(false);
  add_executor_options(tune, tune_where,
                       "where the runs execute: local (threads of this process; default) or "
                       "slurm (each batch of evaluations, and the validation, one job array; "
                       "sbatch, scontrol and scancel on PATH; docs/cluster.md)");
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }

  int code = 0;
  try {
    if (*run) code = cmd_run(file, sets, plugins, out_dir, no_plot, wall, quiet);
    if (*check) code = cmd_check(file, sets, plugins);
    if (*blocks) code = cmd_blocks(only, plugins);
    if (*plot) code = cmd_plot(logs, signals, labels, plot_x, out_dir, title);
    if (*study) code = cmd_study(file, sets, plugins, study_cli);
#ifdef AIDRIVE_WITH_FIT
    if (*fit) code = cmd_fit(file, plugins, fit_jobs, fit_out, fit_no_figures);
#endif
    if (*stability) code = cmd_stability(file, sets, plugins, at, json, figure, max_modes, threshold, scan);
#ifdef AIDRIVE_WITH_TUNE
    if (*tune)
      code = cmd_tune(file, sets, plugins, tune_jobs, resume, budget_scale, tune_no_figures,
                      tune_where);
#endif
  } catch (const InputError& e) {
    std::cerr << "aidrive: error: " << e.what() << "\n";
    code = 2;
  } catch (const std::exception& e) {
    std::cerr << "aidrive: error: " << e.what() << "\n";
    code = 1;
  }
  return end_program(code);
}
