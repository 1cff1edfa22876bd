// The small error, gradient and free-energy blocks: the same numbers as the
// layer, and a layer assembled from them in a diagram follows the layer block.
#include <catch2/catch.hpp>

#include "blocks/ai/df_da.hpp"
#include "blocks/ai/df_deta.hpp"
#include "blocks/ai/df_dmu_v.hpp"
#include "blocks/ai/df_dmu_x.hpp"
#include "blocks/ai/eps_v.hpp"
#include "blocks/ai/eps_x.hpp"
#include "blocks/ai/eps_y.hpp"
#include "blocks/ai/free_energy.hpp"
#include "blocks/ai/layer.hpp"
#include "tests/ai/fixture.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;
using namespace aidrive::test;

namespace {
template <class B>
Driver drive(std::initializer_list<Entry> entries) {
  return Driver(std::make_unique<B>(make_params("small", entries)));
}

// The equations written out with explicit matrices (docs/design.md §4), independent of
// blocks/ai: order-major generalized vectors, element k*n + j = order k of component j.
// I ⊗ G: G on every order (block diagonal).
Eigen::MatrixXd on_every_order(int L, const Eigen::MatrixXd& G) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(L * G.rows(), L * G.cols());
  for (int k = 0; k < L; ++k) K.block(k * G.rows(), k * G.cols(), G.rows(), G.cols()) = G;
  return K;
}
// D: order k of D x~ is order k + 1 of x~, the last order 0 (eq. 2.6).
Eigen::MatrixXd shift(int n, int L) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n * L, n * L);
  for (int k = 0; k + 1 < L; ++k) D.block(k * n, (k + 1) * n, n, n).setIdentity();
  return D;
}
// A per-order precision (one value per order) on every component.
Eigen::VectorXd per_order(const Eigen::VectorXd& pi, int n) {
  Eigen::VectorXd out(n * pi.size());
  for (int k = 0; k < pi.size(); ++k) out.segment(k * n, n).setConstant(pi[k]);
  return out;
}
}  // namespace

