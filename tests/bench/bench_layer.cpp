// Benchmark: one step of the thesis' hierarchical two-layer controller (top n_x=3,
// n_y=1, n_v=2; bottom n_x=2, n_y=2, n_a=2) through the block API (two `layer`
// blocks called as the engine calls them), against hand-written Eigen
// implementations of the same equations, fixed-size and dynamic-size. A step is:
// outputs of both layers (wired top.down -> bottom.prior, bottom.up -> top.below),
// their derivatives, and a forward Euler update of every state (the thesis' 500 Hz
// loop). A further column calls the shared pure functions directly (no block API).
// Then: the FLOP count of the hand-written step against this core's measured scalar
// peak, and the cost of stacks of 1..8 layers at orders 0..6 through the block API.
//
//   build-*/tests/bench/bench_layer [repeats (default 15)] [steps (default 200000)]
//                                   [steps per scaling cell (default 40000)]
// Prints a Markdown section (scripts/bench.sh assembles docs/PERFORMANCE.md).
#include <emmintrin.h>  // SSE2: part of the baseline x86-64 ISA
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "blocks/ai/layer.hpp"
using namespace aidrive;

namespace {

constexpr double h = 1.0 / 500.0;  // the thesis' loop period
constexpr double r_wheel = 0.098, b_width = 0.5621, c_coef = 0.05;

Params top_params(int order) {
  Params p("top", "layer");
  p.set("n_x", Value::number(3));
  p.set("order", Value::number(order));
  p.set("tau", Value::number(0.2));
  p.set("kappa_x", Value::number(1.0));
  p.set("G_y", Value::matrix(Eigen::RowVector3d(0, 0, 1)));
  p.set("sigma_y", Value::number(0.1));
  p.set("G_v_kinematics", Value::string("body_to_wheels"));
  p.set("r", Value::number(r_wheel));
  p.set("b", Value::number(b_width));
  p.set("kappa_v", Value::number(4.0));
  p.set("c", Value::number(c_coef));
  return p;
}

// A layer between the top and the thesis' top layer in a deeper stack: like the
// thesis' top (n_x=3, n_y=1) with n_v=3 causal states, G_v = I, passed down as the
// prior of the next 3-state layer.
Params middle_params(int order) {
  Params p("middle", "layer");
  p.set("n_x", Value::number(3));
  p.set("order", Value::number(order));
  p.set("tau", Value::number(0.2));
  p.set("kappa_x", Value::number(1.0));
  p.set("G_y", Value::matrix(Eigen::RowVector3d(0, 0, 1)));
  p.set("sigma_y", Value::number(0.1));
  p.set("n_v", Value::number(3));
  p.set("kappa_v", Value::number(4.0));
  p.set("c", Value::number(c_coef));
  return p;
}

Params bottom_params(int order) {
  Params p("bottom", "layer");
  p.set("n_x", Value::number(2));
  p.set("order", Value::number(order));
  p.set("tau", Value::number(0.1));
  p.set("kappa_x", Value::number(0.5));
  p.set("n_y", Value::number(2));
  p.set("sigma_y", Value::number(0.01));
  p.set("n_a", Value::number(2));
  p.set("kappa_a", Value::number(0.1));
  p.set("a_min", Value::number(-1));
  p.set("a_max", Value::number(1));
  return p;
}

// ---------------------------------------------------------------------------
// The block API path: a stack of L `layer` blocks with hand-made contexts, called
// as the engine calls them. Layer 0 is the top; L = 1 is the bottom layer alone,
// L = 2 the thesis' controller, L > 2 puts L-2 middle layers above the thesis' top.
// Layer h's down -> layer h+1's prior, layer h+1's up -> layer h's below.
struct StackPath {
  struct Slot {
    std::unique_ptr<Layer> block;
    std::vector<Vector> u, y;
    std::vector<const Vector*> ptrs;
    Vector x, dx;
    int prior = -1, below = -1, down = -1, up = -1;
    Context context() const {
      return Context{0.0, std::span<const Vector* const>(ptrs.data(), ptrs.size()),
                     ConstVecMap(x.data(), x.size()), ConstVecMap(nullptr, 0)};
    }
  };
  std::vector<Slot> layers;

