// The rosenbrock3 solver: ROS34PW2, the four-stage Rosenbrock-W method of
// order 3 with an embedded method of order 2 of J. Rang and L. Angermann, "New
// Rosenbrock W-methods of order 3 for partial differential algebraic equations
// of index 1", BIT Numer. Math. 45 (2005) 761-787 (the coefficients of
// ROS34PW2). In the paper's form, with W = I - gamma h T:
//
//   W k_i = h f(t + alpha_i h, y + sum_j<i alpha_ij k_j) + h T sum_j<i gamma_ij k_j
//           + gamma_i h^2 f_t,          y1 = y + sum b_i k_i,   y^ = y + sum b^_i k_i
//
// order 3 for ANY matrix T (a W-method: the Jacobian may be old), L-stable and
// stiffly accurate with the exact one (R(-inf) = 0; y1 is the last stage's
// argument). Implemented in the equivalent form of Hairer and Wanner, "Solving
// ODEs II", 2nd ed., Section IV.7, eq. (7.4') with u_i = sum_j<=i gamma_ij k_j,
// which needs no product with T:
//
//   W u_i = gamma h (f(t + alpha_i h, y + sum a_ij u_j) + sum c_ij u_j / h + gamma_i h f_t)
//   y1 = y + sum m_i u_i,  error estimate y1 - y^ = sum (m_i - m^_i) u_i
//   a = alpha G^-1, c = diag(1/gamma) - G^-1, m = b G^-1, m^ = b^ G^-1  (G = (gamma_ij))
//
// Error control: the WRMS norm of the estimate with weights 1 / (rtol |y| + atol)
// (as CVODE's; |y| the larger of the step's ends), a step accepted where it is
// <= 1, the next h = h * 0.9 err^(-1/3) within [0.2, 5] (the estimate is O(h^3)).
// A W-method keeps its order with W = I - gamma h_f T factored for another step
// h_f: it is I - gamma h T' with T' = (h_f / h) T, so one LU serves the steps
// from h_f / 1.2 to 1.5 h_f (and the same T) while h changes.
// The LU goes through the engine's Eigen block-triangular solver. T is the
// diagram's Jacobian, formed at the first step and after a rejected step only:
// kept across accepted steps and hits (one-step: a reset loses nothing; it
// starts with the smaller of the steps that suited the starts of the last two
// intervals, as a jump at a hit starts a fast transient like those did, and two
// rates of hits, one a multiple of the other, alternate large and small jumps).
// An interval between stops is cut into equal steps, the last one landing on
// the stop time exactly. Stages stay within the interval, so the modes held
// from its major step hold through them.
// Allocation-free per step.
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "engine/eigen_linear_solver.hpp"
#include "engine/errors.hpp"
#include "engine/simulator.hpp"
#include "engine/solvers/solver.hpp"

namespace aidrive {
namespace {

constexpr int stages = 4;
using Square = std::array<std::array<double, stages>, stages>;
using Row = std::array<double, stages>;

// ROS34PW2 (Rang and Angermann 2005): gamma, alpha_ij, gamma_ij (i > j), b, b^. Checked
// when written: the order conditions to order 3 (and 2 for b^) to 1e-16, order 3 with
// an exact, a zero and a random T, b = last row of alpha + gamma (stiffly accurate), R(-inf) = 0.
constexpr double gamma_ = 4.3586652150845900e-01;
constexpr Square alpha_ij = {{{0, 0, 0, 0},
                              {8.7173304301691801e-01, 0, 0, 0},
                              {8.4457060015369423e-01, -1.1299064236484185e-01, 0, 0},
                              {0, 0, 1, 0}}};
constexpr Square gamma_ij = {
    {{0, 0, 0, 0},
     {-8.7173304301691801e-01, 0, 0, 0},
     {-9.0338057013044082e-01, 5.4180672388095326e-02, 0, 0},
     {2.4212380706095346e-01, -1.2232505839045147e+00, 5.4526025533510214e-01, 0}}};
constexpr Row b = {2.4212380706095346e-01, -1.2232505839045147e+00, 1.5452602553351020e+00,
                   4.3586652150845900e-01};
constexpr Row b_hat = {3.7810903145819369e-01, -9.6042292212423178e-02, 5.0e-01,
                       2.1793326075422950e-01};

// The coefficients of eq. (7.4'), derived from the table once.
struct Coefficients {
  Square a{}, c{};
  Row alpha{}, gamma{}, m{}, e{};  // alpha_i, gamma_i = sum_j<=i gamma_ij, m, m - m^
  Coefficients() {
    Square G = gamma_ij, inv{};
    for (int i = 0; i < stages; ++i) G[i][i] = gamma_;
    for (int i = 0; i < stages; ++i) {  // G^-1, lower triangular: forward substitution
      inv[i][i] = 1.0 / gamma_;
      for (int j = 0; j < i; ++j) {
        double s = 0;
        for (int k = j; k < i; ++k) s += G[i][k] * inv[k][j];
        inv[i][j] = -s / gamma_;
      }
    }
    for (int i = 0; i < stages; ++i) {
      for (int j = 0; j < stages; ++j) {
        alpha[i] += alpha_ij[i][j];
        gamma[i] += G[i][j];
        m[j] += b[i] * inv[i][j];
        e[j] += (b[i] - b_hat[i]) * inv[i][j];
        for (int k = 0; k < stages; ++k) a[i][j] += alpha_ij[i][k] * inv[k][j];
        c[i][j] = (i == j ? 1.0 / gamma_ : 0.0) - inv[i][j];
      }
    }
  }
};

class Rosenbrock3 final : public Solver {
 public:
  ~Rosenbrock3() override {
    if (ls_) SUNLinSolFree(ls_);
    if (W_) SUNMatDestroy(W_);
    for (N_Vector v : u_nv_)
      if (v) N_VDestroy(v);
    if (r_nv_) N_VDestroy(r_nv_);
    if (sun_) SUNContext_Free(&sun_);
  }