TEST_CASE("the small blocks compute the layer's errors, free energy and gradients",
          "[ai][blocks]") {
  std::mt19937 rng(31);
  const int order = 2, n_x = 3, n_y = 2, n_v = 2, L = order + 1;
  const Eigen::MatrixXd G_y = random_matrix(rng, n_y, n_x), G_v = random_matrix(rng, n_v, n_x);
  const Eigen::MatrixXd dy_dv = random_matrix(rng, n_y, n_v);
  const Eigen::VectorXd pi_x = random_vector(rng, n_x * L, 0.5, 2),
                        pi_y = random_vector(rng, L, 0.5, 2);
  const Eigen::VectorXd sigma_v = random_vector(rng, n_v * L, 0.5, 2);
  const double tau = 0.3, c = 0.05;
  // A top layer with every part (its below is fed here by hand).
  Driver top = Driver(
      std::make_unique<Layer>(make_params("layer", {{"n_x", num(n_x)},
                                                    {"order", num(order)},
                                                    {"tau", num(tau)},
                                                    {"pi_x", vec(pi_x)},
                                                    {"G_y", mat(G_y)},
                                                    {"pi_y", vec(pi_y)},
                                                    {"G_v", mat(G_v)},
                                                    {"sigma_v", vec(sigma_v)},
                                                    {"c", num(c)},
                                                    {"dy_dv", mat(dy_dv)},
                                                    {"mu_x0", vec(random_vector(rng, n_x * L))},
                                                    {"mu_v0", vec(random_vector(rng, n_v * L))}})));
  top.in("prior") = random_vector(rng, n_x);
  top.in("y") = random_vector(rng, n_y * L);
  top.in("below") = random_vector(rng, n_v);
  top.output();
  const Vector dx = top.derivatives();
  const Vector mu_x = top.out("mu_x"), mu_v = top.out("mu_v");

  // Written out (eq. 4.9, 4.8, 5.2, 5.1, 4.14 / 5.5, 5.4, 5.18 / 6.1).
  const Eigen::VectorXd eta = top.in("prior"), y = top.in("y"), below = top.in("below");
  const Eigen::MatrixXd Ex = shift(n_x, L) + Eigen::MatrixXd::Identity(n_x * L, n_x * L) / tau;
  Eigen::VectorXd eta_g = Eigen::VectorXd::Zero(n_x * L);
  eta_g.head(n_x) = eta;
  const Eigen::MatrixXd Gy = on_every_order(L, G_y), Gv = on_every_order(L, G_v);
  const Eigen::VectorXd Pi_x = pi_x, Pi_y = per_order(pi_y, n_y),
                        Pi_v = sigma_v.cwiseInverse();
  const Eigen::VectorXd e_x = Ex * mu_x - eta_g / tau;
  const Eigen::VectorXd e_y = y - Gy * mu_x;
  const Eigen::VectorXd e_v = mu_v - Gv * mu_x;
  const double F_expect = 0.5 * (e_x.dot(Pi_x.cwiseProduct(e_x)) + e_y.dot(Pi_y.cwiseProduct(e_y)) +
                                 e_v.dot(Pi_v.cwiseProduct(e_v)));
  const Eigen::VectorXd grad_x = Ex.transpose() * Pi_x.cwiseProduct(e_x) -
                                 Gy.transpose() * Pi_y.cwiseProduct(e_y) -
                                 Gv.transpose() * Pi_v.cwiseProduct(e_v);
  const Eigen::VectorXd up_expect = -Pi_x.head(n_x).cwiseProduct(e_x.head(n_x)) / tau;
  Eigen::VectorXd grad_v = Pi_v.cwiseProduct(e_v) +
                           on_every_order(L, dy_dv).transpose() * Pi_y.cwiseProduct(e_y);
  grad_v.head(n_v) += c * below;

  Driver ex = drive<EpsX>({{"n_x", num(n_x)}, {"order", num(order)}, {"tau", num(tau)}});
  ex.in("mu_x") = mu_x;
  ex.in("prior") = top.in("prior");
  ex.output();
  Driver ey = drive<EpsY>({{"n_x", num(n_x)}, {"order", num(order)}, {"G_y", mat(G_y)}});
  ey.in("y") = top.in("y");
  ey.in("mu_x") = mu_x;
  ey.output();
  Driver ev = drive<EpsV>({{"n_x", num(n_x)}, {"order", num(order)}, {"G_v", mat(G_v)}});
  ev.in("mu_v") = mu_v;
  ev.in("mu_x") = mu_x;
  ev.output();
  CHECK((ex.out("eps_x") - e_x).norm() < 1e-12);
  CHECK((ey.out("eps_y") - e_y).norm() < 1e-12);
  CHECK((ev.out("eps_v") - e_v).norm() < 1e-12);

  Driver F = drive<FreeEnergy>({{"n_x", num(n_x)},
                                {"order", num(order)},
                                {"pi_x", vec(pi_x)},
                                {"n_y", num(n_y)},
                                {"pi_y", vec(pi_y)},
                                {"n_v", num(n_v)},
                                {"sigma_v", vec(sigma_v)}});
  F.in("eps_x") = ex.out("eps_x");
  F.in("eps_y") = ey.out("eps_y");
  F.in("eps_v") = ev.out("eps_v");
  F.output();
  CHECK(F.out("free_energy")[0] == Approx(F_expect).epsilon(1e-12));
  CHECK(top.out("free_energy")[0] == Approx(F_expect).epsilon(1e-12));

  Driver up = drive<DfDeta>(
      {{"n_x", num(n_x)}, {"order", num(order)}, {"tau", num(tau)}, {"pi_x", vec(pi_x)}});
  up.in("eps_x") = ex.out("eps_x");
  up.output();
  CHECK((up.out("up") - up_expect).norm() < 1e-12);
  CHECK((top.out("up") - up_expect).norm() < 1e-12);

  // The layer's flow is D mu - kappa grad with kappa = 1 here.
  Driver gx = drive<DfDmuX>({{"n_x", num(n_x)},
                             {"order", num(order)},
                             {"tau", num(tau)},
                             {"pi_x", vec(pi_x)},
                             {"G_y", mat(G_y)},
                             {"pi_y", vec(pi_y)},
                             {"G_v", mat(G_v)},
                             {"sigma_v", vec(sigma_v)}});
  gx.in("eps_x") = ex.out("eps_x");
  gx.in("eps_y") = ey.out("eps_y");
  gx.in("eps_v") = ev.out("eps_v");
  gx.output();
  const Eigen::MatrixXd Dx = shift(n_x, L), Dv = shift(n_v, L);
  CHECK((gx.out("grad") - grad_x).norm() < 1e-12);
  CHECK((Dx * mu_x - grad_x - dx.head(n_x * L)).norm() < 1e-12);  // kappa_x = 1

  Driver gv = drive<DfDmuV>({{"order", num(order)},
                             {"n_v", num(n_v)},
                             {"sigma_v", vec(sigma_v)},
                             {"c", num(c)},
                             {"dy_dv", mat(dy_dv)},
                             {"n_y", num(n_y)},
                             {"pi_y", vec(pi_y)}});
  gv.in("eps_v") = ev.out("eps_v");
  gv.in("eps_y") = ey.out("eps_y");
  gv.in("below") = top.in("below");
  gv.output();
  CHECK((gv.out("grad") - grad_v).norm() < 1e-12);
  CHECK((Dv * mu_v - grad_v - dx.segment(n_x * L, n_v * L)).norm() < 1e-12);  // kappa_v = 1
}

