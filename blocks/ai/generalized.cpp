#include "blocks/ai/generalized.hpp"

namespace aidrive::gc {

Eigen::MatrixXd shift_matrix(int n, int order) {
  const int len = n * (order + 1);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(len, len);
  for (int k = 0; k < order; ++k)
    D.block(k * n, (k + 1) * n, n, n).setIdentity();  // eq. 2.6: superdiagonal ⊗ I_n
  return D;
}

void shift(const CRef& x, int n, Ref out) {
  const Eigen::Index m = x.size() - n;
  out.head(m) = x.tail(m);  // order k of D x~ is order k+1 of x~
  out.tail(n).setZero();    // x^(p+1) = 0
}

void shift_transpose(const CRef& x, int n, Ref out) {
  const Eigen::Index m = x.size() - n;
  out.head(n).setZero();
  out.tail(m) = x.head(m);
}

// The products below are tiny (G is at most a few rows and columns) and of sizes
// known only at run time: plain loops beat Eigen's general product dispatch here
// (measured with tests/bench/bench_layer, docs/PERFORMANCE.md).
namespace {
// out[k*r + i] (+)= sign * sum_j G(i, j) x[k*c + j] for every order k: (I ⊗ G) x~.
template <bool accumulate>
void per_order_loop(const Eigen::MatrixXd& G, const double* x, double* out, Eigen::Index orders,
                    double sign) {
  const Eigen::Index r = G.rows(), c = G.cols();
  const double* g = G.data();
  for (Eigen::Index k = 0; k < orders; ++k, x += c, out += r)
    for (Eigen::Index i = 0; i < r; ++i) {
      double s = 0.0;
      for (Eigen::Index j = 0; j < c; ++j) s += g[j * r + i] * x[j];
      out[i] = accumulate ? out[i] + sign * s : s;
    }
}
// out[k*c + j] += sign * sum_i G(i, j) z[k*r + i] for every order k: (I ⊗ G)^T z~.
void per_order_transpose_loop(const Eigen::MatrixXd& G, const double* z, double* out,
                              Eigen::Index orders, double sign) {
  const Eigen::Index r = G.rows(), c = G.cols();
  const double* g = G.data();
  for (Eigen::Index k = 0; k < orders; ++k, z += r, out += c)
    for (Eigen::Index j = 0; j < c; ++j) {
      double s = 0.0;
      for (Eigen::Index i = 0; i < r; ++i) s += g[j * r + i] * z[i];
      out[j] += sign * s;
    }
}
}  // namespace

void per_order(const Eigen::MatrixXd& G, const CRef& x, Ref out) {
  // (I ⊗ G) x~, eq. 2.7
  per_order_loop<false>(G, x.data(), out.data(), out.size() / G.rows(), 1.0);
}

void sub_per_order_transpose(const Eigen::MatrixXd& G, const CRef& z, Ref out) {
  per_order_transpose_loop(G, z.data(), out.data(), z.size() / G.rows(), -1.0);
}

void add_per_order_transpose(const Eigen::MatrixXd& G, const CRef& z, Ref out) {
  per_order_transpose_loop(G, z.data(), out.data(), z.size() / G.rows(), 1.0);
}

void eps_y(const CRef& y, const CRef& mu_x, const Eigen::MatrixXd& G_y, Ref out) {
  // g_y(mu_x^(i)) = G_y mu_x^(i) (eq. 2.10), eps_y = y - g_y (eq. 2.2, 4.8)
  per_order_loop<false>(G_y, mu_x.data(), out.data(), out.size() / G_y.rows(), 1.0);
  for (Eigen::Index i = 0; i < out.size(); ++i) out[i] = y[i] - out[i];
}

void eps_x(const CRef& mu_x, const CRef& eta, double tau, Ref out) {
  const Eigen::Index n = eta.size(), len = mu_x.size();
  for (Eigen::Index i = 0; i < len; ++i) {
    const double next = i + n < len ? mu_x[i + n] : 0.0;  // mu_x^(i+1), with mu_x^(p+1) = 0
    out[i] = next + mu_x[i] / tau;                        // - f(mu_x^(i)) = + mu_x^(i)/tau, eq. 4.9
  }
  for (Eigen::Index i = 0; i < n; ++i) out[i] -= eta[i] / tau;  // order 0 only: - eta/tau, eq. 4.1
}

void eps_v(const CRef& mu_v, const CRef& mu_x, const Eigen::MatrixXd& G_v, Ref out) {
  per_order_loop<false>(G_v, mu_x.data(), out.data(), out.size() / G_v.rows(), 1.0);  // G_v mu_x
  for (Eigen::Index i = 0; i < out.size(); ++i) out[i] = mu_v[i] - out[i];            // eq. 5.2
}

void weight(const CRef& pi, const CRef& eps, Ref xi) {
  for (Eigen::Index i = 0; i < eps.size(); ++i) xi[i] = pi[i] * eps[i];
}

double quadratic(const CRef& pi, const CRef& eps) {
  double s = 0.0;
  for (Eigen::Index i = 0; i < eps.size(); ++i) s += eps[i] * (pi[i] * eps[i]);
  return 0.5 * s;  // eq. 5.1, one error kind, every order
}

void deps_x_dmu_x_transpose(const CRef& xi_x, int n_x, double tau, Ref out) {
  for (Eigen::Index i = 0; i < xi_x.size(); ++i) {
    const double prev = i >= n_x ? xi_x[i - n_x] : 0.0;  // block superdiagonal I, transposed
    out[i] = prev + xi_x[i] / tau;                       // block diagonal I/tau, eq. 4.14
  }
}

void dF_deta(const CRef& xi_x, int n_x, double tau, Ref out) {
  for (int i = 0; i < n_x; ++i) out[i] = -xi_x[i] / tau;  // d eps_x^(0)/d eta = -I/tau, eq. 5.4
}

void dF_da(const Eigen::MatrixXd& dy_da, const CRef& xi_y, Ref out) {
  out.setZero();
  per_order_transpose_loop(dy_da, xi_y.data(), out.data(), 1, 1.0);  // eq. 2.14, order 0 only
}

}  // namespace aidrive::gc
