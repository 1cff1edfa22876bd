#include "blocks/ai/layer_kernel.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "blocks/ai/layer_equations.hpp"
#include "engine/block.hpp"

namespace aidrive {

namespace {

using layer_eq::Fixed;

// The general path: the functions of layer_model.hpp, sizes from the model.
class GeneralKernel final : public LayerKernel {
 public:
  GeneralKernel(const LayerModel& m, LayerWork& w) : m_(m), w_(w) {}

  void output(const double* x, const double* eta, const double* y,
              const LayerOutputs& out) override {
    const int lx = m_.len(m_.n_x), lv = m_.len(m_.n_v);
    VecMap(out.mu_x, lx) = ConstVecMap(x, lx);
    if (m_.n_v > 0) {
      VecMap(out.mu_v, lv) = ConstVecMap(x + lx, lv);
      VecMap(out.down, m_.n_v) = ConstVecMap(x + lx, m_.n_v);
    }
    if (m_.n_a > 0)
      VecMap(out.action, m_.n_a) =
          ConstVecMap(x + lx + lv, m_.n_a).cwiseMax(m_.a_min).cwiseMin(m_.a_max);
    errors(x, eta, y);                                 // eq. 4.8, 4.9, 5.2
    *out.free_energy = layer_free_energy(m_, w_);      // eq. 5.1
    layer_up(m_, w_, VecMap(out.up, m_.n_x));          // eq. 5.4
  }

  void errors(const double* x, const double* eta, const double* y) override {
    const int lx = m_.len(m_.n_x), lv = m_.len(m_.n_v), ly = m_.len(m_.n_y);
    layer_errors(m_, ConstVecMap(x, lx), ConstVecMap(x + lx, lv), ConstVecMap(eta, m_.n_x),
                 ConstVecMap(y, y ? ly : 0), w_);
  }

  void flow(const double* x, const double* below, const double* causes, double* dx) override {
    const int n = state_size();
    layer_rhs_from_errors(m_, ConstVecMap(x, n), ConstVecMap(below, below ? m_.n_v : 0), w_,
                          VecMap(dx, n), causes);
  }

  void euler(const double* dx, double* x_next) override {
    const int n = state_size();
    VecMap next(x_next, n);
    next += ConstVecMap(dx, n) / m_.rate;  // forward Euler, h = 1/rate
    auto a = next.tail(m_.n_a);
    a = a.cwiseMax(m_.a_min).cwiseMin(m_.a_max);  // clamp the state: no windup
  }

  std::string name() const override { return "general"; }

 private:
  int state_size() const { return m_.len(m_.n_x) + m_.len(m_.n_v) + m_.n_a; }
  const LayerModel& m_;
  LayerWork& w_;
};

// The same equations with every size a compile-time constant: n_x, n_y, n_v, n_a and
// the embedding order P, on Eigen's fixed-size vectors (unrolled, in SSE2 pairs) with
// the model's parameters copied in at build time. Every element is computed by the
// operations of the general path (layer_equations.hpp) in the same order, so that the
// results are the same bit for bit: element-wise expressions are the same IEEE
// operations lane by lane, and each sum is accumulated term by term from 0, as the
// loops do (never by Eigen's products or reductions, which sum in another order).
template <int NX, int NY, int NV, int NA, int P>
class FixedKernel final : public LayerKernel {
  static constexpr int L = P + 1, LX = NX * L, LY = NY * L, LV = NV * L, N = LX + LV + NA;
  template <int R>
  using Vec = Eigen::Matrix<double, R, 1>;
  template <int R, int C>  // column-major; a single row is stored alike as row-major
  using Mat = Eigen::Matrix<double, R, C, (R == 1 && C != 1) ? Eigen::RowMajor : Eigen::ColMajor>;
  template <int R>
  using In = Eigen::Map<const Vec<R>>;
  template <int R>
  using Out = Eigen::Map<Vec<R>>;
  // f(width, i) on the elements [i, i + width) of [0, M): SSE2 pairs, then a single last
  // element if M is odd. Eigen's expressions of odd fixed sizes are not always inlined.
  template <int M, class F>
  static void pairs(F&& f) {
    layer_eq::each(Fixed<M / 2>{}, [&](int q) { f(Fixed<2>{}, 2 * q); });
    if constexpr (M % 2 != 0) f(Fixed<1>{}, M - 1);
  }
  template <class W>
  static Out<W::value> at(double* p, int i) {
    return Out<W::value>(p + i);
  }
  template <class W>
  static In<W::value> at(const double* p, int i) {
    return In<W::value>(p + i);
  }

