// Runs a built diagram: the continuous states integrated by the chosen solver
// (engine/solvers/) up to every discrete sample hit on an exact integer time
// base and every event, discrete updates, logging and time pacing.
#pragma once

#include <atomic>
#include <cstdint>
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

/// The full state of a run at a sample instant t (tick `tick` of the exact time
/// base), before the hit at t is processed: continuous states, every block's
/// discrete state, and the outputs discrete blocks hold from their last hit
/// (and what the solver last saw of them). Restoring it and continuing gives
/// the trajectory of the run that was not stopped (exactly under fixed-step
/// solvers; under CVODE and ARKODE to their tolerance, as the restore restarts
/// the solver). A block's private state (a noise generator) is not in it.
struct Snapshot {
  std::int64_t tick = 0;
  double t = 0.0;
  Vector xc;
  std::vector<Vector> xd;                 ///< per slot
  std::vector<std::vector<Vector>> held;  ///< per slot: its held outputs (discrete blocks)
  std::vector<std::vector<Vector>> seen;  ///< per slot: the held outputs the solver last saw
};

/// One element of the flat state vector of Simulator::state_vector().
struct StateElement {
  enum class Kind { continuous, discrete, held };
  Kind kind = Kind::continuous;
  int slot = -1;
  int port = -1;   ///< held outputs: the output port
  int index = 0;   ///< within the block's xc, xd or the port
  std::string name;  ///< "top.mu_x[5]", "plant/chassis.omega", "gen_enc.out[3] (held)"
  bool integer = false;  ///< a count, flag or index (Block::discrete_state_is_integer)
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

  // ---- Stepping, for analyses (engine/stability uses it). No log, no wall clock.
  /// Initial state and every block's start(); the run then stands before the hit at t = 0.
  void begin();
  /// Continues to the sample instant `duration` after the current one (rounded down
  /// to the time base; at least one tick), stopping before that instant's hit.
  /// Throws DivergenceError / RuntimeError as run() does.
  void advance(double duration);
  /// As advance, by a whole number of ticks of the time base.
  void advance_ticks(std::int64_t ticks);
  /// Every block's finish(normal); begin() may then start again.
  void end(bool normal = true);
  /// The current instant (s) and its tick.
  double time() const;
  std::int64_t tick() const;
  Snapshot snapshot() const;
  void restore(const Snapshot& s);
  /// From now on, every source (a block without inputs and without state: a step,
  /// a sine, a clock, a constant) holds the outputs it has at the current instant,
  /// and its events are ignored.
  void freeze_sources();
  /// Names of the blocks freeze_sources() froze.
  std::vector<std::string> frozen_sources() const;
  /// The least common period of all discrete blocks' sample times (s; 0 without
  /// any), and the same in ticks of the time base.
  double hyperperiod() const;
  std::int64_t hyperperiod_ticks() const;
  /// Ticks from the current instant to the next hit of any discrete block (0: none).
  std::int64_t ticks_to_next_hit() const;
  /// The state as one vector at the current instant: every continuous state, every
  /// discrete state, and the held outputs of discrete blocks that do not hit at this
  /// instant (those that hit recompute theirs before anything reads them).
  std::vector<StateElement> state_layout() const;
  Vector state_vector() const;
  /// Writes a vector laid out as state_layout() into the state (restarts the solver).
  void set_state_vector(const Vector& x);
  /// The name of continuous state i ("plant/drivetrain.motor_speed[0]").
  std::string continuous_state_name(int i) const;
  /// The derivatives of the continuous state `x` at the current instant, with the
  /// discrete blocks' outputs held (the right-hand side the solver integrates).
  void continuous_derivatives(const Vector& x, Vector& dx);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const std::atomic<bool>* stop_ = nullptr;
};

}  // namespace aidrive
