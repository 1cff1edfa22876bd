// The math of generalized coordinates: the shift operator, the errors written
// out order by order, and every analytic gradient against a central finite
// difference of its free energy, for random states and precisions, orders 0..6.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <functional>

#include "blocks/ai/generalized.hpp"
#include "blocks/ai/layer_model.hpp"
#include "tests/ai/fixture.hpp"

using namespace aidrive;
using aidrive::test::central_difference;
using aidrive::test::random_matrix;
using aidrive::test::random_vector;
using aidrive::test::relative_error;

namespace {

// A layer model with every part, random maps and non-identity precisions.
LayerModel random_model(std::mt19937& rng, int order, int n_x, int n_y, int n_v, int n_a) {
  LayerModel m;
  m.n_x = n_x;
  m.order = order;
  m.n_y = n_y;
  m.n_v = n_v;
  m.n_a = n_a;
  m.tau = 0.7;
  m.c = 0.3;
  m.G_y = random_matrix(rng, n_y, n_x);
  m.G_v = random_matrix(rng, n_v, n_x);
  m.dy_da = random_matrix(rng, n_y, n_a);
  m.dy_dv = n_v > 0 && n_y > 0 ? random_matrix(rng, n_y, n_v) : Eigen::MatrixXd();
  m.pi_x = random_vector(rng, m.len(n_x), 0.2, 5.0);
  m.pi_y = random_vector(rng, m.len(n_y), 0.2, 5.0);
  m.pi_v = random_vector(rng, m.len(n_v), 0.2, 5.0);
  return m;
}

double F_of(const LayerModel& m, const Eigen::VectorXd& mu_x, const Eigen::VectorXd& mu_v,
            const Eigen::VectorXd& eta, const Eigen::VectorXd& y) {
  LayerWork w(m);
  layer_errors(m, mu_x, mu_v, eta, y, w);
  return layer_free_energy(m, w);
}

}  // namespace

TEST_CASE("the shift operator moves every order up by one and drops the highest", "[ai][math]") {
  std::mt19937 rng(1);
  for (int order = 0; order <= max_embedding_order; ++order) {
    const int n = 3;
    const Eigen::VectorXd x = random_vector(rng, n * (order + 1));
    Eigen::VectorXd Dx(x.size()), DTx(x.size());
    gc::shift(x, n, Dx);
    gc::shift_transpose(x, n, DTx);
    const Eigen::MatrixXd D = gc::shift_matrix(n, order);
    CHECK((D * x - Dx).norm() == 0.0);
    CHECK((D.transpose() * x - DTx).norm() == 0.0);
    // D = superdiagonal ones ⊗ I_n (eq. 2.6), built independently as a Kronecker product.
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n * (order + 1), n * (order + 1));
    for (int k = 0; k < order; ++k)
      for (int j = 0; j < n; ++j) K(k * n + j, (k + 1) * n + j) = 1.0;
    CHECK(D == K);
  }
}

TEST_CASE("prediction errors follow eq. 4.8, 4.9 and 5.2 order by order", "[ai][math]") {
  std::mt19937 rng(2);
  for (int order = 0; order <= max_embedding_order; ++order) {
    const LayerModel m = random_model(rng, order, 3, 2, 2, 2);
    const Eigen::VectorXd mu_x = random_vector(rng, m.len(3)), mu_v = random_vector(rng, m.len(2));
    const Eigen::VectorXd eta = random_vector(rng, 3), y = random_vector(rng, m.len(2));
    LayerWork w(m);
    layer_errors(m, mu_x, mu_v, eta, y, w);
    double F = 0;
    for (int i = 0; i <= order; ++i) {
      const Eigen::VectorXd mx = mu_x.segment(i * 3, 3);
      const Eigen::VectorXd next =
          i < order ? Eigen::VectorXd(mu_x.segment((i + 1) * 3, 3)) : Eigen::VectorXd::Zero(3);
      // eq. 4.9: eps_x = mu_x' - (eta - mu_x)/tau; eps_x^(i) = mu_x^(i+1) + mu_x^(i)/tau.
      const Eigen::VectorXd ex =
          i == 0 ? Eigen::VectorXd(next - (eta - mx) / m.tau) : Eigen::VectorXd(next + mx / m.tau);
      const Eigen::VectorXd ey = y.segment(i * 2, 2) - m.G_y * mx;     // eq. 4.8
      const Eigen::VectorXd ev = mu_v.segment(i * 2, 2) - m.G_v * mx;  // eq. 5.2
      CHECK((w.eps_x.segment(i * 3, 3) - ex).norm() < 1e-14);
      CHECK((w.eps_y.segment(i * 2, 2) - ey).norm() < 1e-14);
      CHECK((w.eps_v.segment(i * 2, 2) - ev).norm() < 1e-14);
      // eq. 5.1 with Pi^(i) = diag of this order's precisions.
      F += 0.5 * (ex.dot(m.pi_x.segment(i * 3, 3).asDiagonal() * ex) +
                  ey.dot(m.pi_y.segment(i * 2, 2).asDiagonal() * ey) +
                  ev.dot(m.pi_v.segment(i * 2, 2).asDiagonal() * ev));
    }
    CHECK(layer_free_energy(m, w) == Approx(F).epsilon(1e-13));
  }
}