 public:
  FixedKernel(const LayerModel& m, LayerWork& w)
      : w_(w),
        tau_(m.tau),
        kappa_x_(m.kappa_x),
        kappa_v_(m.kappa_v),
        kappa_a_(m.kappa_a),
        c_(m.c),
        rate_(m.rate),
        sign_model_(m.has_dy_dv()),
        pi_x_(m.pi_x) {
    if constexpr (NY > 0) {
      pi_y_ = m.pi_y;
      G_y_ = m.G_y;
      G_yT_ = m.G_y.transpose();
    }
    if constexpr (NV > 0) {
      pi_v_ = m.pi_v;
      G_v_ = m.G_v;
      G_vT_ = m.G_v.transpose();
      if (sign_model_) dy_dvT_ = m.dy_dv.transpose();
    }
    if constexpr (NA > 0) {
      dy_daT_ = m.dy_da.transpose();
      a_min_ = m.a_min;
      a_max_ = m.a_max;
    }
  }

  void output(const double* x, const double* eta, const double* y,
              const LayerOutputs& out) override {
    Out<LX>(out.mu_x) = In<LX>(x);
    if constexpr (NV > 0) {
      Out<LV>(out.mu_v) = In<LV>(x + LX);
      Out<NV>(out.down) = In<NV>(x + LX);  // mu_v^(0): the prior of the layer below
    }
    if constexpr (NA > 0)
      Out<NA>(out.action) = In<NA>(x + LX + LV).cwiseMax(a_min_).cwiseMin(a_max_);
    errors(x, eta, y);
    // F_h = 1/2 sum eps^T Pi eps over eps_x, eps_y, eps_v (eq. 5.1)
    double F = half_weighted_square<LX>(w_.eps_x.data(), w_.xi_x.data());
    if constexpr (NY > 0) F += half_weighted_square<LY>(w_.eps_y.data(), w_.xi_y.data());
    if constexpr (NV > 0) F += half_weighted_square<LV>(w_.eps_v.data(), w_.xi_v.data());
    *out.free_energy = F;
    const double* xi_x = w_.xi_x.data();
    pairs<NX>([&](auto w, int j) {  // dF_h/d eta_h = -(1/tau) xi_x^(0) (eq. 5.4)
      using W = decltype(w);
      at<W>(out.up, j) = -at<W>(xi_x, j) / tau_;
    });
  }

  void errors(const double* x, const double* eta, const double* y) override {
    // eps_x^(k) = mu_x^(k+1) + mu_x^(k)/tau, mu_x^(p+1) = 0, - eta/tau on order 0 (eq. 4.9)
    double *ex = w_.eps_x.data(), *xi = w_.xi_x.data();
    pairs<LX - NX>([&](auto w, int i) {
      using W = decltype(w);
      at<W>(ex, i) = at<W>(x, i + NX) + at<W>(x, i) / tau_;
    });
    pairs<NX>([&](auto w, int j) {
      using W = decltype(w);
      at<W>(ex, LX - NX + j) = at<W>(x, LX - NX + j) / tau_;
    });
    pairs<NX>([&](auto w, int j) {
      using W = decltype(w);
      at<W>(ex, j) -= at<W>(eta, j) / tau_;
    });
    pairs<LX>([&](auto w, int i) {  // xi = Pi eps
      using W = decltype(w);
      at<W>(xi, i) = pi_x_.template segment<W::value>(i).cwiseProduct(at<W>(ex, i));
    });
    if constexpr (NY > 0)  // eps_y~ = y~ - (I ⊗ G_y) mu_x~ (eq. 2.2, 4.8)
      minus_per_order(G_y_, y, x, pi_y_, w_.eps_y.data(), w_.xi_y.data());
    if constexpr (NV > 0)  // eps_v~ = mu_v~ - (I ⊗ G_v) mu_x~ (eq. 5.2)
      minus_per_order(G_v_, x + LX, x, pi_v_, w_.eps_v.data(), w_.xi_v.data());
  }