TEST_CASE("df_da is the bottom layer's action gradient", "[ai][blocks]") {
  std::mt19937 rng(32);
  const Eigen::MatrixXd dy_da = random_matrix(rng, 2, 3);
  Driver bottom(std::make_unique<Layer>(make_params("layer", {{"n_x", num(2)},
                                                              {"order", num(1)},
                                                              {"n_y", num(2)},
                                                              {"dy_da", mat(dy_da)},
                                                              {"kappa_a", num(0.1)},
                                                              {"sigma_y", num(0.5)}})));
  bottom.in("y") = random_vector(rng, 4);
  bottom.in("prior") = random_vector(rng, 2);
  const Vector dx = bottom.derivatives();
  Driver ey = drive<EpsY>({{"n_x", num(2)}, {"order", num(1)}, {"n_y", num(2)}});
  ey.in("y") = bottom.in("y");
  ey.output();  // mu_x starts at zero
  Driver ga = drive<DfDa>(
      {{"order", num(1)}, {"n_y", num(2)}, {"dy_da", mat(dy_da)}, {"sigma_y", num(0.5)}});
  ga.in("eps_y") = ey.out("eps_y");
  ga.output();
  CHECK(ga.out("grad").size() == 3);
  // Written out (eq. 2.14, 4.15): (dy/da)^T Pi_y^(0) eps_y^(0), with Pi_y = 1/0.5 and
  // eps_y^(0) = y^(0) since mu_x starts at zero; the higher orders take no part.
  const Eigen::VectorXd expect = dy_da.transpose() * (2.0 * bottom.in("y").head(2));
  CHECK((ga.out("grad") - expect).norm() < 1e-12);
  CHECK((-0.1 * expect - dx.tail(3)).norm() < 1e-12);
}

