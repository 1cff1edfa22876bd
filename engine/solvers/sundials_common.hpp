// What the SUNDIALS solvers (cvode.cpp, arkode.cpp) share: the Jacobian they
// hand to their Newton iteration, the error handler's message and the culprit
// named when they fail.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_matrix.h>

#include <Eigen/Dense>
#include <string>

namespace aidrive {

class OdeSystem;
struct RunStats;

namespace sundials {

/// The last message of SUNDIALS' error handler (set this as its user data).
struct Messages {
  std::string last;
  static void handler(int, const char* module, const char* function, char* msg, void* user);
};

/// df/dx for Newton: the diagram's assembled Jacobian (OdeSystem::jacobian),
/// or with time.jacobian: difference a dense difference quotient of the whole
/// RHS (as SUNDIALS' own cvLsDenseDQJac / arkLsDenseDQJac, but with
/// preallocated work space: theirs allocate a vector on every call). Right
/// after a restart a solver always asks for a new one; a discrete input that
/// jumped barely changes df/dx, so the last one is handed back (at most
/// `restarts` times in a row, and never twice in one interval: if Newton then
/// fails, the solver asks again and gets a fresh one).
class Jacobian {
 public:
  void init(OdeSystem& f, int n, RunStats& stats);
  /// A restart (CVodeReInit, ARKStepReset) happened.
  void restarted() { given_ = false; }
  /// Fills J at (t, y) with fy = f(t, y). `at_restart`: no step since the last
  /// restart; `ewt` (error weights) and `h` (current step) scale the
  /// difference increments. Returns the RHS's flag (0: done).
  int form(double t, N_Vector y, N_Vector fy, SUNMatrix J, N_Vector tmp, bool at_restart,
           N_Vector ewt, double h);

 private:
  int difference(double t, N_Vector y, N_Vector fy, SUNMatrix J, N_Vector tmp, N_Vector ewt,
                 double h);
  static constexpr int restarts = 4;  // ~50 steps: CVODE's own Jacobian reuse limit

  OdeSystem* f_ = nullptr;
  RunStats* stats_ = nullptr;
  int n_ = 0;
  Eigen::MatrixXd copy_;               // the last Jacobian formed
  bool saved_ = false, given_ = false;  // given_: one handed out since the restart
  int restarts_since_ = 0;
};

/// "largest local error in block 'p' (type), state 3": the state with the
/// largest weighted local error estimate names the block.
std::string largest_local_error(const OdeSystem& f, N_Vector local_errors, N_Vector weights);

/// Throws the RuntimeError of a failed solver: "solver NAME failed at t = ...".
[[noreturn]] void fail(const char* solver, double t, int flag, const std::string& message,
                       const std::string& culprit);

}  // namespace sundials
}  // namespace aidrive