  static Slot make(const Params& p, const Vector& y_obs) {
    Slot s;
    s.block = std::make_unique<Layer>(p);
    for (const auto& port : s.block->inputs()) s.u.push_back(Vector::Zero(port.size));
    for (const auto& port : s.block->outputs()) s.y.push_back(Vector::Zero(port.size));
    for (const auto& u : s.u) s.ptrs.push_back(&u);
    s.prior = s.block->input_index("prior");
    s.below = s.block->input_index("below");
    s.down = s.block->output_index("down");
    s.up = s.block->output_index("up");
    const int in_y = s.block->input_index("y");
    if (in_y >= 0) s.u[in_y] = y_obs.head(s.u[in_y].size());  // constant observations
    s.x = Vector::Zero(s.block->continuous_state_size());
    s.dx = s.x;
    s.block->initial_state(VecMap(s.x.data(), s.x.size()), VecMap(nullptr, 0));
    return s;
  }
  // eta: the prior of the topmost layer; y_top / y_bottom: generalized observations
  // of the 1-observation layers and of the bottom.
  StackPath(int n_layers, int order, const Vector& eta, const Vector& y_top,
            const Vector& y_bottom) {
    for (int h = 0; h < n_layers; ++h) {
      const bool bottom = h == n_layers - 1, thesis_top = h == n_layers - 2;
      layers.push_back(bottom       ? make(bottom_params(order), y_bottom)
                       : thesis_top ? make(top_params(order), y_top)
                                    : make(middle_params(order), y_top));
    }
    Slot& first = layers.front();
    first.u[first.prior] = eta.head(first.u[first.prior].size());
    // The wired inputs read the source's output in place, as the engine's do
    // (engine/simulator.cpp: an input is a pointer to its source's output).
    for (std::size_t h = 1; h < layers.size(); ++h)
      layers[h].ptrs[layers[h].prior] = &layers[h - 1].y[layers[h - 1].down];
    for (std::size_t h = 0; h + 1 < layers.size(); ++h)
      layers[h].ptrs[layers[h].below] = &layers[h + 1].y[layers[h + 1].up];
  }

  void step() {
    const std::size_t n = layers.size();
    for (std::size_t h = 0; h < n; ++h) {  // outputs, top down (up is feedthrough of prior)
      Slot& s = layers[h];
      s.block->output(s.context(), s.y);
    }
    for (Slot& s : layers) s.block->derivatives(s.context(), VecMap(s.dx.data(), s.dx.size()));
    for (Slot& s : layers) s.x += h * s.dx;
  }
  double checksum() const {
    double sum = 0;
    for (const Slot& s : layers) sum += s.x.sum();
    return sum;
  }
  bool finite() const {
    for (const Slot& s : layers)
      if (!s.x.allFinite()) return false;
    return true;
  }
};

// ---------------------------------------------------------------------------
// The shared pure functions (blocks/ai/layer_model.hpp) called directly, without
// the block interface, in the same order as the blocks (errors once per layer).
struct FunctionPath {
  LayerModel mt, mb;
  LayerWork wt, wb;
  Vector xt, xb, dxt, dxb, down, up, empty;
  double F_t = 0, F_b = 0;
  explicit FunctionPath(int order)
      : mt(parse_layer_model(top_params(order))),
        mb(parse_layer_model(bottom_params(order))),
        wt(mt),
        wb(mb),
        xt(Vector::Zero(mt.len(3) + mt.len(2))),
        xb(Vector::Zero(mb.len(2) + 2)),
        dxt(xt),
        dxb(xb),
        down(2),
        up(2) {}
  void step(const Vector& eta, const Vector& y_top, const Vector& y_bottom) {
    const int lx = mt.len(3), lv = mt.len(2);
    layer_errors(mt, xt.head(lx), xt.segment(lx, lv), eta, y_top, wt);
    F_t = layer_free_energy(mt, wt);
    down = xt.segment(lx, 2);
    layer_errors(mb, xb.head(mb.len(2)), empty, down, y_bottom, wb);
    F_b = layer_free_energy(mb, wb);
    layer_up(mb, wb, up);
    layer_rhs_from_errors(mt, xt, up, wt, dxt);
    layer_rhs_from_errors(mb, xb, empty, wb, dxb);
    xt += h * dxt;
    xb += h * dxb;
  }
  double checksum() const { return xt.sum() + xb.sum() + F_t + F_b; }
};

// ---------------------------------------------------------------------------
// The hand-written path: the same equations with fixed-size matrices whose
// columns are the orders (docs/design.md §4).
template <int P>
struct HandPath {
  static constexpr int L = P + 1;
  template <int N>
  using G = Eigen::Matrix<double, N, L>;