TEST_CASE("a layer assembled from the small blocks and generic blocks follows the layer block",
          "[ai][blocks][diagram]") {
  const RunResult r = run_yaml(R"(
diagram: assembled_layer
time: {duration: 4, solver: cvode-bdf, rtol: 1.0e-10, atol: 1.0e-12}
params: {G: [[1, 0.5], [0, 1]], pix: [2, 0.5], piy: [1, 0.3]}
blocks:
  prior: {type: step, time: 0.5, before: [0, 0], after: [1, -1]}
  y: {type: sine, amplitude: [1, 0.5, 0.3, 0.2], frequency: 0.5, phase: [0, 1, 1.57, 2.57],
      bias: [0.2, 0, 0, 0]}
  layer: {type: layer, n_x: 2, order: 1, tau: 0.4, kappa_x: 1.5, pi_x: $pix, G_y: $G, pi_y: $piy,
          mu_x0: [0.3, -0.2, 0, 0]}
  # mu_x~' = D mu_x~ - kappa_x dF/dmu_x~ written out with blocks:
  mu: {type: integrator, initial: [0.3, -0.2, 0, 0]}
  ex: {type: eps_x, n_x: 2, order: 1, tau: 0.4}
  ey: {type: eps_y, n_x: 2, order: 1, G_y: $G}
  grad: {type: df_dmu_x, n_x: 2, order: 1, tau: 0.4, pi_x: $pix, G_y: $G, pi_y: $piy}
  F: {type: free_energy, n_x: 2, order: 1, pi_x: $pix, n_y: 2, pi_y: $piy}
  up: {type: df_deta, n_x: 2, order: 1, tau: 0.4, pi_x: $pix}
  shift: {type: gain, k: [[0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0], [0, 0, 0, 0]]}
  kappa: {type: gain, k: 1.5}
  flow: {type: sum, signs: "+-"}
wires:
  - prior.out -> layer.prior
  - y.out -> layer.y
  - mu.out -> ex.mu_x
  - prior.out -> ex.prior
  - y.out -> ey.y
  - mu.out -> ey.mu_x
  - ex.eps_x -> grad.eps_x
  - ey.eps_y -> grad.eps_y
  - ex.eps_x -> F.eps_x
  - ey.eps_y -> F.eps_y
  - ex.eps_x -> up.eps_x
  - mu.out -> shift.in
  - grad.grad -> kappa.in
  - shift.out -> flow.in1
  - kappa.out -> flow.in2
  - flow.out -> mu.in
log: {rate: 20, signals: [layer.mu_x, mu.out, layer.free_energy, F.free_energy, layer.up, up.up]}
)");
  REQUIRE(r.stats.completed);
  double worst = 0, moved = 0;
  auto compare = [&](const std::string& a, const std::string& b) {
    const auto &ca = r.log.column(a), &cb = r.log.column(b);
    for (std::size_t k = 0; k < ca.size(); ++k) {
      worst = std::max(worst, std::abs(ca[k] - cb[k]));
      moved = std::max(moved, std::abs(ca[k] - ca[0]));
    }
  };
  for (int i = 0; i < 4; ++i)
    compare("layer.mu_x[" + std::to_string(i) + "]", "mu.out[" + std::to_string(i) + "]");
  compare("layer.free_energy[0]", "F.free_energy[0]");
  for (int i = 0; i < 2; ++i)
    compare("layer.up[" + std::to_string(i) + "]", "up.up[" + std::to_string(i) + "]");
  // The two are the same ODE in one state vector under one error control, so they differ
  // only by rounding (observed 2e-15); 1e-10 (= rtol) would already be a different flow.
  CHECK(worst < 1e-10);
  CHECK(moved > 0.5);  // the beliefs really moved
}

