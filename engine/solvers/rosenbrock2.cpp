// The rosenbrock2 solver: the Rosenbrock-W method of rosenbrock2.hpp at the
// fixed time.step (shortened so that an interval between hits is a whole
// number of equal steps), with the diagram's Jacobian refreshed every few
// steps. One-step: a hit costs no restart.
#include "engine/solvers/rosenbrock2.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "engine/errors.hpp"
#include "engine/simulator.hpp"
#include "engine/solvers/solver.hpp"

namespace aidrive {
namespace {

class Rosenbrock2Solver final : public Solver {
 public:
  void init(OdeSystem& f, Eigen::VectorXd& x, const SimOptions& opt, RunStats& stats) override {
    f_ = &f;
    x_ = &x;
    stats_ = &stats;
    step_ = opt.step;
    method_ = std::make_unique<Rosenbrock2>(x.size());
    f0_jac_ = Eigen::VectorXd::Zero(x.size());
    f_jac_ = Eigen::VectorXd::Zero(x.size());
    steps_since_jacobian_ = jacobian_steps;  // form one at the first step
  }

  void reset(double) override {}  // one-step: a hit keeps the Jacobian and its age

  // Another trajectory's state: its Jacobian (and when the next is due) would
  // make the restored run depend on what ran before; form one at the first step.
  void restart(double) override { steps_since_jacobian_ = jacobian_steps; }

  void integrate(double t0, double, double span) override {
    auto steps = static_cast<long>(std::ceil(span / step_ - 1e-9));
    steps = std::max(1L, steps);
    const double h = span / static_cast<double>(steps);
    auto f = [this](double t, const Eigen::VectorXd& y, Eigen::VectorXd& dy) {
      return f_->rhs(t, y.data(), dy.data()) == 0;
    };
    for (long k = 0; k < steps; ++k) {
      const double t = t0 + h * static_cast<double>(k);
      bool ok = true;
      if (steps_since_jacobian_ >= jacobian_steps) {
        ok = jacobian(t, h, *x_);
        steps_since_jacobian_ = 0;
      }
      ok = ok && method_->step(t, h, *x_, f);
      if (!ok)
        throw RuntimeError(
            fmt::format("solver rosenbrock2 failed at t = {} s: {}", t, f_->failure()));
      ++steps_since_jacobian_;
      ++stats_->solver_steps;
    }
  }

  void collect_counters() override { stats_->linear_setups = method_->factorisations; }

 private:
  // The diagram's Jacobian at (t, y) (or a forward difference of the whole
  // RHS, time.jacobian: difference), and the RHS's forward difference in t
  // (within the interval: held discrete outputs do not move); y is restored.
  bool jacobian(double t, double h, Eigen::VectorXd& y) {
    if (f_->rhs(t, y.data(), f0_jac_.data()) != 0) return false;
    const double dt = 1e-3 * h;
    if (f_->rhs(t + dt, y.data(), f_jac_.data()) != 0) return false;
    method_->time_derivative() = (f_jac_ - f0_jac_) / dt;
    Eigen::MatrixXd& J = method_->jacobian();
    if (!f_->difference_jacobian()) {
      if (f_->jacobian(t, y.data(), J.data()) != 0) return false;
      ++stats_->jacobians;
      return true;
    }
    const double srur = std::sqrt(std::numeric_limits<double>::epsilon());
    for (Eigen::Index j = 0; j < y.size(); ++j) {
      const double yj = y[j];
      const double inc = srur * std::max(std::abs(yj), 1e-5);
      y[j] += inc;
      const int flag = f_->rhs(t, y.data(), f_jac_.data());
      y[j] = yj;
      if (flag != 0) return false;
      J.col(j) = (f_jac_ - f0_jac_) / inc;
    }
    ++stats_->jacobians;
    return true;
  }

  // A new Jacobian every this many steps (a W-method keeps its order with an
  // old one; the refresh keeps the stiff modes damped as the contact switches
  // between sticking and sliding).
  static constexpr long jacobian_steps = 10;

  OdeSystem* f_ = nullptr;
  Eigen::VectorXd* x_ = nullptr;
  RunStats* stats_ = nullptr;
  double step_ = 0.0;
  std::unique_ptr<Rosenbrock2> method_;
  Eigen::VectorXd f0_jac_, f_jac_;
  long steps_since_jacobian_ = 0;
};

}  // namespace

const SolverInfo& rosenbrock2_solver() {
  static const SolverInfo info{
      "rosenbrock2",
      "second-order L-stable Rosenbrock-W method at the fixed time.step (stiff diagrams, no "
      "restart at a hit; formerly ros2)",
      true, []() -> std::unique_ptr<Solver> { return std::make_unique<Rosenbrock2Solver>(); }};
  return info;
}

}  // namespace aidrive