  template <int N>
  static G<N> shift(const G<N>& x) {  // D x~
    G<N> out;
    out.template leftCols<P>() = x.template rightCols<P>();
    out.col(P).setZero();
    return out;
  }
  template <int N>
  static G<N> shift_t(const G<N>& x) {  // D^T x~
    G<N> out;
    out.col(0).setZero();
    out.template rightCols<P>() = x.template leftCols<P>();
    return out;
  }

  // Top: n_x 3, n_y 1, n_v 2.
  Eigen::Matrix<double, 1, 3> Gy_t{0, 0, 1};
  Eigen::Matrix<double, 2, 3> Gv_t;
  double tau_t = 0.2, kx_t = 1.0, kv_t = 4.0, piy_t = 10.0;
  G<3> mux_t = G<3>::Zero();
  G<2> muv_t = G<2>::Zero();
  // Bottom: n_x 2, n_y 2 (identity), n_a 2 (identity forward model).
  double tau_b = 0.1, kx_b = 0.5, ka_b = 0.1, piy_b = 100.0;
  G<2> mux_b = G<2>::Zero();
  Eigen::Vector2d a_b = Eigen::Vector2d::Zero();
  double F_t = 0, F_b = 0;
  Eigen::Vector2d down, up_b;

  HandPath() {
    Gv_t << 1, 0, -b_width / 2, 1, 0, b_width / 2;
    Gv_t /= r_wheel;
  }

  void step(const Eigen::Vector3d& eta, const G<1>& y_t, const G<2>& y_b) {
    // Top outputs.
    G<3> ex = shift(mux_t) + mux_t / tau_t;
    ex.col(0) -= eta / tau_t;
    const G<1> ey = y_t - Gy_t * mux_t;
    const G<2> ev = muv_t - Gv_t * mux_t;
    const G<3> xix = ex;  // pi_x = 1
    const G<1> xiy = piy_t * ey;
    const G<2> xiv = ev;  // pi_v = 1
    F_t = 0.5 *
          (ex.cwiseProduct(xix).sum() + ey.cwiseProduct(xiy).sum() + ev.cwiseProduct(xiv).sum());
    down = muv_t.col(0);
    // Bottom outputs.
    G<2> exb = shift(mux_b) + mux_b / tau_b;
    exb.col(0) -= down / tau_b;
    const G<2> eyb = y_b - mux_b;
    const G<2> xiyb = piy_b * eyb;
    F_b = 0.5 * (exb.squaredNorm() + eyb.cwiseProduct(xiyb).sum());
    up_b = -exb.col(0) / tau_b;
    // Top derivatives.
    const G<3> gx = shift_t(xix) + xix / tau_t - Gy_t.transpose() * xiy - Gv_t.transpose() * xiv;
    G<2> gv = xiv;
    gv.col(0) += c_coef * up_b;
    const G<3> dmux = shift(mux_t) - kx_t * gx;
    const G<2> dmuv = shift(muv_t) - kv_t * gv;
    // Bottom derivatives.
    const G<2> gxb = shift_t(exb) + exb / tau_b - xiyb;
    const G<2> dmuxb = shift(mux_b) - kx_b * gxb;
    Eigen::Vector2d da = -ka_b * xiyb.col(0);
    for (int i = 0; i < 2; ++i)
      if ((a_b[i] >= 1 && da[i] > 0) || (a_b[i] <= -1 && da[i] < 0)) da[i] = 0;
    mux_t += h * dmux;
    muv_t += h * dmuv;
    mux_b += h * dmuxb;
    a_b += h * da;
  }
  double checksum() const {
    return mux_t.sum() + muv_t.sum() + mux_b.sum() + a_b.sum() + F_t + up_b[0];
  }
  // State in the layer block's layout: [mu_x~ (order-major), mu_v~, a].
  Vector top_state() const {
    Vector x(3 * L + 2 * L);
    x << Eigen::Map<const Vector>(mux_t.data(), 3 * L),
        Eigen::Map<const Vector>(muv_t.data(), 2 * L);
    return x;
  }
  Vector bottom_state() const {
    Vector x(2 * L + 2);
    x << Eigen::Map<const Vector>(mux_b.data(), 2 * L), a_b;
    return x;
  }
};

// The same equations as HandPath with dynamic-size Eigen matrices (MatrixXd, sized
// once; no allocation in a step): isolates what dynamic sizes cost in Eigen.
struct HandDynPath {
  using M = Eigen::MatrixXd;
  int P;
  M Gy_t, Gv_t;
  double tau_t = 0.2, kx_t = 1.0, kv_t = 4.0, piy_t = 10.0;
  double tau_b = 0.1, kx_b = 0.5, ka_b = 0.1, piy_b = 100.0;
  M mux_t, muv_t, mux_b;
  Vector a_b = Vector::Zero(2), down = Vector::Zero(2), up_b = Vector::Zero(2),
         da = Vector::Zero(2);
  M ex, ey, ev, xiy, exb, eyb, xiyb, gx, gv, gxb, dmux, dmuv, dmuxb;  // workspace
  double F_t = 0, F_b = 0;