TEST_CASE("the small blocks with a nonlinear model (f, g_y, g_v) compute the nonlinear layer's "
          "free energy, gradients and message up",
          "[ai][blocks][nonlinear]") {
  std::mt19937 rng(33);
  const int order = 2, n_x = 2, L = order + 1;
  const double c = 0.4;
  const Value f = Value::strings({"(eta[0] - mu[0]^3) / 0.5", "mu[0] * sin(mu[1]) - eta[1] * mu[1]"});
  const Value g_y = Value::strings({"exp(mu[0]) * mu[1]", "cos(mu[1])", "mu[0] - mu[1]^2"});
  const Value g_v = Value::strings({"mu[0] * cos(mu[1])", "mu[0] * sin(mu[1])"});
  const Eigen::VectorXd pi_x = random_vector(rng, n_x * L, 0.5, 2),
                        pi_y = random_vector(rng, 3 * L, 0.5, 2),
                        pi_v = random_vector(rng, 2 * L, 0.5, 2);
  Driver layer(std::make_unique<Layer>(make_params("layer", {{"n_x", num(n_x)},
                                                            {"order", num(order)},
                                                            {"f", f},
                                                            {"pi_x", vec(pi_x)},
                                                            {"g_y", g_y},
                                                            {"pi_y", vec(pi_y)},
                                                            {"g_v", g_v},
                                                            {"pi_v", vec(pi_v)},
                                                            {"c", num(c)},
                                                            {"mu_x0", vec(random_vector(rng, n_x * L))},
                                                            {"mu_v0", vec(random_vector(rng, 2 * L))}})));
  layer.in("prior") = random_vector(rng, n_x);
  layer.in("y") = random_vector(rng, 3 * L);
  layer.in("below") = random_vector(rng, 2);
  layer.output();
  const Vector dx = layer.derivatives();  // kappa = 1: dx = D mu - grad
  const Vector mu_x = layer.out("mu_x"), mu_v = layer.out("mu_v");

  Driver ex = drive<EpsX>({{"n_x", num(n_x)}, {"order", num(order)}, {"f", f}});
  ex.in("mu_x") = mu_x;
  ex.in("prior") = layer.in("prior");
  ex.output();
  Driver ey = drive<EpsY>({{"n_x", num(n_x)}, {"order", num(order)}, {"g_y", g_y}});
  ey.in("y") = layer.in("y");
  ey.in("mu_x") = mu_x;
  ey.output();
  Driver ev = drive<EpsV>({{"n_x", num(n_x)}, {"order", num(order)}, {"g_v", g_v}});
  ev.in("mu_v") = mu_v;
  ev.in("mu_x") = mu_x;
  ev.output();
  // eps^(0) = a - g(mu^(0)) written out for one component of each
  CHECK(ey.out("eps_y")[1] == Approx(layer.in("y")[1] - std::cos(mu_x[1])).epsilon(1e-14));
  CHECK(ev.out("eps_v")[0] == Approx(mu_v[0] - mu_x[0] * std::cos(mu_x[1])).epsilon(1e-14));
  CHECK(ex.out("eps_x")[0] ==
        Approx(mu_x[2] - (layer.in("prior")[0] - std::pow(mu_x[0], 3)) / 0.5).epsilon(1e-14));

  Driver F = drive<FreeEnergy>({{"n_x", num(n_x)},
                                {"order", num(order)},
                                {"pi_x", vec(pi_x)},
                                {"n_y", num(3)},
                                {"pi_y", vec(pi_y)},
                                {"n_v", num(2)},
                                {"pi_v", vec(pi_v)}});
  F.in("eps_x") = ex.out("eps_x");
  F.in("eps_y") = ey.out("eps_y");
  F.in("eps_v") = ev.out("eps_v");
  F.output();
  CHECK(F.out("free_energy")[0] == Approx(layer.out("free_energy")[0]).epsilon(1e-12));

  Driver up = drive<DfDeta>({{"n_x", num(n_x)}, {"order", num(order)}, {"f", f}, {"pi_x", vec(pi_x)}});
  up.in("eps_x") = ex.out("eps_x");
  up.in("mu_x") = mu_x;
  up.in("prior") = layer.in("prior");
  up.output();
  CHECK((up.out("up") - layer.out("up")).norm() < 1e-12);

  Driver gx = drive<DfDmuX>({{"n_x", num(n_x)},
                             {"order", num(order)},
                             {"f", f},
                             {"pi_x", vec(pi_x)},
                             {"g_y", g_y},
                             {"pi_y", vec(pi_y)},
                             {"g_v", g_v},
                             {"pi_v", vec(pi_v)}});
  gx.in("eps_x") = ex.out("eps_x");
  gx.in("eps_y") = ey.out("eps_y");
  gx.in("eps_v") = ev.out("eps_v");
  gx.in("mu_x") = mu_x;
  gx.in("prior") = layer.in("prior");
  gx.output();
  CHECK((shift(n_x, L) * mu_x - gx.out("grad") - dx.head(n_x * L)).norm() < 1e-12);

  Driver gv = drive<DfDmuV>({{"order", num(order)}, {"n_v", num(2)}, {"pi_v", vec(pi_v)}, {"c", num(c)}});
  gv.in("eps_v") = ev.out("eps_v");
  gv.in("below") = layer.in("below");
  gv.output();
  CHECK((shift(2, L) * mu_v - gv.out("grad") - dx.segment(n_x * L, 2 * L)).norm() < 1e-12);
}

