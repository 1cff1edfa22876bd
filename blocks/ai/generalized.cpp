#include "blocks/ai/generalized.hpp"

namespace aidrive::gc {

namespace {
// x~ seen as an n x (p+1) matrix whose column k is order k (order-major layout).
using Mat = Eigen::Map<Eigen::MatrixXd>;
using CMat = Eigen::Map<const Eigen::MatrixXd>;
CMat orders(const CRef& x, Eigen::Index n) {
  return CMat(x.data(), n, x.size() / n);
}
Mat orders(Ref& x, Eigen::Index n) {
  return Mat(x.data(), n, x.size() / n);
}
}  // namespace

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

void per_order(const Eigen::MatrixXd& G, const CRef& x, Ref out) {
  orders(out, G.rows()).noalias() = G * orders(x, G.cols());  // (I ⊗ G) x~, eq. 2.7
}

void sub_per_order_transpose(const Eigen::MatrixXd& G, const CRef& z, Ref out) {
  orders(out, G.cols()).noalias() -= G.transpose() * orders(z, G.rows());
}

void add_per_order_transpose(const Eigen::MatrixXd& G, const CRef& z, Ref out) {
  orders(out, G.cols()).noalias() += G.transpose() * orders(z, G.rows());
}

void eps_y(const CRef& y, const CRef& mu_x, const Eigen::MatrixXd& G_y, Ref out) {
  per_order(G_y, mu_x, out);  // g_y(mu_x^(i)) = G_y mu_x^(i), eq. 2.10
  out = y - out;              // eq. 2.2, 4.8
}

void eps_x(const CRef& mu_x, const CRef& eta, double tau, Ref out) {
  const Eigen::Index n = eta.size();
  shift(mu_x, static_cast<int>(n), out);  // mu_x^(i+1), with mu_x^(p+1) = 0
  out += mu_x / tau;                      // - f(mu_x^(i)) = + mu_x^(i)/tau, eq. 4.9
  out.head(n) -= eta / tau;               // order 0 only: - eta/tau, eq. 4.1
}

void eps_v(const CRef& mu_v, const CRef& mu_x, const Eigen::MatrixXd& G_v, Ref out) {
  per_order(G_v, mu_x, out);  // g_v(mu_x) = G_v mu_x
  out = mu_v - out;           // eq. 5.2
}

void weight(const CRef& pi, const CRef& eps, Ref xi) {
  xi = pi.cwiseProduct(eps);
}

double quadratic(const CRef& pi, const CRef& eps) {
  return 0.5 * eps.dot(pi.cwiseProduct(eps));  // eq. 5.1, one error kind, every order
}

void deps_x_dmu_x_transpose(const CRef& xi_x, int n_x, double tau, Ref out) {
  shift_transpose(xi_x, n_x, out);  // block superdiagonal I of d eps_x/d mu_x, transposed
  out += xi_x / tau;                // block diagonal I/tau, eq. 4.14
}

void dF_deta(const CRef& xi_x, int n_x, double tau, Ref out) {
  out = -xi_x.head(n_x) / tau;  // d eps_x^(0)/d eta = -I/tau, eq. 5.4
}

void dF_da(const Eigen::MatrixXd& dy_da, const CRef& xi_y, Ref out) {
  out.noalias() = dy_da.transpose() * xi_y.head(dy_da.rows());  // eq. 2.14, order 0 only
}

}  // namespace aidrive::gc
