// Runs a built diagram: the continuous states integrated by the chosen solver
// (engine/solvers/) up to every discrete sample hit on an exact integer time
// base and every event, discrete updates, logging and time pacing.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "engine/diagram.hpp"

namespace aidrive {

struct SimOptions {
  double duration = 10.0;
  /// A name from the solver registry (engine/solvers/solver.hpp: solvers(),
  /// find_solver()); the Simulator throws InputError for an unknown one.
  std::string solver = "cvode-bdf";
  /// Why `solver`: "time.solver" when the diagram names it, else the default
  /// rule's reason (engine/solvers/solver.hpp: default_solver; the loader
  /// applies it). Empty for options built in C++.
  std::string solver_why;
  double step = 1e-3;  ///< fixed-step solvers: the step (shortened to land on hits)
  double rtol = 1e-6, atol = 1e-8;
  bool wall_clock = false;  ///< pace simulated time to real time
  double max_step = 0.0;    ///< error-controlled solvers: max step (0 = solver default)
  /// How the implicit solvers get df/dx: assembled from the blocks' Jacobians
  /// (engine/diagram_jacobian.hpp; finite differences per block without one),
  /// or, with true, difference quotients of the whole diagram (time.jacobian).
  bool difference_jacobian = false;
  /// Wall clock: how long (s) before its wall time a hit may be released by a
  /// block's HitTrigger notify. 0: one gap, i.e. not before the wall time of the
  /// previous grid instant (docs/engine.md, "Event-triggered hits").
  double trigger_lead = 0.0;
  /// Divergence guard: a run stops (DivergenceError, exit 1) when any output or
  /// state element of a block leaves [-bound, bound] or is NaN/Inf; a block's
  /// own BlockSlot::bound, when set, replaces it for that block.
  double bound = default_bound;
  /// 1e9: the thesis' physical signals are O(10) (speeds, PWM, beliefs) and
  /// its free energy peaks at O(1e3-1e4), but the generalized outputs of a
  /// sampled noisy encoder (derivative estimates up to order 3, which scale as
  /// noise / h^3) reach 1e6-1e7 at 200 Hz. 1e9 leaves two orders of magnitude
  /// above the largest value of any shipped study and stops a diverging loop
  /// ~300 orders of magnitude before doubles overflow to Inf.
  static constexpr double default_bound = 1e9;
};

/// What a logged column holds, from its port's PortInfo: "plant.truth[2]",
/// "yaw rate", "rad/s" and the port's doc ("" where nothing was declared).
struct LogColumn {
  std::string name, label, unit, doc;
};

/// Receives logged rows. Names are fixed before the first row.
class LogSink {
 public:
  virtual ~LogSink() = default;
  /// Called once before header(), with one entry per column (t excluded); a sink
  /// that passes rows on to another must pass this on too. Default: ignored.
  virtual void describe(const std::vector<LogColumn>& columns) { (void)columns; }
  virtual void header(const std::vector<std::string>& columns) = 0;
  virtual void row(double t, const std::vector<double>& values) = 0;
  virtual void flush() = 0;
};

struct LogSpec {
  double rate = 100.0;               ///< Hz
  std::vector<std::string> signals;  ///< "b.port" or "b.port[i]"; empty = every output
};

struct RunStats {
  double t_end = 0.0;        ///< simulated time reached
  bool completed = false;    ///< reached the duration
  bool interrupted = false;  ///< stopped by request (signal)
  long sample_hits = 0, solver_restarts = 0, rhs_evals = 0;
  /// The solver's counters (zero under Euler). CVODE's, summed over every restart:
  /// steps taken, Jacobians formed (each costs one RHS per state, counted in
  /// rhs_evals), linear-solver setups (LU factorisations of I - gamma J),
  /// error-test failures and nonlinear-solver convergence failures.
  /// Under rosenbrock2: its steps, Jacobians and LU factorisations of I - gamma h J.
  long solver_steps = 0, jacobians = 0, linear_setups = 0;
  long error_test_fails = 0, convergence_fails = 0;
  /// CVODE: how many of linear_setups were factored block by block, the
  /// diagram's states split into groups that do not feed back (see docs/engine.md).
  long blocked_setups = 0;
  bool wall_clock = false;           ///< the run was paced to the wall clock
  long overruns = 0;                 ///< wall clock: hits processed late
  long triggered_hits = 0;           ///< wall clock: hits released early by a HitTrigger
  double max_lateness = 0.0;         ///< wall clock: s
  std::vector<std::string> reports;  ///< block reports
};

class Simulator {
 public:
  Simulator(Diagram& diagram, SimOptions options);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Log `spec` into `sink` (optional). Throws InputError for unknown signals.
  void set_log(LogSink* sink, const LogSpec& spec);
  /// Request a stop from another thread or a signal handler.
  void set_stop_flag(const std::atomic<bool>* flag) { stop_ = flag; }
  /// Runs to the duration. Throws RuntimeError on divergence or solver failure
  /// after flushing the log and calling every block's finish(false).
  RunStats run();
  /// The counters so far: after run() returned or threw (a failed run's record).
  const RunStats& stats() const;

  /// df/dx of the continuous states where the last run() stopped (the discrete
  /// outputs held): assembled from the blocks' Jacobians as the solvers get it,
  /// or with `difference`, central differences of the whole diagram's RHS (a
  /// check of the first). Empty without continuous state.
  Eigen::MatrixXd jacobian(bool difference = false);

  /// Current value of an output (after run(): its last value).
  const Vector& output(const std::string& ref) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const std::atomic<bool>* stop_ = nullptr;
};

}  // namespace aidrive
