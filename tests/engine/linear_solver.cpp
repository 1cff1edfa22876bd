// The engine's SUNDIALS linear solver (engine/eigen_linear_solver.hpp), called
// through SUNDIALS' own interface as CVODE calls it: dense, block lower
// triangular in a given state order, and the fall-back when a matrix breaks it;
// and its LU (DenseLU, also rosenbrock2's) against Eigen's PartialPivLU.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <numeric>
#include <random>

#include "engine/eigen_linear_solver.hpp"

using aidrive::BlockTriangular;

namespace {
struct System {
  long n = 7;
  SUNContext sun = nullptr;
  SUNMatrix A = nullptr;
  N_Vector x = nullptr, b = nullptr;
  explicit System(long size = 7) : n(size) {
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
  SUNLinearSolver S = aidrive::eigen_dense_linear_solver(s.sun, s.n, structure);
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
  SUNLinearSolver S = aidrive::eigen_dense_linear_solver(s.sun, s.n);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(7, 7) + 4 * Eigen::MatrixXd::Identity(7, 7);
  s.a() = A;
  s.bv().setOnes();
  REQUIRE(SUNLinSolSetup(S, s.A) == SUNLS_SUCCESS);
  REQUIRE(SUNLinSolSolve(S, s.A, s.x, s.b, 0.0) == SUNLS_SUCCESS);
  CHECK(aidrive::whole_factorisations(S) == 1);
  CHECK((A * s.xv() - s.bv()).norm() < 1e-12);
  SUNLinSolFree(S);
}

namespace {
// A well-conditioned n x n matrix that needs pivoting: its large entries (3
// sqrt(n)) sit on a random permutation, not on the diagonal, over uniform noise
// in [-1, 1] (spectral norm about 1.2 sqrt(n)): condition number below ~3.
Eigen::MatrixXd needs_pivoting(Eigen::Index n, std::mt19937& rng) {
  std::srand(static_cast<unsigned>(rng()));
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n);
  std::vector<Eigen::Index> p(n);
  std::iota(p.begin(), p.end(), 0);
  std::shuffle(p.begin(), p.end(), rng);
  for (Eigen::Index j = 0; j < n; ++j) A(p[j], j) += 3.0 * std::sqrt(double(n));
  return A;
}

double relative_difference(const Eigen::VectorXd& x, const Eigen::VectorXd& reference) {
  return (x - reference).norm() / reference.norm();
}

// A random structure of n states in 2 or 3 groups (n >= 3) and a matrix that is
// block lower triangular in it, with well-conditioned diagonal blocks.
struct Structured {
  BlockTriangular structure;
  Eigen::MatrixXd A;
};
Structured block_lower_triangular(long n, std::mt19937& rng) {
  Structured s;
  s.structure.order.resize(n);
  std::iota(s.structure.order.begin(), s.structure.order.end(), 0L);
  std::shuffle(s.structure.order.begin(), s.structure.order.end(), rng);
  const long first = 1 + long(rng() % (n - 1));
  const long second = n - first > 1 && rng() % 2 ? 1 + long(rng() % (n - first - 1)) : n - first;
  s.structure.sizes = {first, second};
  if (first + second < n) s.structure.sizes.push_back(n - first - second);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);  // in the structure's order
  long o = 0;
  for (long m : s.structure.sizes) {
    P.block(o, o, m, m) = needs_pivoting(m, rng);
    P.block(o + m, o, n - o - m, m).setRandom();
    o += m;
  }
  s.A.resize(n, n);
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < n; ++j) s.A(s.structure.order[i], s.structure.order[j]) = P(i, j);
  return s;
}
}  // namespace

TEST_CASE("the dense LU solves well-conditioned systems of 1 to 60 unknowns as Eigen's LU does",
          "[engine][solver]") {
  std::mt19937 rng(13);
  for (Eigen::Index n = 1; n <= 60; ++n) {
    INFO("n = " << n);
    const Eigen::MatrixXd A = needs_pivoting(n, rng);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
    aidrive::DenseLU lu(n);
    lu.factor(A);
    Eigen::VectorXd x = b;
    lu.solve_in_place(x.data());
    const Eigen::VectorXd reference = A.partialPivLu().solve(b);
    CHECK(relative_difference(x, reference) < 1e-12);
    CHECK((A * x - b).norm() / (A.norm() * x.norm()) < 1e-15);
    // The same factor: L U = P A, so its diagonal and pivots are Eigen's up to rounding.
    CHECK((lu.matrixLU() - A.partialPivLu().matrixLU()).norm() / A.norm() < 1e-12);
    // Zeros in b (states at rest): the substitution skips their columns, not their rows.
    Eigen::VectorXd sparse = b;
    for (Eigen::Index i = 1; i < n; i += 2) sparse[i] = 0.0;
    Eigen::VectorXd xs = sparse;
    lu.solve_in_place(xs.data());
    CHECK(relative_difference(xs, A.partialPivLu().solve(sparse)) < 1e-12);
  }
}