  explicit HandDynPath(int order) : P(order), Gy_t(1, 3), Gv_t(2, 3) {
    const int L = P + 1;
    Gy_t << 0, 0, 1;
    Gv_t << 1, 0, -b_width / 2, 1, 0, b_width / 2;
    Gv_t /= r_wheel;
    for (M* m : {&mux_t, &ex, &gx, &dmux}) *m = M::Zero(3, L);
    for (M* m : {&muv_t, &ev, &gv, &dmuv, &mux_b, &exb, &eyb, &xiyb, &gxb, &dmuxb})
      *m = M::Zero(2, L);
    for (M* m : {&ey, &xiy}) *m = M::Zero(1, L);
  }
  // out = D x~ - k g (shift with a zero highest order), out = D^T x~ + x~/tau.
  void shift_minus(const M& x, double k, const M& g, M& out) const {
    out.leftCols(P) = x.rightCols(P) - k * g.leftCols(P);
    out.col(P) = -k * g.col(P);
  }
  void shift_t_plus(const M& x, double tau, M& out) const {
    out.col(0) = x.col(0) / tau;
    out.rightCols(P) = x.leftCols(P) + x.rightCols(P) / tau;
  }

  void step(const Vector& eta, const M& y_t, const M& y_b) {
    // Top outputs.
    ex.leftCols(P) = mux_t.rightCols(P) + mux_t.leftCols(P) / tau_t;
    ex.col(P) = mux_t.col(P) / tau_t;
    ex.col(0) -= eta / tau_t;
    ey = y_t;
    ey.noalias() -= Gy_t * mux_t;
    ev = muv_t;
    ev.noalias() -= Gv_t * mux_t;
    xiy = piy_t * ey;  // pi_x = pi_v = 1: xi_x = ex, xi_v = ev
    F_t = 0.5 * (ex.squaredNorm() + ey.cwiseProduct(xiy).sum() + ev.squaredNorm());
    down = muv_t.col(0);
    // Bottom outputs.
    exb.leftCols(P) = mux_b.rightCols(P) + mux_b.leftCols(P) / tau_b;
    exb.col(P) = mux_b.col(P) / tau_b;
    exb.col(0) -= down / tau_b;
    eyb = y_b - mux_b;
    xiyb = piy_b * eyb;
    F_b = 0.5 * (exb.squaredNorm() + eyb.cwiseProduct(xiyb).sum());
    up_b = -exb.col(0) / tau_b;
    // Top derivatives.
    shift_t_plus(ex, tau_t, gx);
    gx.noalias() -= Gy_t.transpose() * xiy;
    gx.noalias() -= Gv_t.transpose() * ev;
    gv = ev;
    gv.col(0) += c_coef * up_b;
    shift_minus(mux_t, kx_t, gx, dmux);
    shift_minus(muv_t, kv_t, gv, dmuv);
    // Bottom derivatives.
    shift_t_plus(exb, tau_b, gxb);
    gxb -= xiyb;
    shift_minus(mux_b, kx_b, gxb, dmuxb);
    da = -ka_b * xiyb.col(0);
    for (int i = 0; i < 2; ++i)
      if ((a_b[i] >= 1 && da[i] > 0) || (a_b[i] <= -1 && da[i] < 0)) da[i] = 0;
    mux_t += h * dmux;
    muv_t += h * dmuv;
    mux_b += h * dmuxb;
    a_b += h * da;
  }
  double checksum() const {
    return mux_t.sum() + muv_t.sum() + mux_b.sum() + a_b.sum() + F_t + up_b[0];
  }
  Vector top_state() const {
    Vector x(mux_t.size() + muv_t.size());
    x << mux_t.reshaped(), muv_t.reshaped();
    return x;
  }
  Vector bottom_state() const {
    Vector x(mux_b.size() + 2);
    x << mux_b.reshaped(), a_b;
    return x;
  }
};

// FLOPs of one HandPath step, counted from its equations with L = P+1 orders: every
// +, -, *, / that the code asks for is 1 (including adding the zero column of a
// shift, as Eigen does it); negation, copies and comparisons are 0. Top (n_x 3,
// n_y 1, n_v 2): eps_x 6L+6 (3L div, 3L add, order 0: 3 div, 3 sub), eps_y 6L (G_y
// 1x3: 5 per order, 1 sub), eps_v 12L, xi_y L, F_t 12L; bottom (n_x 2, n_y 2):
// eps_x 4L+4, eps_y 2L, xi_y 2L, F_b 8L, up 2; top gradient 24L (D^T + /tau 6L,
// G_y^T 3L + 3L sub, G_v^T 9L + 3L sub), dF/dmu_v 4, flows 6L + 4L; bottom gradient
// 6L, flow 4L, action 2; Euler 14L + 4. Of these, 10L + 7 are divisions.
// Cross-checked by running this step once with an operation-counting scalar type
// in place of double (same Eigen expressions): 133, 244, 466, 799 at orders 0, 1, 3, 6.
long hand_flops(int P) {
  const long L = P + 1;
  return 111 * L + 22;
}
long hand_divisions(int P) {
  return 10 * (P + 1) + 7;
}

struct Stats {
  double median, lo, hi;
};
Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back()};
}

