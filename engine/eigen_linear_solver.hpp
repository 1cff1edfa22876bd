// A SUNDIALS dense direct linear solver backed by Eigen's partial-pivoting LU.
// CVODE spends most of a restart-heavy run (every sample hit that changes a
// plant input) in the LU factorisations and solves of its Newton iteration;
// SUNDIALS' own dense solver (denseGETRF/GETRS) is column-by-column scalar code,
// Eigen's blocked, vectorised LU is 3-5x faster at the 24-54 states of the
// thesis diagrams (docs/PERFORMANCE.md). Sized once: setup and solve allocate nothing.
#pragma once

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

namespace aidrive {

/// For an n x n SUNDenseMatrix system. Free it with SUNLinSolFree.
SUNLinearSolver eigen_dense_linear_solver(SUNContext sun, long n);

/// Replaces the copy and scale-add-identity operations of a SUNDenseMatrix
/// (CVODE forms I - gamma J with them before every factorisation; SUNDIALS'
/// element-by-element versions cost as much as the LU itself) with contiguous
/// loops. Call before handing the matrix to CVODE: its clones share the operations.
void use_fast_dense_ops(SUNMatrix A);

}  // namespace aidrive
