// The layer block's compile-time-sized kernels (blocks/ai/layer_kernel.hpp) against
// the general path (layer_model.hpp) they replace: same numbers bit for bit, for
// every specialised shape, at random states, inputs and parameters.
#include <catch2/catch.hpp>
#include <cstring>
#include <limits>
#include <random>

#include "blocks/ai/layer.hpp"
#include "blocks/ai/layer_kernel.hpp"
#include "tests/ai/fixture.hpp"

using namespace aidrive;
using namespace aidrive::test;

namespace {

// A layer of this shape with random parameters: precisions per element, random maps,
// rates and bounds; `sign_model` adds dy_dv (needs n_y and n_v), `causes` the input causes.
Params random_layer(const LayerShape& s, std::mt19937& rng, bool sign_model, bool causes) {
  std::uniform_real_distribution<double> pos(0.05, 2.0);
  const int L = s.order + 1;
  Params p = make_params("layer", {{"n_x", num(s.n_x)},
                                   {"order", num(s.order)},
                                   {"tau", num(pos(rng))},
                                   {"kappa_x", num(pos(rng))},
                                   {"pi_x", vec(random_vector(rng, s.n_x * L, 0.1, 3.0))},
                                   {"rate", num(500)}});
  if (s.n_y > 0) {
    p.set("G_y", mat(random_matrix(rng, s.n_y, s.n_x)));
    p.set("pi_y", vec(random_vector(rng, s.n_y * L, 0.1, 3.0)));
  }
  if (s.n_v > 0) {
    p.set("G_v", mat(random_matrix(rng, s.n_v, s.n_x)));
    p.set("pi_v", vec(random_vector(rng, s.n_v * L, 0.1, 3.0)));
    p.set("kappa_v", num(pos(rng)));
    p.set("c", num(pos(rng)));
    if (sign_model && s.n_y > 0) p.set("dy_dv", mat(random_matrix(rng, s.n_y, s.n_v)));
  }
  if (s.n_a > 0) {
    p.set("dy_da", mat(random_matrix(rng, s.n_y, s.n_a)));
    p.set("kappa_a", num(pos(rng)));
    p.set("a_min", vec(random_vector(rng, s.n_a, -0.6, -0.1)));
    p.set("a_max", vec(random_vector(rng, s.n_a, 0.1, 0.6)));
  }
  if (causes) p.set("external_causes", Value::boolean(true));
  return p;
}

// Same bits (also the sign of zero), else the largest difference for the message.
bool same_bits(const double* a, const double* b, int n, double& diff) {
  diff = 0;
  for (int i = 0; i < n; ++i) diff = std::max(diff, std::abs(a[i] - b[i]));
  // An empty vector (n_v = 0: mu_v) may have no storage: memcmp must not see its null.
  return n == 0 || std::memcmp(a, b, sizeof(double) * static_cast<std::size_t>(n)) == 0;
}
#define CHECK_SAME(a, b, n)                       \
  do {                                            \
    double diff_ = 0;                             \
    const bool same_ = same_bits(a, b, n, diff_); \
    INFO(#a << ": largest difference " << diff_); \
    CHECK(same_);                                 \
  } while (false)

struct Run {
  Vector mu_x, mu_v, down, action, up, dx, next;
  double F = 0;
  Run(const LayerModel& m, int n)
      : mu_x(m.len(m.n_x)),
        mu_v(m.len(m.n_v)),
        down(m.n_v),
        action(m.n_a),
        up(m.n_x),
        dx(n),
        next(n) {}
  LayerOutputs outputs() {
    return {mu_x.data(), mu_v.data(), down.data(), action.data(), &F, up.data()};
  }
};

}  // namespace

TEST_CASE("each compile-time-sized layer kernel gives the general path's numbers bit for bit",
          "[ai][layer][kernel]") {
  std::mt19937 rng(2026);
  for (const LayerShape& s : compile_time_shapes()) {
    for (int variant = 0; variant < 3; ++variant) {
      const bool sign_model = variant == 1, causes = variant == 2;
      if (sign_model && (s.n_y == 0 || s.n_v == 0)) continue;
      const LayerModel m = parse_layer_model(random_layer(s, rng, sign_model, causes));
      LayerWork w_fixed(m), w_general(m);
      auto fixed = make_layer_kernel(m, w_fixed);
      auto general = make_general_layer_kernel(m, w_general);
      INFO("shape " << fixed->name() << ", variant " << variant);
      REQUIRE(fixed->compile_time_sized());
      REQUIRE_FALSE(general->compile_time_sized());
      const int lx = m.len(m.n_x), lv = m.len(m.n_v), ly = m.len(m.n_y), n = lx + lv + m.n_a;
      for (int trial = 0; trial < 40; ++trial) {
        // Actions often beyond their bounds and on them, where the flow is held.
        Vector x = random_vector(rng, n, -2.0, 2.0);
        if (m.n_a > 0 && trial % 4 == 1) x.tail(m.n_a) = m.a_max;
        if (m.n_a > 0 && trial % 4 == 2) x.tail(m.n_a) = m.a_min;
        const Vector eta = random_vector(rng, m.n_x, -2.0, 2.0), y = random_vector(rng, ly),
                     below = random_vector(rng, m.n_v), cause = random_vector(rng, lx);
        Run a(m, n), b(m, n);
        const double* yp = ly > 0 ? y.data() : nullptr;
        fixed->output(x.data(), eta.data(), yp, a.outputs());
        general->output(x.data(), eta.data(), yp, b.outputs());
        CHECK_SAME(a.mu_x.data(), b.mu_x.data(), lx);
        CHECK_SAME(a.mu_v.data(), b.mu_v.data(), lv);
        CHECK_SAME(a.down.data(), b.down.data(), m.n_v);
        CHECK_SAME(a.action.data(), b.action.data(), m.n_a);
        CHECK_SAME(a.up.data(), b.up.data(), m.n_x);
        CHECK_SAME(&a.F, &b.F, 1);
        CHECK_SAME(w_fixed.xi_x.data(), w_general.xi_x.data(), lx);
        CHECK_SAME(w_fixed.xi_y.data(), w_general.xi_y.data(), ly);
        CHECK_SAME(w_fixed.xi_v.data(), w_general.xi_v.data(), lv);
        const double* bp = m.n_v > 0 ? below.data() : nullptr;
        const double* cp = causes ? cause.data() : nullptr;
        fixed->flow(x.data(), bp, cp, a.dx.data());
        general->flow(x.data(), bp, cp, b.dx.data());
        CHECK_SAME(a.dx.data(), b.dx.data(), n);
        CHECK_SAME(w_fixed.dF_dmu_x.data(), w_general.dF_dmu_x.data(), lx);
        a.next = x, b.next = x;
        fixed->euler(a.dx.data(), a.next.data());
        general->euler(b.dx.data(), b.next.data());
        CHECK_SAME(a.next.data(), b.next.data(), n);
        // errors() alone leaves what output() left.
        const Vector xi_x = w_fixed.xi_x;
        fixed->errors(x.data(), eta.data(), yp);
        CHECK_SAME(w_fixed.xi_x.data(), xi_x.data(), lx);
      }
    }
  }
}

TEST_CASE("a layer block takes a compile-time-sized kernel only for a linear model of a listed shape",
          "[ai][layer][kernel]") {
  std::mt19937 rng(7);
  for (const LayerShape& s : compile_time_shapes()) {
    Layer block(random_layer(s, rng, false, false));
    INFO("n_x " << s.n_x << " n_y " << s.n_y << " n_v " << s.n_v << " n_a " << s.n_a
                << " order " << s.order);
    CHECK(block.kernel().compile_time_sized());
  }
  // Another order, another size: the general path.
  LayerShape other = compile_time_shapes().front();
  other.order = 1;
  CHECK_FALSE(Layer(random_layer(other, rng, false, false)).kernel().compile_time_sized());
  other = compile_time_shapes().front();
  other.n_x = 4;
  CHECK_FALSE(Layer(random_layer(other, rng, false, false)).kernel().compile_time_sized());
  // The thesis' bottom layer with a nonlinear observation map: the general path.
  const Params p = make_params("layer", {{"n_x", num(2)},
                                         {"order", num(3)},
                                         {"g_y", Value::strings({"mu[0]", "sin(mu[1])"})},
                                         {"n_a", num(2)}});
  CHECK_FALSE(Layer(p).kernel().compile_time_sized());
}