TEST_CASE("dF/dmu_x equals a central difference of F for orders 0 to 6", "[ai][math][gradient]") {
  std::mt19937 rng(3);
  for (int order = 0; order <= max_embedding_order; ++order) {
    for (int trial = 0; trial < 3; ++trial) {
      const LayerModel m = random_model(rng, order, 3, 2, 2, 2);
      const Eigen::VectorXd mu_x = random_vector(rng, m.len(3)),
                            mu_v = random_vector(rng, m.len(2));
      const Eigen::VectorXd eta = random_vector(rng, 3), y = random_vector(rng, m.len(2));
      LayerWork w(m);
      layer_errors(m, mu_x, mu_v, eta, y, w);
      layer_dF_dmu_x(m, w, w.dF_dmu_x);
      const Eigen::VectorXd numeric = central_difference(
          [&](const Eigen::VectorXd& x) { return F_of(m, x, mu_v, eta, y); }, mu_x);
      INFO(fmt::format("order {} trial {}", order, trial));
      CHECK(relative_error(w.dF_dmu_x, numeric) < 1e-6);
    }
  }
}

TEST_CASE(
    "dF/dmu_v with c and the message from below equals a central difference of "
    "F_h + c F_{h-1}",
    "[ai][math][gradient]") {
  std::mt19937 rng(4);
  for (int order = 0; order <= max_embedding_order; ++order) {
    for (bool sign_model : {false, true}) {
      LayerModel top = random_model(rng, order, 3, 2, 2, 0);
      if (!sign_model) top.dy_dv.resize(0, 0);
      const LayerModel bottom = random_model(rng, order, 2, 2, 0, 2);  // n_x = top's n_v
      const Eigen::VectorXd mu_x = random_vector(rng, top.len(3));
      const Eigen::VectorXd mu_v = random_vector(rng, top.len(2));
      const Eigen::VectorXd eta = random_vector(rng, 3), y0 = random_vector(rng, top.len(2));
      const Eigen::VectorXd bottom_mu_x = random_vector(rng, bottom.len(2));
      const Eigen::VectorXd bottom_y = random_vector(rng, bottom.len(2));
      // The sign model as a forward model: y moves with mu_v as (I ⊗ dy_dv) (eq. 5.18).
      auto y_of = [&](const Eigen::VectorXd& v) {
        Eigen::VectorXd y = y0;
        if (top.has_dy_dv()) {
          Eigen::VectorXd dy(y.size());
          gc::per_order(top.dy_dv, v - mu_v, dy);
          y += dy;
        }
        return y;
      };
      auto total = [&](const Eigen::VectorXd& v) {
        const Eigen::VectorXd down = v.head(2);  // the prior handed to the layer below
        return F_of(top, mu_x, v, eta, y_of(v)) +
               top.c * F_of(bottom, bottom_mu_x, Eigen::VectorXd(), down, bottom_y);
      };
      LayerWork bw(bottom);
      layer_errors(bottom, bottom_mu_x, Eigen::VectorXd(), mu_v.head(2), bottom_y, bw);
      layer_up(bottom, bw, bw.up);  // the message from below
      LayerWork w(top);
      layer_errors(top, mu_x, mu_v, eta, y0, w);
      layer_dF_dmu_v(top, w, bw.up, w.dF_dmu_v);
      INFO(fmt::format("order {} sign model {}", order, sign_model));
      CHECK(relative_error(w.dF_dmu_v, central_difference(total, mu_v)) < 1e-6);
    }
  }
}

TEST_CASE("dF/da through the forward model on order 0 equals a central difference of F",
          "[ai][math][gradient]") {
  std::mt19937 rng(5);
  for (int order = 0; order <= max_embedding_order; ++order) {
    const LayerModel m = random_model(rng, order, 2, 3, 0, 2);
    const Eigen::VectorXd mu_x = random_vector(rng, m.len(2)), eta = random_vector(rng, 2);
    const Eigen::VectorXd y0 = random_vector(rng, m.len(3)), a0 = random_vector(rng, 2);
    // The forward model: y^(0) = y0^(0) + dy/da (a - a0); higher orders unaffected (ch. 9.1).
    auto F_a = [&](const Eigen::VectorXd& a) {
      Eigen::VectorXd y = y0;
      y.head(3) += m.dy_da * (a - a0);
      return F_of(m, mu_x, Eigen::VectorXd(), eta, y);
    };
    LayerWork w(m);
    layer_errors(m, mu_x, Eigen::VectorXd(), eta, y0, w);
    layer_dF_da(m, w, w.dF_da);
    INFO("order " << order);
    CHECK(relative_error(w.dF_da, central_difference(F_a, a0)) < 1e-6);
  }
}

