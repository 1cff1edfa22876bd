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
  CHECK(F.out("free_energy")[0] == Approx(top.out("free_energy")[0]).epsilon(1e-14));

  Driver up = drive<DfDeta>(
      {{"n_x", num(n_x)}, {"order", num(order)}, {"tau", num(tau)}, {"pi_x", vec(pi_x)}});
  up.in("eps_x") = ex.out("eps_x");
  up.output();
  CHECK((up.out("up") - top.out("up")).norm() < 1e-14);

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
  const Eigen::MatrixXd Dx = gc::shift_matrix(n_x, order), Dv = gc::shift_matrix(n_v, order);
  CHECK((Dx * mu_x - gx.out("grad") - dx.head(n_x * L)).norm() < 1e-12);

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
  CHECK((Dv * mu_v - gv.out("grad") - dx.segment(n_x * L, n_v * L)).norm() < 1e-12);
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
  CHECK((-0.1 * ga.out("grad") - dx.tail(3)).norm() < 1e-14);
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
  CHECK(worst < 1e-6);
  CHECK(moved > 0.5);  // the beliefs really moved
}
