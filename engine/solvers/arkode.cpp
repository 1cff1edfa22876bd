// The arkode solver: SUNDIALS ARKODE's ARKStep with the L-stable, stiffly
// accurate ESDIRK table ESDIRK3(2)4L[2]SA (Kennedy and Carpenter 2016: four
// stages, order 3 with an embedded order-2 error estimate), the whole RHS
// implicit, Newton with the engine's Eigen dense, block-triangular linear
// solver and the diagram's Jacobian (sundials_common.hpp), error control with time.rtol /
// time.atol. A one-step method: a reset (ARKStepReset at a hit whose held
// output changed) loses no history, and it restarts with the step it had.
#include <arkode/arkode_arkstep.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <exception>
#include <limits>

#include "engine/eigen_linear_solver.hpp"
#include "engine/errors.hpp"
#include "engine/simulator.hpp"
#include "engine/solvers/solver.hpp"
#include "engine/solvers/sundials_common.hpp"

namespace aidrive {
namespace {

class Arkode final : public Solver {
 public:
  ~Arkode() override {
    if (ark_) ARKStepFree(&ark_);
    if (ls_) SUNLinSolFree(ls_);
    if (jac_) SUNMatDestroy(jac_);
    if (nv_) N_VDestroy(nv_);
    if (ele_) N_VDestroy(ele_);
    if (ewt_) N_VDestroy(ewt_);
    if (sun_) SUNContext_Free(&sun_);
  }

  void init(OdeSystem& f, Eigen::VectorXd& x, const SimOptions& opt, RunStats& stats) override {
    f_ = &f;
    stats_ = &stats;
    n_ = static_cast<int>(x.size());
    if (SUNContext_Create(nullptr, &sun_) != 0) throw RuntimeError("SUNContext_Create failed");
    nv_ = N_VMake_Serial(n_, x.data(), sun_);
    ele_ = N_VNew_Serial(n_, sun_);
    ewt_ = N_VNew_Serial(n_, sun_);
    ark_ = ARKStepCreate(nullptr, &Arkode::ark_rhs, 0.0, nv_, sun_);
    if (!ark_ || !nv_) throw RuntimeError("could not create the ARKODE solver");
    ARKStepSetErrHandlerFn(ark_, &sundials::Messages::handler, &messages_);
    ARKStepSetUserData(ark_, this);
    check(ARKStepSetTableNum(ark_, ARKODE_ESDIRK324L2SA_4_2_3, ARKODE_ERK_NONE), 0.0);
    check(ARKStepSStolerances(ark_, opt.rtol, opt.atol), 0.0);
    ARKStepSetMaxNumSteps(ark_, 100000);
    if (opt.max_step > 0) ARKStepSetMaxStep(ark_, opt.max_step);
    jac_ = SUNDenseMatrix(n_, n_, sun_);
    use_fast_dense_ops(jac_);
    jac_form_.init(f, n_, stats);
    ls_ = eigen_dense_linear_solver(sun_, n_, f.jacobian_structure());
    if (!ls_) throw RuntimeError("could not create the linear solver");
    check(ARKStepSetLinearSolver(ark_, ls_, jac_), 0.0);
    check(ARKStepSetJacFn(ark_, &Arkode::ark_jacobian), 0.0);
  }

  void reset(double t0) override {
    // Carry the step over the discontinuity: nothing else survives a reset.
    double h = 0;
    if (ARKStepGetCurrentStep(ark_, &h) == ARK_SUCCESS && h > 0) ARKStepSetInitStep(ark_, h);
    check(ARKStepReset(ark_, t0, nv_), t0);
    ARKStepGetNumSteps(ark_, &steps_at_reset_);
    jac_form_.restarted();
    ++stats_->solver_restarts;
  }

  void integrate(double t0, double t1, double) override {
    check(ARKStepSetStopTime(ark_, t1), t0);
    double tret = t0;
    while (tret < t1) {
      f_->clear_failure();
      const int flag = ARKStepEvolve(ark_, t1, nv_, &tret, ARK_NORMAL);
      check(flag, tret);
      if (flag == ARK_TSTOP_RETURN) break;
    }
  }

  void collect_counters() override {
    if (!ark_) return;
    long steps = 0, setups = 0, etf = 0, ncf = 0;
    ARKStepGetNumSteps(ark_, &steps);
    ARKStepGetNumLinSolvSetups(ark_, &setups);
    ARKStepGetNumErrTestFails(ark_, &etf);
    ARKStepGetNumNonlinSolvConvFails(ark_, &ncf);
    // ARKStepReset keeps ARKODE's counters: they are totals, not increments.
    stats_->solver_steps = steps;
    stats_->blocked_setups = blocked_factorisations(ls_);
    stats_->linear_setups = setups;
    stats_->error_test_fails = etf;
    stats_->convergence_fails = ncf;
  }

 private:
  static int ark_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Arkode*>(user);
    try {
      return self->f_->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    } catch (...) {
      self->rhs_error_ = std::current_exception();
      return -1;
    }
  }

  static int ark_jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user,
                          N_Vector tmp1, N_Vector, N_Vector) {
    auto* self = static_cast<Arkode*>(user);
    try {
      long steps = 0;
      double h = 0;
      ARKStepGetNumSteps(self->ark_, &steps);
      ARKStepGetCurrentStep(self->ark_, &h);
      ARKStepGetErrWeights(self->ark_, self->ewt_);
      return self->jac_form_.form(t, y, fy, J, tmp1, steps == self->steps_at_reset_, self->ewt_,
                                  h);
    } catch (...) {
      self->rhs_error_ = std::current_exception();
      return -1;
    }
  }

  void check(int flag, double t) {
    if (flag >= 0) return;
    if (rhs_error_) std::rethrow_exception(rhs_error_);
    std::string culprit = f_->failure();
    if (culprit.empty() && ark_ && ARKStepGetEstLocalErrors(ark_, ele_) == ARK_SUCCESS &&
        ARKStepGetErrWeights(ark_, ewt_) == ARK_SUCCESS)
      culprit = sundials::largest_local_error(*f_, ele_, ewt_);
    sundials::fail("arkode", t, flag, messages_.last, culprit);
  }

  OdeSystem* f_ = nullptr;
  RunStats* stats_ = nullptr;
  int n_ = 0;
  SUNContext sun_ = nullptr;
  N_Vector nv_ = nullptr, ele_ = nullptr, ewt_ = nullptr;
  SUNMatrix jac_ = nullptr;
  sundials::Jacobian jac_form_;
  long steps_at_reset_ = 0;
  SUNLinearSolver ls_ = nullptr;
  void* ark_ = nullptr;
  std::exception_ptr rhs_error_;
  sundials::Messages messages_;
};

}  // namespace

const SolverInfo& arkode_solver() {
  static const SolverInfo info{
      "arkode",
      "SUNDIALS ARKODE ARKStep, L-stable ESDIRK3(2), error control with time.rtol / time.atol; "
      "one-step: no history lost at a hit",
      false, []() -> std::unique_ptr<Solver> { return std::make_unique<Arkode>(); }};
  return info;
}

}  // namespace aidrive