TEST_CASE("the message up equals a central difference of F with respect to the prior",
          "[ai][math][gradient]") {
  std::mt19937 rng(6);
  for (int order = 0; order <= max_embedding_order; ++order) {
    const LayerModel m = random_model(rng, order, 3, 2, 2, 0);
    const Eigen::VectorXd mu_x = random_vector(rng, m.len(3)), mu_v = random_vector(rng, m.len(2));
    const Eigen::VectorXd eta = random_vector(rng, 3), y = random_vector(rng, m.len(2));
    LayerWork w(m);
    layer_errors(m, mu_x, mu_v, eta, y, w);
    layer_up(m, w, w.up);
    const Eigen::VectorXd numeric = central_difference(
        [&](const Eigen::VectorXd& e) { return F_of(m, mu_x, mu_v, e, y); }, eta);
    INFO("order " << order);
    CHECK(relative_error(w.up, numeric) < 1e-6);
  }
}

TEST_CASE("the belief flow is D mu minus kappa times the gradient, and actions stop at a bound",
          "[ai][math]") {
  std::mt19937 rng(7);
  LayerModel m = random_model(rng, 3, 2, 2, 2, 2);
  m.kappa_x = 0.5;
  m.kappa_v = 2.0;
  m.kappa_a = 0.1;
  m.a_min = Eigen::VectorXd::Constant(2, -1.0);
  m.a_max = Eigen::VectorXd::Constant(2, 1.0);
  const int lx = m.len(2), lv = m.len(2);
  Eigen::VectorXd x = random_vector(rng, lx + lv + 2, -0.5, 0.5);
  const Eigen::VectorXd eta = random_vector(rng, 2), y = random_vector(rng, m.len(2));
  const Eigen::VectorXd below = random_vector(rng, 2);
  LayerWork w(m);
  Eigen::VectorXd dx(x.size());
  layer_rhs(m, x, eta, y, below, w, dx);
  Eigen::VectorXd expect_x = gc::shift_matrix(2, 3) * x.head(lx) - m.kappa_x * w.dF_dmu_x;
  Eigen::VectorXd expect_v = gc::shift_matrix(2, 3) * x.segment(lx, lv) - m.kappa_v * w.dF_dmu_v;
  CHECK((dx.head(lx) - expect_x).norm() < 1e-14);
  CHECK((dx.segment(lx, lv) - expect_v).norm() < 1e-14);
  CHECK((dx.tail(2) + m.kappa_a * w.dF_da).norm() < 1e-14);
  // The bound rule, stated independently: the action stays in [a_min, a_max], so on
  // the upper bound its rate is min(free rate, 0), on the lower bound max(free rate, 0),
  // inside the free rate. Each action is put inside, on its upper and on its lower bound,
  // with the observations as given and negated (which negates eps_y and so the free
  // rate), so every bound meets a rate that leaves it and one that goes back.
  const double inside[2] = {x[lx + lv], x[lx + lv + 1]};
  int leaving = 0, returning = 0;
  for (const double sign : {1.0, -1.0}) {
    Eigen::VectorXd xs = x;
    xs.head(lx + lv) *= sign;
    const Eigen::VectorXd ys = sign * y;
    const Eigen::VectorXd etas = sign * eta, belows = sign * below;
    Eigen::VectorXd free_rate(xs.size());
    layer_rhs(m, xs, etas, ys, belows, w, free_rate);
    for (int where = 0; where < 3; ++where) {  // inside, on a_max, on a_min
      for (int i = 0; i < 2; ++i)
        xs[lx + lv + i] = where == 0 ? inside[i] : where == 1 ? m.a_max[i] : m.a_min[i];
      Eigen::VectorXd d(xs.size());
      layer_rhs(m, xs, etas, ys, belows, w, d);
      for (int i = 0; i < 2; ++i) {
        const double f = free_rate[lx + lv + i];
        REQUIRE(f != 0.0);
        const double expect = where == 0 ? f : where == 1 ? std::min(f, 0.0) : std::max(f, 0.0);
        CAPTURE(sign, where, i, f);
        CHECK(d[lx + lv + i] == expect);
        if (where > 0) ++(expect == 0.0 ? leaving : returning);
      }
    }
  }
  CHECK(leaving == 4);  // each action met, on each bound, a rate that would leave it
  CHECK(returning == 4);  // and one that goes back, which is kept
}