  void init(OdeSystem& f, Eigen::VectorXd& x, const SimOptions& opt, RunStats& stats) override {
    f_ = &f;
    y_ = &x;
    stats_ = &stats;
    opt_ = &opt;
    const Eigen::Index n = x.size();
    J_ = Eigen::MatrixXd::Zero(n, n);
    U_ = Eigen::MatrixXd::Zero(n, stages);
    for (Eigen::VectorXd* v : {&f_t_, &f0_, &f1_, &Y_, &r_, &y1_, &err_})
      *v = Eigen::VectorXd::Zero(n);
    if (SUNContext_Create(nullptr, &sun_) != 0) throw RuntimeError("SUNContext_Create failed");
    W_ = SUNDenseMatrix(n, n, sun_);
    r_nv_ = N_VMake_Serial(n, r_.data(), sun_);
    for (int i = 0; i < stages; ++i) u_nv_[i] = N_VMake_Serial(n, U_.col(i).data(), sun_);
    ls_ = eigen_dense_linear_solver(sun_, n, f.jacobian_structure());
    if (!W_ || !r_nv_ || !ls_) throw RuntimeError("could not create the rosenbrock3 solver");
  }

  // One-step: nothing to forget, T stays. A jump starts a transient like the
  // last ones did: start with the smaller of the steps that suited the starts of
  // the last two intervals. Not the last one alone: where hits of two rates
  // alternate (a 500 Hz controller beside a 1 kHz PID changing the PWM), a small
  // jump's step is too long for the large jump after it (then one rejected step
  // and one Jacobian at every other hit: 581 of 999 such hits in 2 s on the
  // non-hierarchical diagram).
  void reset(double) override {
    ++stats_->solver_restarts;
    const double start = h_start_[1] > 0 ? std::min(h_start_[0], h_start_[1]) : h_start_[0];
    if (start > 0) h_ = start;
    after_reset_ = true;
  }

  // Another trajectory's state: its Jacobian, LU and steps would make the
  // restored run depend on what ran before; start as at the first interval.
  void restart(double) override {
    ++stats_->solver_restarts;
    h_ = h_factored_ = h_last_ = 0.0;
    h_start_ = {0.0, 0.0};
    jacobian_ok_ = fresh_ = rejected_ = after_reset_ = false;
    failures_in_row_ = 0;
  }

  void integrate(double t0, double t1, double span) override {
    double t = t0;
    if (h_ == 0.0) h_ = initial_step(t0, span);
    for (long tries = 0; t < t1; ++tries) {
      if (tries > max_tries) fail(t, "too many steps in one interval");
      const double remaining = t == t0 ? span : t1 - t;
      // Equal steps to the stop time: the last one lands on t1 exactly.
      const double n = std::max(1.0, std::ceil(remaining / h_ - 1e-9));
      const double h = remaining / n;
      if (h < 16 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t)))
        fail(t, "the step size fell below the resolution of t");
      if (step(t, h, h < h_)) t = n == 1.0 ? t1 : t + h;
    }
  }

  void collect_counters() override { stats_->blocked_setups = blocked_factorisations(ls_); }

