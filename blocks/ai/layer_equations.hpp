// The layer's equations for the linear model (tau, G_y, G_v; thesis ch. 4-5), written
// once as loops over sizes that are run-time ints or compile-time constants (Fixed<N>,
// unrolled): layer_model.cpp runs them with the diagram's sizes, with the products'
// few rows and columns as constants where they are 1..3. The compile-time-sized
// kernels of layer_kernel.cpp implement the same equations on Eigen fixed-size
// vectors (and take `each` and action_flow from here); they must do the operations of
// these loops in the same order, so that both give the same numbers bit for bit
// (tests/ai/layer_kernel.cpp checks it).
//
// Generalized vectors are order-major: element k*n + j is order k of component j.
// Matrices are column-major, G(r, j) = G[j*rows + r]. Pointers marked __restrict
// must not overlap any other argument (every caller passes distinct buffers).
// Internal to blocks/ai: include it only from layer_model.cpp and layer_kernel.cpp.
#pragma once

#include <algorithm>
#include <type_traits>

namespace aidrive::layer_eq {

template <int N>
using Fixed = std::integral_constant<int, N>;
/// A size is a Fixed<N> (known at compile time) or an int (known at run time).
template <class T>
inline constexpr bool is_fixed = !std::is_same_v<T, int>;

// Arithmetic on sizes that keeps them compile-time constants where both are.
template <class A, class B>
constexpr auto mul(A a, B b) {
  if constexpr (is_fixed<A> && is_fixed<B>) return Fixed<A::value * B::value>{};
  else return static_cast<int>(a) * static_cast<int>(b);
}
template <class A, class B>
constexpr auto sub(A a, B b) {
  if constexpr (is_fixed<A> && is_fixed<B>) return Fixed<A::value - B::value>{};
  else return static_cast<int>(a) - static_cast<int>(b);
}
template <class A>
constexpr auto half(A a) {
  if constexpr (is_fixed<A>) return Fixed<A::value / 2>{};
  else return a / 2;
}

/// f(i) for i = begin .. end-1: fully unrolled when both bounds are compile-time
/// constants (a kernel), a plain loop otherwise (the general path).
template <class B, class E, class F>
inline void each(B begin, E end, F&& f) {
  if constexpr (is_fixed<B> && is_fixed<E>) {
#pragma GCC unroll 64
    for (int i = B::value; i < E::value; ++i) f(i);
  } else {
    for (int i = begin; i < end; ++i) f(i);
  }
}
/// f(i) for i = 0 .. n-1, as above.
template <class N, class F>
inline void each(N n, F&& f) {
  each(Fixed<0>{}, n, static_cast<F&&>(f));
}

/// A layer's sizes: each template argument >= 0 is a compile-time constant (a kernel),
/// -1 takes the run-time value given to the constructor (the general path).
template <int NX = -1, int NY = -1, int NV = -1, int NA = -1, int P = -1>
struct Sizes {
  constexpr Sizes(int nx = NX, int ny = NY, int nv = NV, int na = NA, int p = P)
      : nx_(nx), ny_(ny), nv_(nv), na_(na), p_(p) {}
  constexpr auto nx() const { return pick<NX>(nx_); }
  constexpr auto ny() const { return pick<NY>(ny_); }
  constexpr auto nv() const { return pick<NV>(nv_); }
  constexpr auto na() const { return pick<NA>(na_); }
  constexpr auto p() const { return pick<P>(p_); }
  constexpr auto orders() const { return pick<(P < 0 ? -1 : P + 1)>(p_ + 1); }
  constexpr auto lx() const { return mul(nx(), orders()); }  ///< generalized lengths
  constexpr auto ly() const { return mul(ny(), orders()); }
  constexpr auto lv() const { return mul(nv(), orders()); }