namespace {
// A x = b through S (set up with A) into x, then in place (x is b), each against
// Eigen's LU; b untouched by the first.
void check_solves(System& s, SUNLinearSolver S, const Eigen::MatrixXd& A) {
  const Eigen::VectorXd b = Eigen::VectorXd::Random(s.n);
  const Eigen::VectorXd reference = A.partialPivLu().solve(b);
  s.bv() = b;
  REQUIRE(SUNLinSolSolve(S, s.A, s.x, s.b, 0.0) == SUNLS_SUCCESS);
  CHECK(relative_difference(s.xv(), reference) < 1e-12);
  CHECK(s.bv() == b);
  REQUIRE(SUNLinSolSolve(S, s.A, s.b, s.b, 0.0) == SUNLS_SUCCESS);
  CHECK(relative_difference(s.bv(), reference) < 1e-12);
}
}  // namespace

TEST_CASE("the linear solver solves dense systems of 1 to 60 states, in place or not",
          "[engine][solver]") {
  std::mt19937 rng(14);
  for (long n = 1; n <= 60; ++n) {
    INFO("n = " << n);
    System s(n);
    SUNLinearSolver S = aidrive::eigen_dense_linear_solver(s.sun, n);
    const Eigen::MatrixXd A = needs_pivoting(n, rng);
    s.a() = A;
    REQUIRE(SUNLinSolSetup(S, s.A) == SUNLS_SUCCESS);
    check_solves(s, S, A);
    SUNLinSolFree(S);
  }
}

TEST_CASE("the linear solver solves block-triangular systems of 3 to 60 states block by block",
          "[engine][solver]") {
  std::mt19937 rng(15);
  for (long n = 3; n <= 60; ++n) {
    INFO("n = " << n);
    System s(n);
    const Structured st = block_lower_triangular(n, rng);
    INFO("groups " << st.structure.sizes.size());
    SUNLinearSolver S = aidrive::eigen_dense_linear_solver(s.sun, n, st.structure);
    s.a() = st.A;
    REQUIRE(SUNLinSolSetup(S, s.A) == SUNLS_SUCCESS);
    CHECK(aidrive::blocked_factorisations(S) == 1);
    check_solves(s, S, st.A);
    SUNLinSolFree(S);
  }
}

TEST_CASE("a zero pivot is reported with its column, dense and block by block",
          "[engine][solver]") {
  std::mt19937 rng(16);
  SECTION("dense: the first zero column, one-based") {
    System s(12);
    SUNLinearSolver S = aidrive::eigen_dense_linear_solver(s.sun, s.n);
    Eigen::MatrixXd A = needs_pivoting(12, rng);
    A.col(4).setZero();
    A.col(9).setZero();
    s.a() = A;
    CHECK(SUNLinSolSetup(S, s.A) == SUNLS_LUFACT_FAIL);
    CHECK(SUNLinSolLastFlag(S) == 5);
    s.a() = needs_pivoting(12, rng);  // and a regular matrix clears it
    CHECK(SUNLinSolSetup(S, s.A) == SUNLS_SUCCESS);
    CHECK(SUNLinSolLastFlag(S) == 0);
    SUNLinSolFree(S);
  }
  SECTION("blocked: the column in the structure's order") {
    System s(7);
    SUNLinearSolver S = aidrive::eigen_dense_linear_solver(s.sun, s.n, structure);
    Eigen::MatrixXd A = block_lower_triangular();
    A.col(structure.order[5]).setZero();  // the third column of the second group
    s.a() = A;
    CHECK(SUNLinSolSetup(S, s.A) == SUNLS_LUFACT_FAIL);
    CHECK(aidrive::blocked_factorisations(S) == 1);
    CHECK(SUNLinSolLastFlag(S) == 6);
    SUNLinSolFree(S);
  }
}
