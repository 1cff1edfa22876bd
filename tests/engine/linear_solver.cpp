// The engine's SUNDIALS linear solver (engine/eigen_linear_solver.hpp), called
// through SUNDIALS' own interface as CVODE calls it: dense, block lower
// triangular in a given state order, and the fall-back when a matrix breaks it.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "engine/eigen_linear_solver.hpp"

using aidrive::BlockTriangular;

namespace {
struct System {
  static constexpr long n = 7;
  SUNContext sun = nullptr;
  SUNMatrix A = nullptr;
  N_Vector x = nullptr, b = nullptr;
  System() {
    SUNContext_Create(nullptr, &sun);
    A = SUNDenseMatrix(n, n, sun);
    x = N_VNew_Serial(n, sun);
    b = N_VNew_Serial(n, sun);
  }
  ~System() {
    N_VDestroy(b);
    N_VDestroy(x);
    SUNMatDestroy(A);
    SUNContext_Free(&sun);
  }
  Eigen::Map<Eigen::MatrixXd> a() { return {SM_DATA_D(A), n, n}; }
  Eigen::Map<Eigen::VectorXd> xv() { return {N_VGetArrayPointer(x), n}; }
  Eigen::Map<Eigen::VectorXd> bv() { return {N_VGetArrayPointer(b), n}; }
};

// States 4, 0, 5 form the first group, 1, 6, 2, 3 the second: the second
// group's rows may depend on the first group's states, not the reverse.
const BlockTriangular structure{{4, 0, 5, 1, 6, 2, 3}, {3, 4}};

Eigen::MatrixXd block_lower_triangular() {
  Eigen::MatrixXd P = Eigen::MatrixXd::Random(7, 7) + 4 * Eigen::MatrixXd::Identity(7, 7);
  P.block(0, 3, 3, 4).setZero();  // in the structure's order
  Eigen::MatrixXd A(7, 7);
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) A(structure.order[i], structure.order[j]) = P(i, j);
  return A;
}
}  // namespace

TEST_CASE("the linear solver factors a block-triangular matrix block by block, exactly",
          "[engine][solver]") {
  System s;
  SUNLinearSolver S = aidrive::eigen_dense_linear_solver(s.sun, System::n, structure);
  REQUIRE(S);
  const Eigen::MatrixXd A = block_lower_triangular();
  s.a() = A;
  s.bv() = Eigen::VectorXd::LinSpaced(7, -1, 2);
  REQUIRE(SUNLinSolSetup(S, s.A) == SUNLS_SUCCESS);
  REQUIRE(SUNLinSolSolve(S, s.A, s.x, s.b, 0.0) == SUNLS_SUCCESS);
  CHECK(aidrive::blocked_factorisations(S) == 1);
  CHECK(aidrive::whole_factorisations(S) == 0);
  CHECK((A * s.xv() - s.bv()).norm() < 1e-12);

  // One entry above the diagonal blocks: factored whole, still exact.
  Eigen::MatrixXd B = A;
  B(structure.order[0], structure.order[5]) = 0.5;
  s.a() = B;
  REQUIRE(SUNLinSolSetup(S, s.A) == SUNLS_SUCCESS);
  REQUIRE(SUNLinSolSolve(S, s.A, s.x, s.b, 0.0) == SUNLS_SUCCESS);
  CHECK(aidrive::whole_factorisations(S) == 1);
  CHECK((B * s.xv() - s.bv()).norm() < 1e-12);

  // A singular diagonal block is CVODE's recoverable LU failure, naming a column.
  Eigen::MatrixXd C = A;
  for (int j = 0; j < 7; ++j) C(structure.order[1], j) = 0;  // a zero row in the first group
  s.a() = C;
  CHECK(SUNLinSolSetup(S, s.A) == SUNLS_LUFACT_FAIL);
  CHECK(SUNLinSolLastFlag(S) > 0);
  SUNLinSolFree(S);
}

TEST_CASE("the linear solver without a structure solves a dense system", "[engine][solver]") {
  System s;
  SUNLinearSolver S = aidrive::eigen_dense_linear_solver(s.sun, System::n);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(7, 7) + 4 * Eigen::MatrixXd::Identity(7, 7);
  s.a() = A;
  s.bv().setOnes();
  REQUIRE(SUNLinSolSetup(S, s.A) == SUNLS_SUCCESS);
  REQUIRE(SUNLinSolSolve(S, s.A, s.x, s.b, 0.0) == SUNLS_SUCCESS);
  CHECK(aidrive::whole_factorisations(S) == 1);
  CHECK((A * s.xv() - s.bv()).norm() < 1e-12);
  SUNLinSolFree(S);
}