// CPU time of this thread, ns: on a shared machine, time spent preempted by other
// processes is not counted (wall-clock time was up to 2x noisier under load ~3.5).
double thread_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

template <class Step>
double ns_per_step(long steps, Step&& step) {
  const double t0 = thread_ns();
  for (long k = 0; k < steps; ++k) step(k);
  return (thread_ns() - t0) / static_cast<double>(steps);
}

// Scalar peak: 12 independent multiply-add chains c = c*m + a (2 FLOPs each per
// iteration), enough to cover the latency of the multiply and add units. Kept
// scalar: GCC may not vectorize this function (it would pack the chains in pairs).
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("no-tree-vectorize", "no-tree-slp-vectorize")))
#endif
double
scalar_chains(long iters, double m, double a) {
  double c0 = 1.00, c1 = 1.01, c2 = 1.02, c3 = 1.03, c4 = 1.04, c5 = 1.05;
  double c6 = 1.06, c7 = 1.07, c8 = 1.08, c9 = 1.09, c10 = 1.10, c11 = 1.11;
#if defined(__clang__)
#pragma clang loop vectorize(disable) interleave(disable)
#endif
  for (long k = 0; k < iters; ++k) {
    c0 = c0 * m + a, c1 = c1 * m + a, c2 = c2 * m + a, c3 = c3 * m + a;
    c4 = c4 * m + a, c5 = c5 * m + a, c6 = c6 * m + a, c7 = c7 * m + a;
    c8 = c8 * m + a, c9 = c9 * m + a, c10 = c10 * m + a, c11 = c11 * m + a;
  }
  return c0 + c1 + c2 + c3 + c4 + c5 + c6 + c7 + c8 + c9 + c10 + c11;
}
// The same with SSE2 packed pairs (mulpd/addpd): 12 chains of 2 doubles.
double packed_chains(long iters, double m, double a) {
  __m128d c[12];
  for (int i = 0; i < 12; ++i) c[i] = _mm_set_pd(1.0 + 0.01 * i, 1.005 + 0.01 * i);
  const __m128d mm = _mm_set1_pd(m), aa = _mm_set1_pd(a);
  for (long k = 0; k < iters; ++k)
    for (int i = 0; i < 12; ++i) c[i] = _mm_add_pd(_mm_mul_pd(c[i], mm), aa);
  __m128d s = c[0];
  for (int i = 1; i < 12; ++i) s = _mm_add_pd(s, c[i]);
  double out[2];
  _mm_storeu_pd(out, s);
  return out[0] + out[1];
}
// GFLOP/s of `f`, median (min-max) over repeats.
template <class F>
Stats gflops(F f, double flops_per_iter, int repeats, double& sink) {
  const long iters = 20'000'000;
  std::vector<double> g;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = thread_ns();
    sink += f(iters, 0.999999, 1e-6);
    g.push_back(flops_per_iter * static_cast<double>(iters) / (thread_ns() - t0));
  }
  return stats(g);
}

