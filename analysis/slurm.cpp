#include "analysis/slurm.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <set>
#include <sstream>

#include "engine/errors.hpp"

namespace aidrive {

namespace {

// Reads both pipes until both are closed (poll, so that neither can fill up and
// block the child).
void drain(int out_fd, int err_fd, std::string& out, std::string& err) {
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  std::string* sinks[2] = {&out, &err};
  int open = 2;
  char buf[4096];
  while (open > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(fds[k].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[k]->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[k].fd);
        fds[k].fd = -1;
        --open;
      }
    }
  }
}

// The child's side: stdin from /dev/null, stdout and stderr into the pipes, then exec.
[[noreturn]] void exec_child(char* const* argv, int out_w, int err_w) {
  const int null_fd = open("/dev/null", O_RDONLY);
  if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
  dup2(out_w, STDOUT_FILENO);
  dup2(err_w, STDERR_FILENO);
  execvp(argv[0], argv);
  static const char msg[] = "cannot start the program\n";
  [[maybe_unused]] ssize_t w = write(STDERR_FILENO, msg, sizeof msg - 1);
  _exit(127);
}

int exit_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

}  // namespace

CommandResult run_command(const std::vector<std::string>& args) {
  if (args.empty()) throw RuntimeError("run_command: no program");
  // Everything the child needs is built before fork (after it, only async-signal-safe calls).
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int out_pipe[2], err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0) throw RuntimeError("cannot create a pipe");
  if (pipe2(err_pipe, O_CLOEXEC) != 0) {
    close(out_pipe[0]), close(out_pipe[1]);
    throw RuntimeError("cannot create a pipe");
  }
  const pid_t pid = fork();
  if (pid < 0) {
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) close(fd);
    throw RuntimeError(fmt::format("cannot start '{}': fork failed", args[0]));
  }
  if (pid == 0) exec_child(argv.data(), out_pipe[1], err_pipe[1]);
  close(out_pipe[1]);
  close(err_pipe[1]);
  CommandResult r;
  drain(out_pipe[0], err_pipe[0], r.out, r.err);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.exit_code = exit_status(status);
  return r;
}

namespace slurm {

namespace {

// The value of KEY= in one `scontrol -o` record ("" when absent); keys are
// matched at the start of a space-separated field.
std::string field(const std::string& record, const std::string& key) {
  const std::string k = key + "=";
  for (std::size_t p = record.find(k); p != std::string::npos; p = record.find(k, p + 1)) {
    if (p != 0 && record[p - 1] != ' ') continue;
    const std::size_t begin = p + k.size();
    return record.substr(begin, record.find(' ', begin) - begin);
  }
  return "";
}

// "4", "4-19", "3,5,7-9", each optionally followed by "%N" (the throttle).
std::vector<int> task_indices(std::string text) {
  std::vector<int> out;
  text = text.substr(0, text.find('%'));
  std::stringstream ss(text);
  for (std::string part; std::getline(ss, part, ',');) {
    const std::size_t dash = part.find('-');
    const int lo = std::atoi(part.substr(0, dash).c_str());
    const int hi = dash == std::string::npos ? lo : std::atoi(part.substr(dash + 1).c_str());
    for (int i = lo; i <= hi; ++i) out.push_back(i);
  }
  return out;
}

// ExitCode=N:S: the script's status N, or 128+S when signal S ended it.
int exit_code(const std::string& text) {
  const std::size_t colon = text.find(':');
  const int code = std::atoi(text.substr(0, colon).c_str());
  const int sig = colon == std::string::npos ? 0 : std::atoi(text.substr(colon + 1).c_str());
  return sig != 0 ? 128 + sig : code;
}

// A command's message on one line: its lines joined (SLURM's commands say the
// cause last, e.g. "failed to fetch config" after the DNS lookup that failed).
std::string message(const CommandResult& r, const std::string& program) {
  if (r.exit_code == 127 && r.err == "cannot start the program\n")
    return fmt::format(
        "{} is not on PATH (--on slurm needs SLURM's sbatch, scontrol and "
        "scancel)",
        program);
  std::string text = r.err.empty() ? r.out : r.err, out;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);)
    if (!line.empty()) out += (out.empty() ? "" : " / ") + line;
  return out.empty() ? "no message" : out;
}

}  // namespace

TaskState classify(const std::string& s) {
  static const std::set<std::string> pending = {"PENDING", "REQUEUED", "REQUEUE_HOLD",
                                                "REQUEUE_FED", "RESV_DEL_HOLD"};
  static const std::set<std::string> failed = {
      "FAILED",    "CANCELLED", "TIMEOUT",  "OUT_OF_MEMORY", "NODE_FAIL",
      "PREEMPTED", "BOOT_FAIL", "DEADLINE", "REVOKED",       "SPECIAL_EXIT"};
  if (s == "COMPLETED") return TaskState::done;
  if (pending.count(s)) return TaskState::pending;
  if (failed.count(s)) return TaskState::failed;
  return TaskState::running;  // CONFIGURING, RUNNING, COMPLETING, SUSPENDED, STAGE_OUT, ...
}

std::vector<TaskStatus> parse_job_records(const std::string& text) {
  std::vector<TaskStatus> out;
  std::stringstream ss(text);
  for (std::string record; std::getline(ss, record);) {
    const std::string ids = field(record, "ArrayTaskId"), state = field(record, "JobState");
    if (ids.empty() || state.empty()) continue;
    for (int i : task_indices(ids)) {
      TaskStatus t;
      t.index = i;
      t.job_state = state;
      t.state = classify(state);
      t.exit_code = exit_code(field(record, "ExitCode"));
      out.push_back(t);
    }
  }
  return out;
}

std::string submit(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  const CommandResult r = run_command(argv);
  // --parsable prints "JOBID" or "JOBID;CLUSTER".
  const std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (r.exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw RuntimeError(
        fmt::format("sbatch failed (exit {}): {}", r.exit_code, message(r, "sbatch")));
  return id;
}

std::vector<TaskStatus> array_tasks(const std::string& job_id) {
  const CommandResult r = run_command({"scontrol", "-o", "show", "job", job_id});
  if (r.exit_code != 0) {
    if (r.err.find("Invalid job id") != std::string::npos) return {};
    throw RuntimeError(fmt::format("scontrol show job {} failed (exit {}): {}", job_id, r.exit_code,
                                   message(r, "scontrol")));
  }
  return parse_job_records(r.out);
}

void cancel(const std::string& job_id) {
  const CommandResult r = run_command({"scancel", job_id});
  if (r.exit_code != 0)
    throw RuntimeError(
        fmt::format("scancel {} failed (exit {}): {}", job_id, r.exit_code, message(r, "scancel")));
}

}  // namespace slurm
}  // namespace aidrive
