// A SUNDIALS dense direct linear solver: a partial-pivoting LU and plain
// substitution loops on Eigen matrices. CVODE, ARKODE and rosenbrock3 spend a
// large part of a restart-heavy run (every sample hit that changes a plant
// input) in the LU factorisations and solves of their Newton or stage systems;
// SUNDIALS' own dense solver (denseGETRF/GETRS) is column-by-column scalar
// code, 3-5x slower at the 24-54 states of the thesis diagrams
// (docs/PERFORMANCE.md). Sized once: setup and solve allocate nothing.
//
// Given a block structure (from the diagram: which blocks' states reach which
// blocks' derivatives through continuous paths), a matrix that is block lower
// triangular in that order is factored block by block: the 54 states of the
// hierarchical controller with continuous beliefs are a 30-state and a 24-state
// factorisation instead of one of 54 (about 4x fewer flops). The pattern is
// checked on every factorisation; a matrix that breaks it is factored whole.
#pragma once

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <Eigen/Core>
#include <vector>

namespace aidrive {

/// P A = L U by partial pivoting (at each column the row of the largest |a|),
/// and A x = b by forward and back substitution, for the small dense matrices
/// of a diagram (the linear solver below and rosenbrock2). The textbook
/// unblocked loops, column by column with 4-wide axpys: at 7-54 unknowns
/// Eigen's blocked PartialPivLU (panels, triangular solves and products per
/// call) costs more than the arithmetic; measured with callgrind in a
/// rosenbrock3 run at 24 states, 3.6k instead of 4.0k instructions a solve and
/// 33k instead of 39k a factorisation. Sized once; factor and solve allocate nothing.
class DenseLU {
 public:
  explicit DenseLU(Eigen::Index n = 0);
  /// Factors the n x n matrix a. A column without a nonzero pivot is left as
  /// it is, which leaves a zero on U's diagonal (matrixLU()(k, k) == 0).
  void factor(const Eigen::Ref<const Eigen::MatrixXd>& a);
  /// x = A^-1 x, x of length n (after a factor() without a zero pivot).
  void solve_in_place(double* x) const;
  /// L below the diagonal (its unit diagonal implied), U on and above it.
  const Eigen::MatrixXd& matrixLU() const { return lu_; }

 private:
  Eigen::MatrixXd lu_;
  std::vector<Eigen::Index> swaps_;  // at step k rows k and swaps_[k] were exchanged
};

/// The states in an order in which the derivatives of each group depend only on
/// the states of that group and earlier ones, and the group sizes. One group
/// (or none) means no structure.
struct BlockTriangular {
  std::vector<long> order;  ///< a permutation of 0..n-1
  std::vector<long> sizes;  ///< sum = n
};

/// For an n x n SUNDenseMatrix system. Free it with SUNLinSolFree.
SUNLinearSolver eigen_dense_linear_solver(SUNContext sun, long n,
                                          const BlockTriangular& structure = {});

/// Factorisations so far that used the block structure / the whole matrix.
long blocked_factorisations(SUNLinearSolver S);
long whole_factorisations(SUNLinearSolver S);

/// Replaces the copy and scale-add-identity operations of a SUNDenseMatrix
/// (CVODE forms I - gamma J with them before every factorisation; SUNDIALS'
/// element-by-element versions cost as much as the LU itself) with contiguous
/// loops. Call before handing the matrix to CVODE: its clones share the operations.
void use_fast_dense_ops(SUNMatrix A);

}  // namespace aidrive
