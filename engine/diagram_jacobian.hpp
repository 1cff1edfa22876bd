// The diagram's continuous Jacobian df/dx within an interval between major
// steps (the discrete outputs held), assembled by the chain rule from the
// blocks' own partial derivatives (Block::jacobian) where a block gives them
// and from finite differences of that one block otherwise:
//   S_o = dy_o/dx = C_o E_b + sum_i D_oi S_src(i)       (each output, in execution order)
//   df_b/dx     = A_b E_b + sum_i B_i S_src(i)          (each block with continuous state)
// with E_b the selection of block b's states and S_src(i) the sensitivity of
// the output wired to input i (zero for a held discrete output). Every matrix
// is sized here, once: evaluate() allocates nothing.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "engine/block.hpp"
#include "engine/diagram.hpp"

namespace aidrive {

class DiagramJacobian {
 public:
  /// One slot's run-time buffers, owned by the simulator for the whole run.
  struct SlotRun {
    std::vector<Vector>* y = nullptr;               ///< its outputs
    const std::vector<const Vector*>* u = nullptr;  ///< its inputs
    const Vector* xd = nullptr;                     ///< its discrete state
    bool continuous = false;
  };
  /// `order`: the continuous slots in execution order (feedthrough respected).
  DiagramJacobian(Diagram& d, std::vector<int> order, std::vector<SlotRun> run);

  /// J = df/dx (column-major, xc_total square) at (t, x); blocks decide their
  /// modes from t_major. Leaves every continuous output at its value at (t, x).
  /// 0: done; 1: a partial derivative was not finite (failure() says where).
  /// A block that throws gives a RuntimeError naming it.
  int evaluate(double t, double t_major, const double* x, double* J);
  const std::string& failure() const { return failure_; }
  /// Slots whose partial derivatives are taken by finite differences.
  int differenced_blocks() const;

 private:
  struct Part {
    int slot = -1, n = 0, offset = 0;
    bool analytic = false;
    BlockJacobian jac;
    std::vector<Eigen::MatrixXd> sens;  // per output: dy_o/dx, rows x xc_total
    std::vector<char> moves;            // per input: its source is continuous
    std::vector<char> feeds;            // output o, input i at o * inputs + i: feedthrough
    // Finite differences: perturbed copies of the state and inputs, probe outputs.
    Vector xs, dx0, dx1;
    std::vector<Vector> u_copy, y_probe;
    std::vector<const Vector*> u_ptr;
  };
  Context context(const Part& p, double t, double t_major, const double* x) const;
  void block_partials(Part& p, double t, double t_major, const double* x);
  void difference(Part& p, double t, double t_major, const double* x);
  void probe(Part& p, const Context& c);
  void sensitivities(Part& p);
  const Eigen::MatrixXd* source_sensitivity(const Part& p, int input) const;

  Diagram& d_;
  std::vector<SlotRun> run_;
  std::vector<Part> parts_;        // in execution order
  std::vector<int> part_of_slot_;  // -1: not continuous
  std::string failure_;
};

}  // namespace aidrive
