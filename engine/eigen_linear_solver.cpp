#include "engine/eigen_linear_solver.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <algorithm>

namespace aidrive {

namespace {

struct Content {
  explicit Content(Eigen::Index n) : lu(n) {}
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  sunindextype last_flag = 0;
};

Content& content(SUNLinearSolver S) {
  return *static_cast<Content*>(S->content);
}

SUNLinearSolver_Type get_type(SUNLinearSolver) {
  return SUNLINEARSOLVER_DIRECT;
}
SUNLinearSolver_ID get_id(SUNLinearSolver) {
  return SUNLINEARSOLVER_CUSTOM;
}
int initialize(SUNLinearSolver) {
  return SUNLS_SUCCESS;
}

// A = I - gamma J, formed by CVODE: factor it.
int setup(SUNLinearSolver S, SUNMatrix A) {
  Content& c = content(S);
  const auto n = SM_ROWS_D(A);
  c.lu.compute(Eigen::Map<const Eigen::MatrixXd>(SM_DATA_D(A), n, n));
  // A zero pivot: report it as SUNDIALS' own solver does (recoverable, CVODE
  // retries with a smaller step), naming the column one-based.
  const auto& U = c.lu.matrixLU();
  c.last_flag = 0;
  for (sunindextype k = 0; k < n; ++k)
    if (U(k, k) == 0.0) {
      c.last_flag = k + 1;
      return SUNLS_LUFACT_FAIL;
    }
  return SUNLS_SUCCESS;
}

int solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  Content& c = content(S);
  const auto n = N_VGetLength(b);
  Eigen::Map<Eigen::VectorXd> xm(N_VGetArrayPointer(x), n);
  const Eigen::Map<const Eigen::VectorXd> bm(N_VGetArrayPointer(b), n);
  xm = c.lu.solve(bm);  // x may be b: Eigen permutes and substitutes in place
  c.last_flag = 0;
  return SUNLS_SUCCESS;
}

sunindextype last_flag(SUNLinearSolver S) {
  return content(S).last_flag;
}

int free_solver(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete static_cast<Content*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

// B = A, both n x n dense (column-major, contiguous).
int copy_dense(SUNMatrix A, SUNMatrix B) {
  const auto n = SM_LDATA_D(A);
  if (SM_LDATA_D(B) != n) return SUNMAT_ILL_INPUT;
  std::copy_n(SM_DATA_D(A), n, SM_DATA_D(B));
  return SUNMAT_SUCCESS;
}

// A = c A + I.
int scale_add_identity(sunrealtype c, SUNMatrix A) {
  const auto rows = SM_ROWS_D(A), cols = SM_COLUMNS_D(A);
  Eigen::Map<Eigen::MatrixXd> a(SM_DATA_D(A), rows, cols);
  a *= c;
  a.diagonal().array() += 1.0;
  return SUNMAT_SUCCESS;
}

// A clone (CVODE keeps the Jacobian in one) with the same fast operations.
SUNMatrix clone_dense(SUNMatrix A) {
  SUNMatrix B = SUNMatClone_Dense(A);
  if (B) use_fast_dense_ops(B);
  return B;
}

}  // namespace

void use_fast_dense_ops(SUNMatrix A) {
  A->ops->copy = copy_dense;
  A->ops->scaleaddi = scale_add_identity;
  A->ops->clone = clone_dense;
}

SUNLinearSolver eigen_dense_linear_solver(SUNContext sun, long n) {
  SUNLinearSolver S = SUNLinSolNewEmpty(sun);
  if (!S) return nullptr;
  S->ops->gettype = get_type;
  S->ops->getid = get_id;
  S->ops->initialize = initialize;
  S->ops->setup = setup;
  S->ops->solve = solve;
  S->ops->lastflag = last_flag;
  S->ops->free = free_solver;
  S->content = new Content(static_cast<Eigen::Index>(n));
  return S;
}

}  // namespace aidrive
