// The SLURM commands a study needs (sbatch, scontrol, scancel), run as child
// processes with their arguments as vectors: no shell sees a path or an
// override, so nothing in them can be taken for a command (docs/cluster.md).
#pragma once

#include <string>
#include <vector>

namespace aidrive {

struct CommandResult {
  int exit_code = 0;     ///< the program's exit status; 127 when it cannot start, 128+N on signal N
  std::string out, err;  ///< what it wrote to stdout and stderr
};

/// Runs argv[0] (looked up in PATH) with argv[1..] as its arguments and waits
/// for it; its stdin is /dev/null.
CommandResult run_command(const std::vector<std::string>& argv);

namespace slurm {

/// How a study counts an array task.
enum class TaskState { pending, running, done, failed };

struct TaskStatus {
  int index = 0;  ///< the array task index (SLURM_ARRAY_TASK_ID)
  TaskState state = TaskState::pending;
  std::string job_state;  ///< SLURM's word: PENDING, RUNNING, COMPLETED, FAILED, CANCELLED, ...
  int exit_code = 0;      ///< the batch script's exit code; 128+N when killed by signal N
};

/// What a job state counts as: COMPLETED is done, PENDING (and held, requeued) is
/// pending, every other state that has ended (FAILED, CANCELLED, TIMEOUT,
/// OUT_OF_MEMORY, NODE_FAIL, PREEMPTED, BOOT_FAIL, DEADLINE) failed, the rest runs.
TaskState classify(const std::string& job_state);

/// The tasks in `scontrol -o show job` output (one record a line); a record of
/// pending tasks (ArrayTaskId=4-19%2, 3,5,7-9) stands for each of them.
std::vector<TaskStatus> parse_job_records(const std::string& text);

/// `sbatch --parsable ARGS`: returns the job id; throws RuntimeError with sbatch's
/// message when it fails.
std::string submit(const std::vector<std::string>& args);

/// The array's tasks as the controller knows them. Empty when it no longer knows
/// the job (it forgets ended jobs after MinJobAge, 300 s by default); throws
/// RuntimeError when scontrol fails otherwise.
std::vector<TaskStatus> array_tasks(const std::string& job_id);

/// `scancel JOB`: every task of the array, pending or running.
void cancel(const std::string& job_id);

}  // namespace slurm
}  // namespace aidrive
