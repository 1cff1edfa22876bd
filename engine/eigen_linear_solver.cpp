#include "engine/eigen_linear_solver.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>

namespace aidrive {

namespace {

// y[0, len) -= a x[0, len), four at a time (two SSE2 packets; the compiler's
// -O2 does not vectorise a loop of unknown length), then two, then one.
// Inlined: it is called once per column, at lengths 0-53.
[[gnu::always_inline]] inline void subtract_scaled(double a, const double* x, double* y,
                                                   Eigen::Index len) {
  Eigen::Index i = 0;
  for (; i + 4 <= len; i += 4)
    Eigen::Map<Eigen::Vector4d>(y + i) -= a * Eigen::Map<const Eigen::Vector4d>(x + i);
  if (i + 2 <= len) {
    Eigen::Map<Eigen::Vector2d>(y + i) -= a * Eigen::Map<const Eigen::Vector2d>(x + i);
    i += 2;
  }
  if (i < len) y[i] -= a * x[i];
}

// The row from k on with the largest |a(i, k)| (the first of equals).
Eigen::Index pivot_row(const double* column, Eigen::Index k, Eigen::Index n) {
  Eigen::Index p = k;
  for (Eigen::Index i = k + 1; i < n; ++i)
    if (std::abs(column[i]) > std::abs(column[p])) p = i;
  return p;
}

}  // namespace

DenseLU::DenseLU(Eigen::Index n) : lu_(Eigen::MatrixXd::Zero(n, n)), swaps_(n, 0) {}

// The right-looking elimination: at step k, pivot, scale column k below the
// diagonal into L, and subtract its outer product with row k from the columns
// to the right (one axpy per column). The multipliers use the pivot's
// reciprocal, as LAPACK's dgetf2 does.
void DenseLU::factor(const Eigen::Ref<const Eigen::MatrixXd>& a) {
  lu_ = a;  // same size: no allocation
  const Eigen::Index n = lu_.rows();
  for (Eigen::Index k = 0; k < n; ++k) {
    double* ck = lu_.col(k).data();
    const Eigen::Index p = pivot_row(ck, k, n);
    swaps_[k] = p;
    if (ck[p] == 0.0) continue;  // nothing to eliminate; U(k, k) = 0 is the caller's to see
    if (p != k) lu_.row(k).swap(lu_.row(p));
    const Eigen::Index below = n - k - 1;
    const double inverse = 1.0 / ck[k];
    for (Eigen::Index i = k + 1; i < n; ++i) ck[i] *= inverse;
    for (Eigen::Index j = k + 1; j < n; ++j) {
      double* cj = lu_.col(j).data();
      subtract_scaled(cj[k], ck + k + 1, cj + k + 1, below);
    }
  }
}

// P b, then L y = P b down the columns of L, then U x = y up the columns of U.
void DenseLU::solve_in_place(double* x) const {
  const Eigen::Index n = lu_.rows();
  for (Eigen::Index k = 0; k < n; ++k) std::swap(x[k], x[swaps_[k]]);
  // A zero x_j has nothing to subtract (as in Eigen's substitution): states
  // at rest, e.g. the tyre contact's on the box, leave most columns out.
  for (Eigen::Index j = 0; j + 1 < n; ++j)
    if (x[j] != 0.0) subtract_scaled(x[j], lu_.col(j).data() + j + 1, x + j + 1, n - j - 1);
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    x[j] /= lu_(j, j);
    if (x[j] != 0.0) subtract_scaled(x[j], lu_.col(j).data(), x, j);
  }
}