 private:
  template <int N>
  static constexpr auto pick(int run_time) {
    if constexpr (N >= 0) return Fixed<N>{};
    else return run_time;
  }
  int nx_, ny_, nv_, na_, p_;
};
using RunTimeSizes = Sizes<>;

/// eps_x~ = (D + I/tau) mu_x~ - [eta; 0]/tau: eps_x^(k) = mu_x^(k+1) + mu_x^(k)/tau with
/// mu_x^(p+1) = 0, minus eta/tau on order 0 (eq. 2.3, 4.1, 4.9); xi_x = Pi_x eps_x.
template <class S>
void state_errors(const S& s, double tau, const double* __restrict mu_x,
                  const double* __restrict eta, const double* __restrict pi,
                  double* __restrict eps, double* __restrict xi) {
  const auto nx = s.nx(), lx = s.lx();
  each(sub(lx, nx), [&](int i) { eps[i] = mu_x[i + nx] + mu_x[i] / tau; });
  each(sub(lx, nx), lx, [&](int i) { eps[i] = mu_x[i] / tau; });
  each(nx, [&](int j) { eps[j] -= eta[j] / tau; });  // order 0 only: - eta/tau (eq. 4.1)
  each(lx, [&](int i) { xi[i] = pi[i] * eps[i]; });  // xi = Pi eps
}

/// out~ = a~ - (I ⊗ G) x~ on `orders` orders, G r x c (eq. 2.2, 2.7, 5.2); xi = Pi out.
template <class R, class C, class O>
void minus_per_order(R r, C c, O orders, const double* __restrict G,
                     const double* __restrict a, const double* __restrict x,
                     const double* __restrict pi, double* __restrict out,
                     double* __restrict xi) {
  each(orders, [&](int k) {
    each(r, [&](int i) {
      double s = 0.0;
      each(c, [&](int j) { s += G[j * r + i] * x[k * c + j]; });
      const int o = k * r + i;
      out[o] = a[o] - s;
      xi[o] = pi[o] * out[o];
    });
  });
}

/// out~ -= (I ⊗ G)^T z~ on `orders` orders, G r x c: the map's part of dF/dmu_x~
/// (d eps/d mu_x = -G, eq. 4.14, 5.5).
template <class R, class C, class O>
void sub_per_order_transpose(R r, C c, O orders, const double* __restrict G,
                             const double* __restrict z, double* __restrict out) {
  each(orders, [&](int k) {
    each(c, [&](int j) {
      double s = 0.0;
      each(r, [&](int i) { s += G[j * r + i] * z[k * r + i]; });
      out[k * c + j] -= s;
    });
  });
}

/// 1/2 eps^T Pi eps = 1/2 sum eps_i xi_i (one term of eq. 5.1), in two partial sums
/// (half the dependency chain).
template <class N>
double half_weighted_square(N n, const double* __restrict eps, const double* __restrict xi) {
  double s0 = 0.0, s1 = 0.0;
  each(half(n), [&](int q) {
    s0 += eps[2 * q] * xi[2 * q];
    s1 += eps[2 * q + 1] * xi[2 * q + 1];
  });
  if (n % 2 != 0) s0 += eps[n - 1] * xi[n - 1];
  return 0.5 * (s0 + s1);
}

/// The eps_x part of dF/dmu_x~: (D + I/tau)^T xi_x = D^T xi_x + xi_x/tau (eq. 4.14).
template <class S>
void state_dF_dmu_x(const S& s, double tau, const double* __restrict xi_x,
                    double* __restrict out) {
  const auto nx = s.nx();
  each(nx, [&](int j) { out[j] = xi_x[j] / tau; });
  each(nx, s.lx(), [&](int i) { out[i] = xi_x[i - nx] + xi_x[i] / tau; });
}

/// dF/dmu_v~ + c dF_{h-1}/d eta_{h-1}: xi_v (d eps_v/d mu_v = I, eq. 5.2), plus the sign
/// model (I ⊗ dy_dv)^T xi_y when `dy_dv` is not null (eq. 5.18), plus c times the
/// message from below on order 0 (eq. 5.4, 6.1).
template <class S>
void dF_dmu_v(const S& s, double c, const double* __restrict dy_dv,
              const double* __restrict xi_v, const double* __restrict xi_y,
              const double* __restrict below, double* __restrict out) {
  const auto ny = s.ny(), nv = s.nv();
  each(s.orders(), [&](int k) {
    each(nv, [&](int r) {
      const int i = k * nv + r;
      double g = xi_v[i];
      if (dy_dv)
        each(ny, [&](int q) { g += dy_dv[r * ny + q] * xi_y[k * ny + q]; });  // eq. 5.18
      if (k == 0) g += c * below[r];  // eq. 6.1
      out[i] = g;
    });
  });
}

/// dF/da = (dy/da)^T Pi_y^(0) eps_y^(0), order 0 only (eq. 2.14, 4.15; ch. 9.1).
template <class S>
void dF_da(const S& s, const double* __restrict dy_da, const double* __restrict xi_y,
           double* __restrict out) {
  const auto ny = s.ny();
  each(s.na(), [&](int i) {
    double g = 0.0;
    each(ny, [&](int r) { g += dy_da[i * ny + r] * xi_y[r]; });
    out[i] = g;
  });
}

/// The message to the layer above, dF_h/d eta_h = -(1/tau) Pi_x^(0) eps_x^(0) (eq. 5.4).
template <class S>
void up(const S& s, double tau, const double* __restrict xi_x, double* __restrict out) {
  each(s.nx(), [&](int j) { out[j] = -xi_x[j] / tau; });
}

/// mu~' = D mu~ - kappa dF/dmu~ for n components of generalized length `len`, with
/// mu^(p+1) = 0 (eq. 2.13, 5.5; for mu_v eq. 5.4, 6.1).
template <class N, class Len>
void belief_flow(N n, Len len, double kappa, const double* __restrict mu,
                 const double* __restrict grad, double* __restrict out) {
  each(sub(len, n), [&](int i) { out[i] = mu[i + n] - kappa * grad[i]; });
  each(sub(len, n), len, [&](int i) { out[i] = -kappa * grad[i]; });
}

/// a' = -kappa_a dF/da (eq. 2.14), zero where a sits on a bound and would leave it.
template <class N>
void action_flow(N n, double kappa_a, const double* __restrict grad, const double* __restrict a,
                 const double* __restrict a_min, const double* __restrict a_max,
                 double* __restrict out) {
  each(n, [&](int i) {
    const double rate = -kappa_a * grad[i];
    const bool held = (a[i] >= a_max[i] && rate > 0) || (a[i] <= a_min[i] && rate < 0);
    out[i] = held ? 0.0 : rate;  // no windup on a bound
  });
}

}  // namespace aidrive::layer_eq