struct Row {
  int order;
  Stats block, func, dyn, fixed, ratio, ratio_dyn;
};

template <int P>
Row bench(long steps, int repeats) {
  // Inputs: a command and constant generalized observations.
  const Eigen::Vector3d eta(0.2, 0.0, 0.4);
  Eigen::Matrix<double, 1, P + 1> y_t = Eigen::Matrix<double, 1, P + 1>::Zero();
  Eigen::Matrix<double, 2, P + 1> y_b = Eigen::Matrix<double, 2, P + 1>::Zero();
  y_t(0, 0) = 0.35;
  y_b.col(0) << 0.8, 3.0;
  const Vector eta_v = eta, yt_v = Eigen::Map<const Vector>(y_t.data(), P + 1);
  const Vector yb_v = Eigen::Map<const Vector>(y_b.data(), 2 * (P + 1));
  const Eigen::MatrixXd yt_m = y_t, yb_m = y_b;

  // Same equations, same numbers: check before timing.
  {
    StackPath blocks(2, P, eta_v, yt_v, yb_v);
    FunctionPath functions(P);
    HandDynPath dyn(P);
    HandPath<P> hand;
    for (int k = 0; k < 2000; ++k) {
      blocks.step();
      functions.step(eta_v, yt_v, yb_v);
      dyn.step(eta_v, yt_m, yb_m);
      hand.step(eta, y_t, y_b);
    }
    const Vector top = hand.top_state(), bottom = hand.bottom_state();
    const double diff = std::max({(blocks.layers[0].x - top).cwiseAbs().maxCoeff(),
                                  (blocks.layers[1].x - bottom).cwiseAbs().maxCoeff(),
                                  (functions.xt - top).cwiseAbs().maxCoeff(),
                                  (functions.xb - bottom).cwiseAbs().maxCoeff(),
                                  (dyn.top_state() - top).cwiseAbs().maxCoeff(),
                                  (dyn.bottom_state() - bottom).cwiseAbs().maxCoeff()});
    if (!(diff < 1e-9)) {
      fmt::print(stderr, "bench_layer: order {}: the implementations disagree by {:.3g}\n", P,
                 diff);
      std::exit(1);
    }
  }

  std::vector<double> t_block, t_func, t_dyn, t_hand;
  double sink = 0;
  for (int rep = 0; rep < repeats; ++rep) {  // interleaved, so drifts hit all alike
    StackPath blocks(2, P, eta_v, yt_v, yb_v);
    FunctionPath functions(P);
    HandDynPath dyn(P);
    HandPath<P> hand;
    t_block.push_back(ns_per_step(steps, [&](long) { blocks.step(); }));
    t_func.push_back(ns_per_step(steps, [&](long) { functions.step(eta_v, yt_v, yb_v); }));
    t_dyn.push_back(ns_per_step(steps, [&](long) { dyn.step(eta_v, yt_m, yb_m); }));
    t_hand.push_back(ns_per_step(steps, [&](long) { hand.step(eta, y_t, y_b); }));
    sink += blocks.checksum() + functions.checksum() + dyn.checksum() + hand.checksum();
  }
  std::vector<double> ratios, ratios_dyn;
  for (int i = 0; i < repeats; ++i) {
    ratios.push_back(t_block[i] / t_hand[i]);
    ratios_dyn.push_back(t_dyn[i] / t_hand[i]);
  }
  if (sink == 12345.678) fmt::print(" ");  // keeps the work observable
  return {P,
          stats(t_block),
          stats(t_func),
          stats(t_dyn),
          stats(t_hand),
          stats(ratios),
          stats(ratios_dyn)};
}

std::string load_average() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  double a = 0, b = 0, c = 0;
  const bool ok = f && std::fscanf(f, "%lf %lf %lf", &a, &b, &c) == 3;
  if (f) std::fclose(f);
  return ok ? fmt::format("{:.2f}, {:.2f}, {:.2f}", a, b, c) : std::string("unknown");
}