TEST_CASE("a nonlinear layer assembled from the small blocks follows the nonlinear layer block",
          "[ai][blocks][diagram][nonlinear]") {
  const RunResult r = run_yaml(R"yaml(
diagram: assembled_nonlinear_layer
time: {duration: 4, solver: cvode-bdf, rtol: 1.0e-10, atol: 1.0e-12}
params: {T: 0.4, pix: [2, 0.5], piy: [1, 0.3]}
blocks:
  prior: {type: step, time: 0.5, before: [0, 0], after: [1, -1]}
  y: {type: sine, amplitude: [1, 0.5, 0.3, 0.2], frequency: 0.5, phase: [0, 1, 1.57, 2.57],
      bias: [0.2, 0, 0, 0]}
  layer: {type: layer, n_x: 2, order: 1, f: ["(eta[0] - mu[0]^3) / T", "(eta[1] - mu[1]) / T - mu[0]"],
          kappa_x: 1.5, pi_x: $pix, g_y: ["sin(mu[0]) + mu[1]", "mu[1] * exp(mu[0] / 4)"], pi_y: $piy,
          mu_x0: [0.3, -0.2, 0, 0]}
  mu: {type: integrator, initial: [0.3, -0.2, 0, 0]}
  ex: {type: eps_x, n_x: 2, order: 1, f: ["(eta[0] - mu[0]^3) / T", "(eta[1] - mu[1]) / T - mu[0]"]}
  ey: {type: eps_y, n_x: 2, order: 1, g_y: ["sin(mu[0]) + mu[1]", "mu[1] * exp(mu[0] / 4)"]}
  grad: {type: df_dmu_x, n_x: 2, order: 1, f: ["(eta[0] - mu[0]^3) / T", "(eta[1] - mu[1]) / T - mu[0]"],
         pi_x: $pix, g_y: ["sin(mu[0]) + mu[1]", "mu[1] * exp(mu[0] / 4)"], pi_y: $piy}
  up: {type: df_deta, n_x: 2, order: 1, f: ["(eta[0] - mu[0]^3) / T", "(eta[1] - mu[1]) / T - mu[0]"],
       pi_x: $pix}
  shift: {type: gain, k: [[0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0], [0, 0, 0, 0]]}
  kappa: {type: gain, k: 1.5}
  flow: {type: sum, signs: "+-"}
wires:
  - prior.out -> layer.prior
  - y.out -> layer.y
  - mu.out -> ex.mu_x
  - prior.out -> ex.prior
  - y.out -> ey.y
  - mu.out -> ey.mu_x
  - ex.eps_x -> grad.eps_x
  - ey.eps_y -> grad.eps_y
  - mu.out -> grad.mu_x
  - prior.out -> grad.prior
  - ex.eps_x -> up.eps_x
  - mu.out -> up.mu_x
  - prior.out -> up.prior
  - mu.out -> shift.in
  - grad.grad -> kappa.in
  - shift.out -> flow.in1
  - kappa.out -> flow.in2
  - flow.out -> mu.in
log: {rate: 20, signals: [layer.mu_x, mu.out, layer.up, up.up]}
)yaml");
  REQUIRE(r.stats.completed);
  double worst = 0, moved = 0;
  auto compare = [&](const std::string& a, const std::string& b) {
    const auto &ca = r.log.column(a), &cb = r.log.column(b);
    for (std::size_t k = 0; k < ca.size(); ++k) {
      worst = std::max(worst, std::abs(ca[k] - cb[k]));
      moved = std::max(moved, std::abs(ca[k] - ca[0]));
    }
  };
  for (int i = 0; i < 4; ++i)
    compare("layer.mu_x[" + std::to_string(i) + "]", "mu.out[" + std::to_string(i) + "]");
  for (int i = 0; i < 2; ++i)
    compare("layer.up[" + std::to_string(i) + "]", "up.up[" + std::to_string(i) + "]");
  CHECK(worst < 1e-8);  // the same ODE: rounding apart (the linear one: 2e-15)
  CHECK(moved > 0.5);
}
