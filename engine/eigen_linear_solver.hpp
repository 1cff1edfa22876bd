// A SUNDIALS dense direct linear solver backed by Eigen's partial-pivoting LU.
// CVODE spends most of a restart-heavy run (every sample hit that changes a
// plant input) in the LU factorisations and solves of its Newton iteration;
// SUNDIALS' own dense solver (denseGETRF/GETRS) is column-by-column scalar code,
// Eigen's blocked, vectorised LU is 3-5x faster at the 24-54 states of the
// thesis diagrams (docs/PERFORMANCE.md). Sized once: setup and solve allocate nothing.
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

#include <vector>

namespace aidrive {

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