namespace {

struct Content {
  Content(Eigen::Index n, const BlockTriangular& st) : lu(n) {
    if (st.sizes.size() < 2) return;  // no structure: the whole matrix
    perm.assign(st.order.begin(), st.order.end());
    Eigen::Index offset = 0;
    for (long size : st.sizes) {
      offsets.push_back(offset);
      sizes.push_back(size);
      blocks.emplace_back(size);
      offset += size;
    }
    Mp = Eigen::MatrixXd::Zero(n, n);
    xp = Eigen::VectorXd::Zero(n);
  }
  DenseLU lu;  // the whole matrix
  // The block structure: P A P^T in Mp, one LU per diagonal block.
  std::vector<Eigen::Index> perm, offsets, sizes;
  std::vector<DenseLU> blocks;
  Eigen::MatrixXd Mp;
  Eigen::VectorXd xp;
  bool blocked = false;
  long n_blocked = 0, n_whole = 0;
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

// A zero pivot: report it as SUNDIALS' own solver does (recoverable, CVODE
// retries with a smaller step), naming the column one-based.
template <class LU>
sunindextype zero_pivot(const LU& lu) {
  const auto& U = lu.matrixLU();
  for (Eigen::Index k = 0; k < U.rows(); ++k)
    if (U(k, k) == 0.0) return k + 1;
  return 0;
}

// P A P^T is block lower triangular in the given structure (nothing above the diagonal blocks)?
bool gather_block_triangular(Content& c, const Eigen::Map<const Eigen::MatrixXd>& A) {
  const Eigen::Index n = A.rows();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) c.Mp(i, j) = A(c.perm[i], c.perm[j]);
  for (std::size_t g = 0; g + 1 < c.sizes.size(); ++g) {
    const Eigen::Index r0 = c.offsets[g], m = c.sizes[g], c0 = r0 + m;
    if (!(c.Mp.block(r0, c0, m, n - c0).array() == 0.0).all()) return false;
  }
  return true;
}

// A = I - gamma J, formed by CVODE: factor it, block by block where it can.
int setup(SUNLinearSolver S, SUNMatrix A) {
  Content& c = content(S);
  const auto n = SM_ROWS_D(A);
  const Eigen::Map<const Eigen::MatrixXd> a(SM_DATA_D(A), n, n);
  c.last_flag = 0;
  c.blocked = !c.blocks.empty() && gather_block_triangular(c, a);
  if (c.blocked) {
    ++c.n_blocked;
    for (std::size_t g = 0; g < c.blocks.size(); ++g) {
      const Eigen::Index o = c.offsets[g], m = c.sizes[g];
      c.blocks[g].factor(c.Mp.block(o, o, m, m));
      if (sunindextype k = zero_pivot(c.blocks[g])) {
        c.last_flag = o + k;
        return SUNLS_LUFACT_FAIL;
      }
    }
    return SUNLS_SUCCESS;
  }
  ++c.n_whole;
  c.lu.factor(a);
  c.last_flag = zero_pivot(c.lu);
  return c.last_flag ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

// P A P^T x' = P b by block forward substitution: take the earlier groups'
// part off a group's right-hand side (one matrix-vector product: Eigen's is
// faster than column loops here), then solve its diagonal block.
void solve_blocked(Content& c, Eigen::VectorXd& xp) {
  for (std::size_t g = 0; g < c.blocks.size(); ++g) {
    const Eigen::Index o = c.offsets[g], m = c.sizes[g];
    if (o > 0) xp.segment(o, m).noalias() -= c.Mp.block(o, 0, m, o) * xp.head(o);
    c.blocks[g].solve_in_place(xp.data() + o);
  }
}

int solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  Content& c = content(S);
  const auto n = N_VGetLength(b);
  double* xm = N_VGetArrayPointer(x);
  const double* bm = N_VGetArrayPointer(b);
  c.last_flag = 0;
  if (!c.blocked) {
    if (xm != bm) std::copy_n(bm, n, xm);
    c.lu.solve_in_place(xm);
    return SUNLS_SUCCESS;
  }
  for (Eigen::Index i = 0; i < n; ++i) c.xp[i] = bm[c.perm[i]];
  solve_blocked(c, c.xp);
  for (Eigen::Index i = 0; i < n; ++i) xm[c.perm[i]] = c.xp[i];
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

long blocked_factorisations(SUNLinearSolver S) {
  return content(S).n_blocked;
}
long whole_factorisations(SUNLinearSolver S) {
  return content(S).n_whole;
}

SUNLinearSolver eigen_dense_linear_solver(SUNContext sun, long n,
                                          const BlockTriangular& structure) {
  SUNLinearSolver S = SUNLinSolNewEmpty(sun);
  if (!S) return nullptr;
  S->ops->gettype = get_type;
  S->ops->getid = get_id;
  S->ops->initialize = initialize;
  S->ops->setup = setup;
  S->ops->solve = solve;
  S->ops->lastflag = last_flag;
  S->ops->free = free_solver;
  S->content = new Content(static_cast<Eigen::Index>(n), structure);
  return S;
}

}  // namespace aidrive
