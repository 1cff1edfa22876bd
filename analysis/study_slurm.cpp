// A study's runs as one SLURM job array (docs/cluster.md): the runs go into a
// study file in <logs>/slurm/, each array task runs its share of them with
// `aidrive study THAT_FILE --task-shard I` and leaves one outcome file per run,
// and this process waits, polling the controller, until every task has ended.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "analysis/slurm.hpp"
#include "analysis/study_parts.hpp"

namespace aidrive::study_parts {

namespace fs = std::filesystem;

namespace {

// The batch script: sbatch passes it the task's command line as arguments (no
// shell parses them), and it appends the task's index.
const char* task_script =
    "#!/bin/sh\n"
    "# aidrive study --on slurm: one array task runs its share of the study's runs.\n"
    "exec \"$@\" --task-shard \"$SLURM_ARRAY_TASK_ID\"\n";

struct Submission {
  std::string dir;         ///< <logs>/slurm
  std::string study_file;  ///< the runs of this array
  std::string job_id;
  int tasks = 0, runs_per_task = 1;
};

std::string absolute(const std::string& p) {
  return fs::absolute(p).lexically_normal().string();
}

// <logs>/slurm/submission-N.yaml with the first free N (earlier ones stay for reference).
std::string next_study_file(const std::string& dir) {
  for (int n = 1;; ++n) {
    const std::string f = fmt::format("{}/submission-{}.yaml", dir, n);
    if (!fs::exists(f)) return f;
  }
}

std::string this_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("aidrive") : p.string();
}

std::string task_log(const Submission& sub, int task) {
  return fmt::format("{}/job-{}_{}.log", sub.dir, sub.job_id, task);
}

// sbatch's arguments: the array, where its output goes, the user's options, then
// the script and the task's command line.
std::vector<std::string> sbatch_args(const Study& s, const StudyOptions& opt, const Submission& sub,
                                     const std::string& script) {
  const SlurmOptions& so = opt.slurm;
  std::vector<std::string> a = {
      fmt::format("--array=0-{}{}", sub.tasks - 1,
                  so.max_parallel > 0 ? fmt::format("%{}", so.max_parallel) : ""),
      "--job-name=aidrive-" + s.name, "--output=" + absolute(sub.dir) + "/job-%A_%a.log",
      "--chdir=" + fs::current_path().string()};
  if (!so.partition.empty()) a.push_back("--partition=" + so.partition);
  a.insert(a.end(), so.sbatch.begin(), so.sbatch.end());
  a.push_back(absolute(script));
  a.push_back(so.aidrive.empty() ? this_executable() : so.aidrive);
  a.push_back("study");
  a.push_back(absolute(sub.study_file));
  a.push_back("--runs-per-task");
  a.push_back(std::to_string(sub.runs_per_task));
  a.push_back("--task-of");
  a.push_back(s.path);
  if (!opt.figures) a.push_back("--no-figures");
  a.insert(a.end(), so.task_args.begin(), so.task_args.end());
  return a;
}

Submission submit(const Study& s, const std::vector<const RunSpec*>& runs,
                  const StudyOptions& opt) {
  Submission sub;
  sub.dir = s.logs_dir + "/slurm";
  fs::create_directories(sub.dir);
  sub.study_file = next_study_file(sub.dir);
  write_study_file(s, runs, opt, sub.study_file);
  const std::string script = sub.dir + "/task.sh";
  {
    std::ofstream f(script);
    f << task_script;
    if (!f) throw RuntimeError(fmt::format("cannot write '{}'", script));
  }
  sub.runs_per_task = std::max(1, opt.slurm.runs_per_task);
  sub.tasks = static_cast<int>((runs.size() + sub.runs_per_task - 1) / sub.runs_per_task);
  sub.job_id = slurm::submit(sbatch_args(s, opt, sub, script));
  if (opt.progress)
    opt.progress(
        fmt::format("slurm: job {}: {} tasks of up to {} runs ({}); task output in "
                    "{}/job-{}_TASK.log",
                    sub.job_id, sub.tasks, sub.runs_per_task, sub.study_file, sub.dir, sub.job_id));
  return sub;
}

struct Counts {
  int pending = 0, running = 0, done = 0, failed = 0;
  bool operator!=(const Counts& o) const {
    return pending != o.pending || running != o.running || done != o.done || failed != o.failed;
  }
};

Counts count(const std::map<int, slurm::TaskStatus>& tasks) {
  Counts c;
  for (const auto& [i, t] : tasks) {
    if (t.state == slurm::TaskState::pending) ++c.pending;
    if (t.state == slurm::TaskState::running) ++c.running;
    if (t.state == slurm::TaskState::done) ++c.done;
    if (t.state == slurm::TaskState::failed) ++c.failed;
  }
  return c;
}

// Sleeps `seconds` in short slices; false when the stop flag was set meanwhile.
bool pause(double seconds, const std::atomic<bool>* stop) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (stop && stop->load()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return !(stop && stop->load());
}

// The last states of every task the controller still knows; a transient
// scontrol failure is retried for about a minute.
std::map<int, slurm::TaskStatus> poll(const Submission& sub, int& failures) {
  std::map<int, slurm::TaskStatus> out;
  try {
    for (const auto& t : slurm::array_tasks(sub.job_id)) out[t.index] = t;
    failures = 0;
  } catch (const RuntimeError&) {
    if (++failures > 60) throw;
    out[-1] = {};  // "not known this time": the caller keeps waiting
  }
  return out;
}

bool active(const std::map<int, slurm::TaskStatus>& tasks) {
  for (const auto& [i, t] : tasks)
    if (i < 0 || t.state == slurm::TaskState::pending || t.state == slurm::TaskState::running)
      return true;
  return false;
}

// scancel, then wait (up to 30 s) until no task runs, so that none writes afterwards.
void cancel_and_wait(const Submission& sub, const StudyOptions& opt) {
  if (opt.progress) opt.progress(fmt::format("slurm: interrupted: scancel {}", sub.job_id));
  slurm::cancel(sub.job_id);
  int failures = 0;
  for (int k = 0; k < 60 && active(poll(sub, failures)); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
}

// Passes each run's outcome to opt.finished once, when its file has appeared.
class OutcomeWatch {
 public:
  OutcomeWatch(const Study& s, const std::vector<const RunSpec*>& runs, const StudyOptions& opt)
      : s_(s), runs_(runs), opt_(opt), reported_(runs.size(), false) {}
  void look() {
    if (!opt_.finished) return;
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      if (reported_[i]) continue;
      const auto o = read_outcome(outcome_path(s_, runs_[i]->name), fingerprint(s_, *runs_[i], opt_));
      if (!o) continue;
      reported_[i] = true;
      opt_.finished(static_cast<std::size_t>(runs_[i] - s_.runs.data()), *o);
    }
  }

 private:
  const Study& s_;
  const std::vector<const RunSpec*>& runs_;
  const StudyOptions& opt_;
  std::vector<bool> reported_;
};

// Waits until every task has ended (or the controller forgot the job); returns
// the last state seen of each task. Each poll passes the new outcomes on.
std::map<int, slurm::TaskStatus> wait_for(const Submission& sub, const StudyOptions& opt,
                                          OutcomeWatch& watch) {
  std::map<int, slurm::TaskStatus> last;
  Counts shown{-1, -1, -1, -1};
  int failures = 0;
  while (true) {
    if (!pause(opt.slurm.poll_seconds, opt.stop)) {
      cancel_and_wait(sub, opt);
      watch.look();
      throw StudyInterrupted(fmt::format("interrupted: job {} cancelled", sub.job_id));
    }
    const auto now = poll(sub, failures);
    watch.look();
    if (now.empty()) return last;  // ended long enough ago to be forgotten
    if (now.count(-1)) continue;
    last = now;
    const Counts c = count(last);
    if (c != shown && opt.progress)
      opt.progress(fmt::format("slurm: job {}: {} pending, {} running, {} done, {} failed",
                               sub.job_id, c.pending, c.running, c.done, c.failed));
    shown = c;
    if (!active(last)) return last;
  }
}

// The last line of a task's output that says something (its error, usually).
std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

// The tasks whose runs left no outcome, with what SLURM says of them.
std::vector<FailedTask> failed_tasks(const Study& s, const std::vector<const RunSpec*>& runs,
                                     const StudyOptions& opt, const Submission& sub,
                                     const std::map<int, slurm::TaskStatus>& states) {
  std::vector<FailedTask> out;
  for (int t = 0; t < sub.tasks; ++t) {
    FailedTask f;
    f.task = t;
    f.job_id = sub.job_id;
    f.log = task_log(sub, t);
    const auto st = states.find(t);
    f.job_state = st == states.end() ? "unknown" : st->second.job_state;
    f.exit_code = st == states.end() ? -1 : st->second.exit_code;
    for (std::size_t i = t * sub.runs_per_task;
         i < std::min(runs.size(), static_cast<std::size_t>(t + 1) * sub.runs_per_task); ++i)
      if (!read_outcome(outcome_path(s, runs[i]->name), fingerprint(s, *runs[i], opt)))
        f.runs.push_back(runs[i]->name);
    if (!f.runs.empty()) out.push_back(std::move(f));
  }
  return out;
}

std::string failure_text(const std::vector<FailedTask>& failed, std::size_t runs) {
  std::size_t missing = 0;
  for (const auto& f : failed) missing += f.runs.size();
  std::string text = fmt::format(
      "{} of {} runs have no outcome (their SLURM tasks ended without one):", missing, runs);
  for (const auto& f : failed) {
    text += fmt::format("\n  run{} '{}': task {} of job {}: {}, exit code {}, log {}",
                        f.runs.size() > 1 ? "s" : "", fmt::join(f.runs, "', '"), f.task, f.job_id,
                        f.job_state, f.exit_code, f.log);
    const std::string last = last_line(f.log);
    if (!last.empty()) text += "\n    " + last;
  }
  return text + "\nthe other runs keep their outcomes; --retry-failed runs only these again";
}

}  // namespace

std::string run_on_slurm(const Study& s, const std::vector<const RunSpec*>& runs,
                         const StudyOptions& opt) {
  const Submission sub = submit(s, runs, opt);
  OutcomeWatch watch(s, runs, opt);
  std::map<int, slurm::TaskStatus> states;
  try {
    states = wait_for(sub, opt, watch);
  } catch (const StudyInterrupted& e) {
    std::size_t kept = 0;
    for (const auto* r : runs)
      kept += read_outcome(outcome_path(s, r->name), fingerprint(s, *r, opt)).has_value();
    throw StudyInterrupted(
        fmt::format("{}; {} of {} runs have their outcome, --retry-failed runs the others",
                    e.what(), kept, runs.size()));
  }
  watch.look();
  const auto failed = failed_tasks(s, runs, opt, sub, states);
  if (!failed.empty()) throw StudyTasksFailed(failure_text(failed, runs.size()), failed);
  return sub.job_id;
}

}  // namespace aidrive::study_parts