 private:
  // One attempted step of size h from (t, y); true if accepted (y advanced).
  // `shortened`: h is below the controller's step (cut to land on a stop time).
  bool step(double t, double h, bool shortened) {
    if (!jacobian_ok_ && !form_jacobian(t, h)) return retry_smaller(t, h);
    if (!factored_for(h) && !factor(h)) return retry_smaller(t, h);
    if (!stages_at(t, h)) return retry_smaller(t, h);
    const double err = error_norm();
    if (!(err <= 1.0)) {  // rejected (or NaN): smaller, with a fresh Jacobian
      ++stats_->error_test_fails;
      const double shrink = safety * std::pow(err, -1.0 / 3.0);
      h_ = h * (std::isfinite(shrink) ? std::clamp(shrink, min_factor, 0.9) : min_factor);
      jacobian_ok_ = fresh_;  // an old T is refreshed; one formed here is kept
      rejected_ = true;
      return false;
    }
    *y_ = y1_;
    h_last_ = h;
    ++stats_->solver_steps;
    if (after_reset_) h_start_ = {capped(h * growth(err)), h_start_[0]};
    after_reset_ = false;
    h_ = next_step(h, shortened, err);
    fresh_ = rejected_ = false;
    failures_in_row_ = 0;
    return true;
  }

  // The controller's factor after an accepted step with error norm err.
  double growth(double err) const {
    return std::clamp(safety * std::pow(std::max(err, 1e-10), -1.0 / 3.0), min_factor,
                      rejected_ ? 1.0 : max_factor);
  }

  // The step after an accepted one of size h with error norm err.
  double next_step(double h, bool shortened, double err) const {
    const double grow = growth(err);
    double next = h * grow;
    if (shortened && grow >= 1.0) next = std::max(next, h_);  // cut to land: keep the controller's
    return capped(next);
  }

  // Does the factored W = I - gamma h_f T serve a step h? It is I - gamma h T'
  // with T' = (h_f / h) T, another approximate Jacobian, which a W-method allows
  // at its full order: kept for h from h_f / 1.2 to 1.5 h_f while h changes,
  // refactored for h once h repeats (L-stable again). The bounds are where the
  // stability function of y' = lambda y with T' = (h_f / h) lambda stays small
  // in the stiff limit (computed from the table when chosen): |R(-inf)| <= 0.34
  // for h down to h_f / 1.2 (0.62 at h_f / 1.5), <= 0.29 for h up to 1.5 h_f
  // (0.79 at 1.6 h_f, 1.65 at 1.7 h_f: unstable), instead of 0 at h = h_f.
  bool factored_for(double h) const {
    if (h == h_factored_) return true;
    return h_factored_ > 0 && h != h_last_ && h <= reuse_grow * h_factored_ &&
           h * reuse_shrink >= h_factored_;
  }

  double capped(double h) const { return opt_->max_step > 0 ? std::min(h, opt_->max_step) : h; }

  // The stages of eq. (7.4') into U_, y1_ and the error estimate err_.
  bool stages_at(double t, double h) {
    const Eigen::VectorXd& y = *y_;
    for (int i = 0; i < stages; ++i) {
      Y_ = y;
      r_.setZero();
      for (int j = 0; j < i; ++j) {
        Y_.noalias() += coef.a[i][j] * U_.col(j);
        r_.noalias() += (coef.c[i][j] / h) * U_.col(j);
      }
      if (f_->rhs(t + coef.alpha[i] * h, Y_.data(), f1_.data()) != 0) return false;
      r_ += f1_ + coef.gamma[i] * h * f_t_;
      r_ *= gamma_ * h;
      if (SUNLinSolSolve(ls_, W_, u_nv_[i], r_nv_, 0.0) != 0) return false;  // W u_i = r
    }
    y1_ = y;
    err_.setZero();
    for (int i = 0; i < stages; ++i) {
      y1_.noalias() += coef.m[i] * U_.col(i);
      err_.noalias() += coef.e[i] * U_.col(i);
    }
    return y1_.allFinite();
  }

  // || err ||_WRMS with weights 1 / (rtol max(|y|, |y1|) + atol).
  double error_norm() const {
    const auto scale = opt_->rtol * y_->cwiseAbs().cwiseMax(y1_.cwiseAbs()).array() + opt_->atol;
    return std::sqrt((err_.array() / scale).square().mean());
  }

  // A failed RHS, LU or stage: a quarter of the step, with a fresh Jacobian.
  bool retry_smaller(double t, double h) {
    if (!f_->failure().empty()) last_failure_ = f_->failure();
    ++stats_->convergence_fails;
    if (++failures_in_row_ > max_failures) fail(t, last_failure_);
    h_ = 0.25 * h;
    jacobian_ok_ = false;
    fresh_ = false;
    h_factored_ = 0.0;
    return false;
  }

