// The solver interface: how the simulator integrates the diagram's continuous
// states between two major steps (sample hits, events), modelled on Drake's
// IntegratorBase/DoStep. The simulator owns the state vector, the schedule, the
// hits, events, logging and pacing; a solver owns its method, its work space
// and its Jacobian. One solver per file under engine/solvers/, each listed once
// in engine/solvers/registry.cpp (docs/engine.md, "Solvers").
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "engine/eigen_linear_solver.hpp"

namespace aidrive {

struct SimOptions;
struct RunStats;

/// What a solver integrates: x' = f(t, x), the derivatives of every block
/// with continuous state, the discrete outputs held.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  /// dx = f(t, x); counts one RHS evaluation. 0: done; nonzero: a derivative
  /// was not finite (recoverable: retry with a smaller step; failure() says
  /// which block). A failing block throws RuntimeError.
  virtual int rhs(double t, const double* x, double* dx) = 0;
  /// The message of the last nonzero rhs() ("" after clear_failure()).
  virtual const std::string& failure() const = 0;
  virtual void clear_failure() = 0;
  /// The block structure of df/dx: groups of states whose derivatives depend
  /// only on their own group and earlier ones (for a blocked LU).
  virtual BlockTriangular jacobian_structure() const = 0;
  /// J = df/dx at (t, x), column-major, size() square: the diagram's Jacobian
  /// assembled from the blocks' (engine/diagram_jacobian.hpp). 0: done;
  /// nonzero: not finite (recoverable, like rhs()). Not counted as RHS evaluations.
  virtual int jacobian(double t, const double* x, double* J) = 0;
  /// The solver should difference the whole RHS instead (time.jacobian: difference).
  virtual bool difference_jacobian() const = 0;
  /// Which block state i belongs to: "block 'p' (type), state 3".
  virtual std::string describe_state(int i) const = 0;
};

class Solver {
 public:
  virtual ~Solver() = default;
  /// Once, before the first interval: `x` holds the initial state at t = 0;
  /// the solver integrates it in place (it stays the simulator's vector).
  /// Sizes every buffer: integrate() and reset() allocate nothing. Counters
  /// (steps, Jacobians, LU factorisations, restarts) go into `stats`.
  virtual void init(OdeSystem& f, Eigen::VectorXd& x, const SimOptions& opt, RunStats& stats) = 0;
  /// Something jumped at t (a discrete output reaching the ODE, an event): a
  /// solver with history forgets it before the next integrate().
  virtual void reset(double t) = 0;
  /// The state was replaced by one of another trajectory (Simulator::restore,
  /// set_state_vector): forget everything the method carries from the old one,
  /// so that the same state always integrates alike whatever ran before (the
  /// stability analysis' finite differences rest on it). Default: reset(t).
  virtual void restart(double t) { reset(t); }
  /// Integrates x from t0 to t1 (`span` is t1 - t0, exact where the caller
  /// knows it from ticks). No discontinuity lies inside (t0, t1). Throws
  /// RuntimeError when the method fails.
  virtual void integrate(double t0, double t1, double span) = 0;
  /// Adds the counters the method keeps itself into the stats (after a run,
  /// or before a reset that zeroes them).
  virtual void collect_counters() {}
};

/// A solver's entry in the registry (engine/solvers/registry.cpp).
struct SolverInfo {
  const char* name;     ///< time.solver
  const char* summary;  ///< one line for --help and docs
  /// Steps of time.step (shortened to land on hits) rather than error control
  /// with time.rtol / time.atol.
  bool fixed_step;
  std::unique_ptr<Solver> (*make)();
};

/// Every registered solver, cvode-bdf (the default rule's answer without resets) first.
const std::vector<const SolverInfo*>& solvers();
/// The solver called `name`, or an old alias of it (then `note`, if given,
/// says what to write instead). Throws InputError listing the names.
const SolverInfo& find_solver(const std::string& name, std::string* note = nullptr);
/// "cvode-bdf, cvode-adams, rosenbrock2 or euler"
std::string solver_names();

class Diagram;
/// The solver a diagram runs with when its time section names none, and why
/// (the default rule, docs/engine.md "The default solver"): one of the
/// error-controlled solvers, chosen by whether a discrete output drives a
/// continuous state (a hit then changes the ODE's input: a reset).
struct SolverChoice {
  const SolverInfo* solver;
  std::string why;
};
SolverChoice default_solver(const Diagram& d);
/// Does a discrete block's output reach, through continuous blocks only, a
/// block with continuous state?
bool discrete_output_drives_continuous_state(const Diagram& d);

}  // namespace aidrive