  void flow(const double* x, const double* below, const double* causes, double* dx) override {
    // dF/dmu_x~ = (D + I/tau)^T xi_x - (I⊗G_y)^T xi_y - (I⊗G_v)^T xi_v (eq. 4.14, 5.5)
    double* g = w_.dF_dmu_x.data();
    const double* xi_x = w_.xi_x.data();
    pairs<NX>([&](auto w, int j) {
      using W = decltype(w);
      at<W>(g, j) = at<W>(xi_x, j) / tau_;
    });
    pairs<LX - NX>([&](auto w, int i) {
      using W = decltype(w);
      at<W>(g, NX + i) = at<W>(xi_x, i) + at<W>(xi_x, NX + i) / tau_;
    });
    if constexpr (NY > 0) sub_per_order_transpose(G_yT_, w_.xi_y.data(), g);
    if constexpr (NV > 0) sub_per_order_transpose(G_vT_, w_.xi_v.data(), g);
    if (causes)  // + dF_v/dmu_x~ of the causal_state blocks this layer feeds (eq. 5.5)
      pairs<LX>([&](auto w, int i) {
        using W = decltype(w);
        at<W>(g, i) += at<W>(causes, i);
      });
    if constexpr (NV > 0) causal_gradient(below);
    if constexpr (NA > 0) action_gradient();
    // mu~' = D mu~ - kappa dF/dmu~ with mu^(p+1) = 0 (eq. 2.13, 5.5; mu_v: eq. 5.4, 6.1)
    belief_flow<NX>(x, g, kappa_x_, dx);
    if constexpr (NV > 0) belief_flow<NV>(x + LX, w_.dF_dmu_v.data(), kappa_v_, dx + LX);
    if constexpr (NA > 0)  // a' = -kappa_a dF/da (eq. 2.14), held on a bound: no windup
      layer_eq::action_flow(Fixed<NA>{}, kappa_a_, w_.dF_da.data(), x + LX + LV, a_min_.data(),
                            a_max_.data(), dx + LX + LV);
  }

  void euler(const double* dx, double* x_next) override {
    pairs<N>([&](auto w, int i) {  // forward Euler, h = 1/rate
      using W = decltype(w);
      at<W>(x_next, i) += at<W>(dx, i) / rate_;
    });
    if constexpr (NA > 0) {  // clamp the state: no windup
      auto a = Out<N>(x_next).template tail<NA>();
      a = a.cwiseMax(a_min_).cwiseMin(a_max_);
    }
  }

  std::string name() const override {
    return fmt::format("n_x={} n_y={} n_v={} n_a={} order {}", NX, NY, NV, NA, P);
  }

 private:
  // out~ = a~ - (I ⊗ G) x~ and xi = Pi out, order by order; each row summed from 0 over
  // the columns of G in turn (layer_eq::minus_per_order).
  template <int R>
  static void minus_per_order(const Mat<R, NX>& G, const double* a, const double* x,
                              const Vec<R * L>& pi, double* out, double* xi) {
    layer_eq::each(Fixed<L>{}, [&](int k) {
      Vec<R> s = Vec<R>::Zero();
      layer_eq::each(Fixed<NX>{}, [&](int j) { s += G.col(j) * x[k * NX + j]; });
      Out<R> o(out + k * R);
      o = In<R>(a + k * R) - s;
      Out<R>(xi + k * R) = pi.template segment<R>(k * R).cwiseProduct(o);
    });
  }
  // out~ -= (I ⊗ G)^T z~, with GT = G^T: each element summed from 0 over the rows of G
  // in turn (layer_eq::sub_per_order_transpose).
  template <int R>
  static void sub_per_order_transpose(const Mat<NX, R>& GT, const double* z, double* out) {
    layer_eq::each(Fixed<L>{}, [&](int k) {
      Vec<NX> s = Vec<NX>::Zero();
      layer_eq::each(Fixed<R>{}, [&](int i) { s += GT.col(i) * z[k * R + i]; });
      Out<NX>(out + k * NX) -= s;
    });
  }
  // 1/2 sum eps_i xi_i in two partial sums, even and odd i (layer_eq::half_weighted_square):
  // the two lanes of one SSE2 pair.
  template <int M>
  static double half_weighted_square(const double* eps, const double* xi) {
    Eigen::Array2d s = Eigen::Array2d::Zero();
    layer_eq::each(Fixed<M / 2>{}, [&](int q) {
      s += Eigen::Map<const Eigen::Array2d>(eps + 2 * q) * Eigen::Map<const Eigen::Array2d>(xi + 2 * q);
    });
    if constexpr (M % 2 != 0) s[0] += eps[M - 1] * xi[M - 1];
    return 0.5 * (s[0] + s[1]);
  }
  // dF/dmu_v~ + c dF_{h-1}/d eta_{h-1} = xi_v + (I ⊗ dy_dv)^T xi_y (if given) + c below on
  // order 0 (eq. 5.2, 5.18, 5.4, 6.1), added in this order (layer_eq::dF_dmu_v).
  void causal_gradient(const double* below) {
    const double *xi_v = w_.xi_v.data(), *xi_y = w_.xi_y.data();
    double* out = w_.dF_dmu_v.data();
    layer_eq::each(Fixed<L>{}, [&](int k) {
      Vec<NV> g = In<NV>(xi_v + k * NV);
      if constexpr (NY > 0)
        if (sign_model_)
          layer_eq::each(Fixed<NY>{}, [&](int q) { g += dy_dvT_.col(q) * xi_y[k * NY + q]; });
      if (k == 0) g += c_ * In<NV>(below);
      Out<NV>(out + k * NV) = g;
    });
  }
  // dF/da = (dy/da)^T xi_y^(0), order 0 only (eq. 2.14, 4.15), summed from 0 over y.
  void action_gradient() {
    const double* xi_y = w_.xi_y.data();
    Vec<NA> g = Vec<NA>::Zero();
    layer_eq::each(Fixed<NY>{}, [&](int r) { g += dy_daT_.col(r) * xi_y[r]; });
    Out<NA>(w_.dF_da.data()) = g;
  }
  template <int R>
  static void belief_flow(const double* mu, const double* grad, double kappa, double* out) {
    pairs<R * P>([&](auto w, int i) {
      using W = decltype(w);
      at<W>(out, i) = at<W>(mu, i + R) - kappa * at<W>(grad, i);
    });
    pairs<R>([&](auto w, int j) {
      using W = decltype(w);
      at<W>(out, R * P + j) = -kappa * at<W>(grad, R * P + j);
    });
  }