  // W = I - gamma h T, factored.
  bool factor(double h) {
    Eigen::Map<Eigen::MatrixXd> W(SM_DATA_D(W_), J_.rows(), J_.cols());
    W = (-gamma_ * h) * J_;
    W.diagonal().array() += 1.0;
    ++stats_->linear_setups;
    if (SUNLinSolSetup(ls_, W_) != 0) return false;
    h_factored_ = h;
    return true;
  }

  // T = df/dy at (t, y) (assembled, or a forward difference of the whole RHS:
  // time.jacobian: difference) and f_t, a forward difference in t within the
  // interval (the held discrete outputs and modes do not move). y is restored.
  bool form_jacobian(double t, double h) {
    Eigen::VectorXd& y = *y_;
    if (f_->rhs(t, y.data(), f0_.data()) != 0) return false;
    const double dt = 1e-3 * h;
    if (f_->rhs(t + dt, y.data(), f1_.data()) != 0) return false;
    f_t_ = (f1_ - f0_) / dt;
    if (!f_->difference_jacobian()) {
      if (f_->jacobian(t, y.data(), J_.data()) != 0) return false;
    } else {
      const double srur = std::sqrt(std::numeric_limits<double>::epsilon());
      for (Eigen::Index j = 0; j < y.size(); ++j) {
        const double yj = y[j], inc = srur * std::max(std::abs(yj), 1e-5);
        y[j] += inc;
        const int flag = f_->rhs(t, y.data(), f1_.data());
        y[j] = yj;
        if (flag != 0) return false;
        J_.col(j) = (f1_ - f0_) / inc;
      }
    }
    ++stats_->jacobians;
    jacobian_ok_ = fresh_ = true;
    h_factored_ = 0.0;  // W changes with T
    return true;
  }

  // The first step (Hairer and Wanner, "Solving ODEs I", II.4): 1 % of
  // ||y|| / ||f(y)|| in the error weights, within the interval and max_step.
  double initial_step(double t, double span) {
    if (f_->rhs(t, y_->data(), f0_.data()) != 0) return std::min(span, 1e-6);
    const auto w = opt_->rtol * y_->cwiseAbs().array() + opt_->atol;
    const double d0 = std::sqrt((y_->array() / w).square().mean());
    const double d1 = std::sqrt((f0_.array() / w).square().mean());
    double h = d0 < 1e-5 || d1 < 1e-5 ? 1e-6 : 0.01 * d0 / d1;
    if (opt_->max_step > 0) h = std::min(h, opt_->max_step);
    return std::min(h, span);
  }

  [[noreturn]] void fail(double t, const std::string& why) const {
    throw RuntimeError(fmt::format("solver rosenbrock3 failed at t = {} s: {}", t,
                                   why.empty() ? "no step succeeded" : why));
  }

  static constexpr double safety = 0.9, min_factor = 0.2, max_factor = 5.0;
  static constexpr double reuse_shrink = 1.2, reuse_grow = 1.5;  // factored_for()
  static constexpr long max_tries = 100000;  // steps and retries in one interval
  static constexpr int max_failures = 20;    // failed RHS / LU in a row
  static inline const Coefficients coef{};

  OdeSystem* f_ = nullptr;
  Eigen::VectorXd* y_ = nullptr;
  RunStats* stats_ = nullptr;
  const SimOptions* opt_ = nullptr;
  Eigen::MatrixXd J_, U_;
  Eigen::VectorXd f_t_, f0_, f1_, Y_, r_, y1_, err_;
  SUNContext sun_ = nullptr;
  SUNMatrix W_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  N_Vector r_nv_ = nullptr;
  std::array<N_Vector, stages> u_nv_{};
  double h_ = 0.0, h_factored_ = 0.0;  // the controller's step; the step W is factored for
  std::array<double, 2> h_start_{};    // the steps that suited the last two intervals' starts
  double h_last_ = 0.0;                // the last accepted step
  bool jacobian_ok_ = false, fresh_ = false, rejected_ = false, after_reset_ = false;
  int failures_in_row_ = 0;
  std::string last_failure_;
};

}  // namespace

const SolverInfo& rosenbrock3_solver() {
  static const SolverInfo info{
      "rosenbrock3",
      "third-order L-stable Rosenbrock-W method ROS34PW2, error control with time.rtol / "
      "time.atol; one-step: no history lost at a hit, the Jacobian kept while steps succeed",
      false, []() -> std::unique_ptr<Solver> { return std::make_unique<Rosenbrock3>(); }};
  return info;
}

}  // namespace aidrive