std::string cell(const Stats& s, int decimals) {
  return decimals == 0 ? fmt::format("{:.0f} ({:.0f}-{:.0f})", s.median, s.lo, s.hi)
                       : fmt::format("{:.1f} ({:.1f}-{:.1f})", s.median, s.lo, s.hi);
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 15;
  const long steps = argc > 2 ? std::atol(argv[2]) : 200000;
  const long table_steps = argc > 3 ? std::atol(argv[3]) : 40000;
  fmt::print("## Active inference: one hierarchical two-layer step (bench_layer)\n\n");
  const std::string load_start = load_average();
  fmt::print(
      "The thesis' controller sizes (top n_x=3, n_y=1, n_v=2; bottom n_x=2, n_y=2, n_a=2). A step "
      "is both layers' outputs (top.down -> bottom.prior, bottom.up -> top.below), their "
      "derivatives and a forward Euler update of every state at 500 Hz: through the block API "
      "(two `layer` blocks, called as the engine calls them), through the shared functions of "
      "blocks/ai/layer_model.hpp without the block API, and as hand-written Eigen "
      "implementations of the same equations with dynamic sizes (MatrixXd, preallocated) and "
      "with fixed sizes, all in the same binary (checked to agree to 1e-9 before timing). ns "
      "per step of thread CPU time, median (min-max) over {} interleaved repeats of {} steps; "
      "ratios per repeat.\n\n",
      repeats, steps);
  const std::vector<Row> rows = {bench<3>(steps, repeats), bench<6>(steps, repeats)};
  fmt::print(
      "| order | block API | shared functions, no API | hand-written dynamic-size Eigen | "
      "hand-written fixed-size Eigen | block API / fixed-size | dynamic-size / fixed-size |\n");
  fmt::print("|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows)
    fmt::print("| {} | {} | {} | {} | {} | {} | {} |\n", r.order, cell(r.block, 0), cell(r.func, 0),
               cell(r.dyn, 0), cell(r.fixed, 0), cell(r.ratio, 1), cell(r.ratio_dyn, 1));
  fmt::print("\n");
  for (const Row& r : rows) {
    const double b = r.block.median, fn = r.func.median, d = r.dyn.median, f = r.fixed.median;
    fmt::print(
        "Order {}: the block API step takes {:.0f} ns, {:.1f}x the fixed-size hand-written code "
        "by the ratio of the medians (target 1.5). For these shapes the two layer blocks run "
        "compile-time-sized kernels (blocks/ai/layer_kernel.hpp, chosen when a block is built); "
        "the general path they replace for other shapes, the shared functions called without "
        "the block API, is {:.2f}x the fixed-size code, and the same hand-written equations "
        "with dynamic sizes (MatrixXd) {:.2f}x. The block API path also pays the block "
        "interface (virtual calls, contexts, the state outputs mu_x, mu_v, down and action "
        "written every step; the wired inputs are read in place, as in the engine) and the "
        "Euler update of its dynamic-size state vectors. A two-layer step through the "
        "block API is {:.2f} us, {:.3f} % of one core at the thesis' 500 Hz loop.\n\n",
        r.order, b, b / f, fn / f, d / f, b / 1000, b * 500 / 1e9 * 100);
  }

  // FLOPs of the hand-written step against the scalar peak of this core.
  double sink = 0;
  const Stats scalar = gflops(scalar_chains, 24.0, 7, sink);
  const Stats packed = gflops(packed_chains, 48.0, 7, sink);
  fmt::print(
      "Arithmetic: one hand-written step is 111(P+1) + 22 FLOPs at order P, counted from its "
      "equations (every +, -, *, / the code asks for, adding zeros of the shift included; "
      "negations and copies not; cross-checked with an operation-counting scalar type), of "
      "which 10(P+1) + 7 are divisions. Peak of this core, "
      "measured in the same binary with 12 independent multiply-add chains (c = c*m + a): "
      "scalar {:.1f} GFLOP/s ({:.1f}-{:.1f}), SSE2 packed pairs {:.1f} GFLOP/s ({:.1f}-{:.1f}). "
      "The build has no -march flag, so this is the baseline x86-64 ISA: SSE2, which has no "
      "FMA instruction (multiply and add are separate mulsd/addsd, mulpd/addpd). Thread CPU "
      "time, median (min-max) of 7 runs of 20M iterations.\n\n",
      scalar.median, scalar.lo, scalar.hi, packed.median, packed.lo, packed.hi);
  fmt::print(
      "| order | FLOPs per step (divisions) | hand-written fixed-size GFLOP/s | of scalar peak | "
      "of SSE2 packed peak | block API GFLOP/s | of scalar peak |\n");
  fmt::print("|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    const double f = static_cast<double>(hand_flops(r.order));
    fmt::print("| {} | {} ({}) | {:.2f} | {:.0f} % | {:.0f} % | {:.2f} | {:.0f} % |\n", r.order,
               hand_flops(r.order), hand_divisions(r.order), f / r.fixed.median,
               100 * f / r.fixed.median / scalar.median, 100 * f / r.fixed.median / packed.median,
               f / r.block.median, 100 * f / r.block.median / scalar.median);
  }
  fmt::print("\n");

  // Scaling: stacks of 1..8 layers through the block API at orders 0..6.
  constexpr int max_layers = 8;
  const int table_repeats = 7;
  std::vector<std::vector<std::vector<double>>> runs(max_layers + 1,
                                                     std::vector<std::vector<double>>(7));
  bool all_finite = true;
  for (int rep = 0; rep < table_repeats; ++rep)  // repeats outermost: a disturbance hits
    for (int L = 1; L <= max_layers; ++L)        // different cells in different repeats
      for (int P = 0; P <= 6; ++P) {
        Vector eta = Vector::Zero(3), y_top = Vector::Zero(P + 1),
               y_bot = Vector::Zero(2 * (P + 1));
        eta << 0.2, 0.0, 0.4;
        y_top[0] = 0.35;
        y_bot.head(2) << 0.8, 3.0;
        StackPath stack(L, P, eta, y_top, y_bot);
        runs[L][P].push_back(ns_per_step(table_steps, [&](long) { stack.step(); }));
        sink += stack.checksum();
        all_finite = all_finite && stack.finite();
      }
  std::vector<std::vector<double>> ns(max_layers + 1, std::vector<double>(7, 0.0));
  for (int L = 1; L <= max_layers; ++L)
    for (int P = 0; P <= 6; ++P) ns[L][P] = stats(runs[L][P]).median;
  fmt::print(
      "Scaling: a stack of L layers through the block API, stacked as in the thesis (layer h's "
      "down -> layer h-1's prior, h-1's up -> h's below): L = 1 is the bottom layer alone "
      "(n_x=2, n_y=2, n_a=2), L = 2 the thesis' controller, each further layer sits on top "
      "and is like the thesis' top (n_x=3, n_y=1) with n_v=3 (G_v = I). ns per step (outputs, "
      "derivatives, Euler update of every layer), median of {} interleaved runs of {} "
      "steps{}.\n\n",
      table_repeats, table_steps, all_finite ? "" : " (WARNING: some state went non-finite)");
  fmt::print("| layers L |");
  for (int P = 0; P <= 6; ++P) fmt::print(" order {} |", P);
  fmt::print("\n|---:|");
  for (int P = 0; P <= 6; ++P) fmt::print("---:|");
  fmt::print("\n");
  for (int L = 1; L <= max_layers; ++L) {
    fmt::print("| {} |", L);
    for (int P = 0; P <= 6; ++P) fmt::print(" {:.0f} |", ns[L][P]);
    fmt::print("\n");
  }
  // Least-squares line ns = a + b L over L = 2..8 (identical layers added), per order.
  fmt::print("\nFit ns = a + b L over L = 2..{} (every added layer the same), per order:\n\n",
             max_layers);
  fmt::print("| order | b: ns per added layer | a | largest deviation from the line |\n");
  fmt::print("|---:|---:|---:|---:|\n");
  double worst = 0;
  for (int P = 0; P <= 6; ++P) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const int n = max_layers - 1;
    for (int L = 2; L <= max_layers; ++L) {
      sx += L, sy += ns[L][P], sxx += L * L, sxy += L * ns[L][P];
    }
    const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx), a = (sy - b * sx) / n;
    double dev = 0;
    for (int L = 2; L <= max_layers; ++L)
      dev = std::max(dev, std::abs(ns[L][P] - (a + b * L)) / ns[L][P]);
    worst = std::max(worst, dev);
    fmt::print("| {} | {:.1f} | {:.1f} | {:.1f} % |\n", P, b, a, 100 * dev);
  }
  fmt::print(
      "\nCost grows {} in L: every point of L = 2..{} lies within {:.1f} % of its order's "
      "line.\n\n",
      worst < 0.10 ? "linearly" : "not quite linearly", max_layers, 100 * worst);
  fmt::print(
      "Load average (1, 5, 15 min) at the start: {}; at the end: {} (the machine may be "
      "shared: compare columns of one run, not runs).\n\n",
      load_start, load_average());
  if (sink == 12345.678) fmt::print(" ");
  return 0;
}
