// The cvode-bdf and cvode-adams solvers: SUNDIALS CVODE (variable order and
// step, error control with time.rtol / time.atol) with the engine's Eigen
// dense, block-triangular linear solver and the diagram's Jacobian
// (sundials_common.hpp), reused across a restart. A multistep method: every reset() is a CVodeReInit.
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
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

class Cvode final : public Solver {
 public:
  Cvode(int lmm, const char* name) : lmm_(lmm), name_(name) {}

  ~Cvode() override {
    if (cvode_) CVodeFree(&cvode_);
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
    cvode_ = CVodeCreate(lmm_, sun_);
    if (!cvode_ || !nv_) throw RuntimeError("could not create the CVODE solver");
    CVodeSetErrHandlerFn(cvode_, &sundials::Messages::handler, &messages_);
    check(CVodeInit(cvode_, &Cvode::cvode_rhs, 0.0, nv_), 0.0);
    check(CVodeSStolerances(cvode_, opt.rtol, opt.atol), 0.0);
    CVodeSetUserData(cvode_, this);
    CVodeSetMaxNumSteps(cvode_, 100000);
    if (opt.max_step > 0) CVodeSetMaxStep(cvode_, opt.max_step);
    jac_ = SUNDenseMatrix(n_, n_, sun_);
    use_fast_dense_ops(jac_);
    jac_form_.init(f, n_, stats);
    ls_ = eigen_dense_linear_solver(sun_, n_, f.jacobian_structure());
    if (!ls_) throw RuntimeError("could not create the linear solver");
    check(CVodeSetLinearSolver(cvode_, ls_, jac_), 0.0);
    check(CVodeSetJacFn(cvode_, &Cvode::cvode_jacobian), 0.0);
  }

  void reset(double t0) override {
    collect_counters();  // CVodeReInit zeroes them
    check(CVodeReInit(cvode_, t0, nv_), t0);
    jac_form_.restarted();
    ++stats_->solver_restarts;
  }

  void integrate(double t0, double t1, double) override {
    check(CVodeSetStopTime(cvode_, t1), t0);
    double tret = t0;
    while (tret < t1) {
      f_->clear_failure();
      int flag = CVode(cvode_, t1, nv_, &tret, CV_NORMAL);
      check(flag, tret);
      if (flag == CV_TSTOP_RETURN) break;
    }
  }

  void collect_counters() override {
    if (!cvode_) return;
    long steps = 0, setups = 0, etf = 0, ncf = 0;
    CVodeGetNumSteps(cvode_, &steps);
    CVodeGetNumLinSolvSetups(cvode_, &setups);
    CVodeGetNumErrTestFails(cvode_, &etf);
    CVodeGetNumNonlinSolvConvFails(cvode_, &ncf);
    stats_->solver_steps += steps;
    stats_->blocked_setups = blocked_factorisations(ls_);  // the solver's own count, never reset
    stats_->linear_setups += setups;
    stats_->error_test_fails += etf;
    stats_->convergence_fails += ncf;
  }

 private:
  static int cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Cvode*>(user);
    try {
      return self->f_->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    } catch (...) {
      self->rhs_error_ = std::current_exception();
      return -1;
    }
  }

  static int cvode_jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user,
                            N_Vector tmp1, N_Vector, N_Vector) {
    auto* self = static_cast<Cvode*>(user);
    try {
      long steps = 0;
      double h = 0;
      CVodeGetNumSteps(self->cvode_, &steps);
      CVodeGetCurrentStep(self->cvode_, &h);
      CVodeGetErrWeights(self->cvode_, self->ewt_);
      return self->jac_form_.form(t, y, fy, J, tmp1, steps == 0, self->ewt_, h);
    } catch (...) {
      self->rhs_error_ = std::current_exception();
      return -1;
    }
  }

  void check(int flag, double t) {
    if (flag >= 0) return;
    if (rhs_error_) std::rethrow_exception(rhs_error_);
    std::string culprit = f_->failure();
    if (culprit.empty() && cvode_ && CVodeGetEstLocalErrors(cvode_, ele_) == CV_SUCCESS &&
        CVodeGetErrWeights(cvode_, ewt_) == CV_SUCCESS)
      culprit = sundials::largest_local_error(*f_, ele_, ewt_);
    sundials::fail(name_, t, flag, messages_.last, culprit);
  }

  const int lmm_;
  const char* const name_;
  OdeSystem* f_ = nullptr;
  RunStats* stats_ = nullptr;
  int n_ = 0;
  SUNContext sun_ = nullptr;
  N_Vector nv_ = nullptr, ele_ = nullptr, ewt_ = nullptr;
  SUNMatrix jac_ = nullptr;
  sundials::Jacobian jac_form_;
  SUNLinearSolver ls_ = nullptr;
  void* cvode_ = nullptr;
  std::exception_ptr rhs_error_;
  sundials::Messages messages_;
};

}  // namespace

const SolverInfo& cvode_bdf_solver() {
  static const SolverInfo info{
      "cvode-bdf",
      "SUNDIALS CVODE, BDF (variable order 1-5), error control with time.rtol / time.atol; the "
      "default where no discrete output drives continuous states",
      false,
      []() -> std::unique_ptr<Solver> { return std::make_unique<Cvode>(CV_BDF, "cvode-bdf"); }};
  return info;
}

const SolverInfo& cvode_adams_solver() {
  static const SolverInfo info{
      "cvode-adams",
      "SUNDIALS CVODE, Adams-Moulton (variable order 1-12), error control with time.rtol / "
      "time.atol (non-stiff diagrams)",
      false,
      []() -> std::unique_ptr<Solver> { return std::make_unique<Cvode>(CV_ADAMS, "cvode-adams"); }};
  return info;
}

}  // namespace aidrive