  LayerWork& w_;
  double tau_, kappa_x_, kappa_v_, kappa_a_, c_, rate_;
  bool sign_model_;
  Vec<LX> pi_x_;
  Vec<LY> pi_y_;
  Vec<LV> pi_v_;
  Mat<NY, NX> G_y_;
  Mat<NX, NY> G_yT_;
  Mat<NV, NX> G_v_;
  Mat<NX, NV> G_vT_;
  Mat<NV, NY> dy_dvT_;
  Mat<NA, NY> dy_daT_;
  Vec<NA> a_min_, a_max_;
};

using Factory = std::unique_ptr<LayerKernel> (*)(const LayerModel&, LayerWork&);
struct Specialised {
  LayerShape shape;
  Factory make;
};

template <int NX, int NY, int NV, int NA, int P>
Specialised specialised() {
  return {{NX, NY, NV, NA, P}, [](const LayerModel& m, LayerWork& w) -> std::unique_ptr<LayerKernel> {
            return std::make_unique<FixedKernel<NX, NY, NV, NA, P>>(m, w);
          }};
}

// The shapes with a kernel: each one is an instantiation (compile time), so only those
// that run often. Order 3 is the thesis' (ch. 9.1) and the shipped diagrams'; order 6
// the benchmark's other order (tests/bench/bench_layer).
const std::vector<Specialised>& table() {
  static const std::vector<Specialised> t = {
      specialised<3, 1, 2, 0, 3>(),  // hierarchical top: twist, gyro, wheel speeds (ch. 5)
      specialised<2, 2, 0, 2, 3>(),  // hierarchical bottom: wheels, encoders, PWM (ch. 5)
      specialised<3, 5, 0, 2, 3>(),  // non-hierarchical: twist, 5 sensors, 2 wheels (ch. 4)
      specialised<3, 1, 2, 0, 6>(),
      specialised<2, 2, 0, 2, 6>(),
  };
  return t;
}

bool same(const LayerShape& a, const LayerModel& m) {
  return a.n_x == m.n_x && a.n_y == m.n_y && a.n_v == m.n_v && a.n_a == m.n_a &&
         a.order == m.order;
}

}  // namespace

std::unique_ptr<LayerKernel> make_general_layer_kernel(const LayerModel& m, LayerWork& w) {
  return std::make_unique<GeneralKernel>(m, w);
}

std::unique_ptr<LayerKernel> make_layer_kernel(const LayerModel& m, LayerWork& w) {
  const bool linear = !m.f && !m.g_y && !m.g_v;
  if (linear)
    for (const Specialised& k : table())
      if (same(k.shape, m)) return k.make(m, w);
  return make_general_layer_kernel(m, w);
}

const std::vector<LayerShape>& compile_time_shapes() {
  static const std::vector<LayerShape> shapes = [] {
    std::vector<LayerShape> out;
    for (const Specialised& k : table()) out.push_back(k.shape);
    return out;
  }();
  return shapes;
}

}  // namespace aidrive
