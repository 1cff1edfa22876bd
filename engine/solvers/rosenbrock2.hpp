// The method of the rosenbrock2 solver (ROS2 in the literature): the two-stage
// linearly implicit Rosenbrock-W method of Verwer, Spee, Blom and Hundsdorfer,
// "A second-order Rosenbrock method applied to photochemical
// dispersion problems", SIAM J. Sci. Comput. 20(4), 1999, eq. (2.2):
//
//   W = I - gamma h J,   gamma = 1 + 1/sqrt(2)
//   W k1 = f(t, y) + gamma h f_t
//   W k2 = f(t + h, y + h k1) - 2 k1 - gamma h f_t
//   y(t + h) = y + 3/2 h k1 + 1/2 h k2
//
// (the method applied to the autonomous system (y, t)' = (f, 1), whose
// Jacobian has the column f_t = df/dt: without it a stiff mode driven by a
// time-varying input, e.g. a sine source, would lag by O(h)).
// Second order for any W (a W-method: J may be an old Jacobian, or even zero,
// which gives Heun's method), and L-stable with the exact Jacobian, so a fixed
// step can step over stiff modes. One LU factorisation serves every step with
// the same h and J; each step costs two RHS evaluations and two solves.
// Everything is sized once; a step allocates nothing.
#pragma once

#include <Eigen/Dense>
#include <cmath>

#include "engine/eigen_linear_solver.hpp"

namespace aidrive {

class Rosenbrock2 {
 public:
  static inline const double gamma = 1.0 + 1.0 / std::sqrt(2.0);

  explicit Rosenbrock2(Eigen::Index n)
      : J_(Eigen::MatrixXd::Zero(n, n)),
        W_(n, n),
        lu_(n),
        f_t_(Eigen::VectorXd::Zero(n)),
        f_(n),
        k1_(n),
        k2_(n),
        y1_(n) {}

  /// The Jacobian df/dy to use from the next step on (the caller fills it).
  Eigen::MatrixXd& jacobian() {
    h_factored_ = 0.0;  // refactor at the next step
    return J_;
  }
  /// df/dt to use from the next step on (the caller fills it; zero by default).
  Eigen::VectorXd& time_derivative() { return f_t_; }

  /// One step of size h from (t, y), in place. `f(t, y, dy)` writes the RHS
  /// and returns false when it could not (the step is abandoned, y unchanged).
  template <class Rhs>
  bool step(double t, double h, Eigen::VectorXd& y, Rhs&& f) {
    if (h != h_factored_) {
      W_ = -gamma * h * J_;
      W_.diagonal().array() += 1.0;  // W = I - gamma h J
      lu_.factor(W_);
      h_factored_ = h;
      ++factorisations;
    }
    if (!f(t, y, f_)) return false;
    f_ += gamma * h * f_t_;
    k1_ = f_;
    lu_.solve_in_place(k1_.data());  // W k1 = f(t, y) + gamma h f_t
    y1_ = y + h * k1_;
    if (!f(t + h, y1_, f_)) return false;
    f_ -= 2.0 * k1_ + gamma * h * f_t_;
    k2_ = f_;
    lu_.solve_in_place(k2_.data());  // W k2 = f(t + h, y + h k1) - 2 k1 - gamma h f_t
    y += 1.5 * h * k1_ + 0.5 * h * k2_;
    return true;
  }

  long factorisations = 0;

 private:
  Eigen::MatrixXd J_, W_;
  DenseLU lu_;
  Eigen::VectorXd f_t_, f_, k1_, k2_, y1_;
  double h_factored_ = 0.0;
};

}  // namespace aidrive
