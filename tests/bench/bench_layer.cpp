// Benchmark: one step of the thesis' hierarchical two-layer controller (top n_x=3,
// n_y=1, n_v=2; bottom n_x=2, n_y=2, n_a=2) through the block API (two `layer`
// blocks called as the engine calls them), against a hand-written fixed-size
// Eigen implementation of the same equations. A step is: outputs of both layers
// (wired top.down -> bottom.prior, bottom.up -> top.below), their derivatives,
// and a forward Euler update of every state (the thesis' 500 Hz loop).
// A third column calls the shared pure functions directly (no block API).
// Prints a table of medians and spread over repeats, and the ratio.
//
//   build-*/tests/bench/bench_layer [repeats (default 15)] [steps (default 200000)]
// Prints a Markdown section (scripts/bench.sh assembles docs/PERFORMANCE.md).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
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
// The block API path: two Layer blocks with hand-made contexts.
struct BlockPath {
  struct Slot {
    std::unique_ptr<Layer> block;
    std::vector<Vector> u, y;
    std::vector<const Vector*> ptrs;
    Vector x, dx;
    Context context() const {
      return Context{0.0, std::span<const Vector* const>(ptrs.data(), ptrs.size()),
                     ConstVecMap(x.data(), x.size()), ConstVecMap(nullptr, 0)};
    }
  };
  Slot top, bottom;

  static Slot make(Params p) {
    Slot s;
    s.block = std::make_unique<Layer>(p);
    for (const auto& port : s.block->inputs()) s.u.push_back(Vector::Zero(port.size));
    for (const auto& port : s.block->outputs()) s.y.push_back(Vector::Zero(port.size));
    for (const auto& u : s.u) s.ptrs.push_back(&u);
    s.x = Vector::Zero(s.block->continuous_state_size());
    s.dx = s.x;
    s.block->initial_state(VecMap(s.x.data(), s.x.size()), VecMap(nullptr, 0));
    return s;
  }
  explicit BlockPath(int order)
      : top(make(top_params(order))), bottom(make(bottom_params(order))) {}

  void step(const Vector& eta, const Vector& y_top, const Vector& y_bottom) {
    top.u[0] = eta;
    top.u[1] = y_top;
    bottom.u[1] = y_bottom;
    top.block->output(top.context(), top.y);
    bottom.u[0] = top.y[2];  // top.down -> bottom.prior
    bottom.block->output(bottom.context(), bottom.y);
    top.u[2] = bottom.y[3];  // bottom.up -> top.below
    top.block->derivatives(top.context(), VecMap(top.dx.data(), top.dx.size()));
    bottom.block->derivatives(bottom.context(), VecMap(bottom.dx.data(), bottom.dx.size()));
    top.x += h * top.dx;
    bottom.x += h * bottom.dx;
  }
  double checksum() const { return top.x.sum() + bottom.x.sum() + top.y[3][0] + bottom.y[2][0]; }
};

// ---------------------------------------------------------------------------
// The shared pure functions (blocks/ai/layer_model.hpp) called directly, without
// the block interface: separates the cost of dynamic sizes from that of the API.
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
    layer_rhs(mt, xt, eta, y_top, up, wt, dxt);
    layer_rhs(mb, xb, down, y_bottom, empty, wb, dxb);
    xt += h * dxt;
    xb += h * dxb;
  }
  double checksum() const { return xt.sum() + xb.sum() + F_t + F_b; }
};

// ---------------------------------------------------------------------------
// The hand-written path: the same equations with fixed-size matrices whose
// columns are the orders (DESIGN.md §4).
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

struct Stats {
  double median, lo, hi;
};
Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back()};
}

template <class Step>
double ns_per_step(long steps, Step&& step) {
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) step(k);
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(steps);
}

template <int P>
void bench(long steps, int repeats) {
  // Inputs: a command and slowly varying generalized observations.
  const Eigen::Vector3d eta(0.2, 0.0, 0.4);
  Eigen::Matrix<double, 1, P + 1> y_t = Eigen::Matrix<double, 1, P + 1>::Zero();
  Eigen::Matrix<double, 2, P + 1> y_b = Eigen::Matrix<double, 2, P + 1>::Zero();
  y_t(0, 0) = 0.35;
  y_b.col(0) << 0.8, 3.0;
  const Vector eta_v = eta, yt_v = Eigen::Map<const Vector>(y_t.data(), P + 1);
  const Vector yb_v = Eigen::Map<const Vector>(y_b.data(), 2 * (P + 1));

  // Same equations, same numbers: check before timing.
  {
    BlockPath blocks(P);
    FunctionPath functions(P);
    HandPath<P> hand;
    for (int k = 0; k < 2000; ++k) {
      blocks.step(eta_v, yt_v, yb_v);
      functions.step(eta_v, yt_v, yb_v);
      hand.step(eta, y_t, y_b);
    }
    const double diff = std::max({(blocks.top.x - hand.top_state()).cwiseAbs().maxCoeff(),
                                  (blocks.bottom.x - hand.bottom_state()).cwiseAbs().maxCoeff(),
                                  (functions.xt - hand.top_state()).cwiseAbs().maxCoeff(),
                                  (functions.xb - hand.bottom_state()).cwiseAbs().maxCoeff()});
    if (!(diff < 1e-9)) {
      fmt::print(stderr, "bench_layer: order {}: the implementations disagree by {:.3g}\n", P,
                 diff);
      std::exit(1);
    }
  }

  std::vector<double> t_block, t_func, t_hand;
  double sink = 0;
  for (int rep = 0; rep < repeats; ++rep) {  // interleaved, so drifts hit all three alike
    BlockPath blocks(P);
    FunctionPath functions(P);
    HandPath<P> hand;
    t_block.push_back(ns_per_step(steps, [&](long) { blocks.step(eta_v, yt_v, yb_v); }));
    t_func.push_back(ns_per_step(steps, [&](long) { functions.step(eta_v, yt_v, yb_v); }));
    t_hand.push_back(ns_per_step(steps, [&](long) { hand.step(eta, y_t, y_b); }));
    sink += blocks.checksum() + functions.checksum() + hand.checksum();
  }
  const Stats b = stats(t_block), fn = stats(t_func), f = stats(t_hand);
  std::vector<double> ratios;
  for (int i = 0; i < repeats; ++i) ratios.push_back(t_block[i] / t_hand[i]);
  const Stats q = stats(ratios);
  fmt::print(
      "| {} | {:.0f} ({:.0f}-{:.0f}) | {:.0f} ({:.0f}-{:.0f}) | {:.0f} ({:.0f}-{:.0f}) | "
      "{:.1f} ({:.1f}-{:.1f}) |\n",
      P, b.median, b.lo, b.hi, fn.median, fn.lo, fn.hi, f.median, f.lo, f.hi, q.median, q.lo, q.hi);
  if (sink == 12345.678) fmt::print(" ");  // keeps the work observable
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 15;
  const long steps = argc > 2 ? std::atol(argv[2]) : 200000;
  fmt::print("## Active inference: one hierarchical two-layer step (bench_layer)\n\n");
  fmt::print(
      "The thesis' controller sizes (top n_x=3, n_y=1, n_v=2; bottom n_x=2, n_y=2, n_a=2). A step "
      "is both layers' outputs (top.down -> bottom.prior, bottom.up -> top.below), their "
      "derivatives and a forward Euler update of every state at 500 Hz: through the block API "
      "(two `layer` blocks, called as the engine calls them), through the shared functions of "
      "blocks/ai/layer_model.hpp without the block API, and as a hand-written fixed-size Eigen "
      "implementation of the same equations in the same binary (checked to agree to 1e-9 before "
      "timing). ns per step, median (min-max) over {} repeats of {} steps.\n\n",
      repeats, steps);
  fmt::print(
      "| order | block API | shared functions, no API | hand-written fixed-size Eigen | "
      "ratio block API / hand-written |\n");
  fmt::print("|---:|---:|---:|---:|---:|\n");
  bench<3>(steps, repeats);
  bench<6>(steps, repeats);
  fmt::print("\n");
  return 0;
}
