// The layer block: ports by configuration, exact feedthrough, parameters, and the
// closed-form equilibrium of an order-0 layer (continuous and discrete).
#include "blocks/ai/layer.hpp"

#include <fmt/format.h>

#include <catch2/catch.hpp>

#include "blocks/ai/kinematic_map.hpp"
#include "engine/errors.hpp"
#include "tests/ai/fixture.hpp"
#include "tests/support/jacobian_check.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;
using namespace aidrive::test;

namespace {

std::vector<std::string> names(const std::vector<Port>& ports) {
  std::vector<std::string> out;
  for (const auto& p : ports) out.push_back(p.name);
  return out;
}

Layer layer(std::initializer_list<Entry> entries) {
  return Layer(make_params("layer", entries));
}

}  // namespace

TEST_CASE("a layer has only the ports its configuration gives it", "[ai][layer]") {
  using V = std::vector<std::string>;
  const Layer plain = layer({{"n_x", num(2)}, {"order", num(1)}});
  CHECK(names(plain.inputs()) == V{"prior"});
  CHECK(names(plain.outputs()) == V{"mu_x", "free_energy", "up"});

  const Layer top = layer({{"n_x", num(3)},
                           {"order", num(3)},
                           {"n_y", num(1)},
                           {"G_y", mat(Eigen::RowVector3d(0, 0, 1))},
                           {"n_v", num(2)},
                           {"G_v_kinematics", str("body_to_wheels")},
                           {"r", num(0.098)},
                           {"b", num(0.5621)}});
  CHECK(names(top.inputs()) == V{"prior", "y", "below"});
  CHECK(names(top.outputs()) == V{"mu_x", "mu_v", "down", "free_energy", "up"});
  CHECK(top.inputs()[1].size == 4);  // n_y (order + 1)
  CHECK(top.outputs()[1].size == 8);

  const Layer bottom =
      layer({{"n_x", num(2)}, {"order", num(3)}, {"n_y", num(2)}, {"n_a", num(2)}});
  CHECK(names(bottom.inputs()) == V{"prior", "y"});
  CHECK(names(bottom.outputs()) == V{"mu_x", "action", "free_energy", "up"});
}

TEST_CASE(
    "a layer's feedthrough is exact: up on prior, free_energy on prior and y, nothing on "
    "below",
    "[ai][layer]") {
  const Layer l = layer(
      {{"n_x", num(3)}, {"order", num(2)}, {"n_y", num(3)}, {"n_v", num(3)}, {"n_a", num(3)}});
  for (std::size_t o = 0; o < l.outputs().size(); ++o)
    for (std::size_t i = 0; i < l.inputs().size(); ++i) {
      const std::string out = l.outputs()[o].name, in = l.inputs()[i].name;
      const bool expected =
          (out == "up" && in == "prior") || (out == "free_energy" && (in == "prior" || in == "y"));
      INFO(out << " <- " << in);
      CHECK(l.feedthrough(static_cast<int>(o), static_cast<int>(i)) == expected);
    }
}

TEST_CASE("outputs that are not feedthrough really do not move with the inputs", "[ai][layer]") {
  std::mt19937 rng(21);
  Driver d(std::make_unique<Layer>(make_params("layer", {{"n_x", num(2)},
                                                         {"order", num(2)},
                                                         {"n_y", num(2)},
                                                         {"n_v", num(2)},
                                                         {"n_a", num(2)},
                                                         {"mu_x0", vec(random_vector(rng, 6))}})));
  d.output();
  const Vector mu_x = d.out("mu_x"), down = d.out("down"), action = d.out("action");
  const double F = d.out("free_energy")[0];
  const Vector up = d.out("up");
  d.in("y") = random_vector(rng, 6);
  d.in("below") = random_vector(rng, 2);
  d.output();
  CHECK(d.out("mu_x") == mu_x);
  CHECK(d.out("down") == down);
  CHECK(d.out("action") == action);
  CHECK(d.out("up") == up);             // up does not depend on y or below
  CHECK(d.out("free_energy")[0] != F);  // F does depend on y
  d.in("prior") = random_vector(rng, 2);
  d.output();
  CHECK(d.out("up") != up);
}

TEST_CASE(
    "derivatives and update reuse output()'s errors only at the same instant and state, and "
    "never stale",
    "[ai][layer]") {
  std::mt19937 rng(5);
  auto params = [&](bool discrete) {
    std::initializer_list<Entry> common = {
        {"n_x", num(3)}, {"order", num(3)}, {"n_y", num(3)},      {"n_v", num(3)},
        {"n_a", num(3)}, {"tau", num(0.3)}, {"kappa_a", num(0.7)}};
    Params p = make_params("layer", common);
    if (discrete) p.set("rate", Value::number(100));
    return p;
  };
  const Vector x = random_vector(rng, 3 * 4 + 3 * 4 + 3), prior = random_vector(rng, 3),
               y = random_vector(rng, 12), below = random_vector(rng, 3);
  auto driver = [&](bool discrete) {
    auto d = std::make_unique<Driver>(std::make_unique<Layer>(params(discrete)));
    (discrete ? d->xd : d->xc) = x;
    d->in("prior") = prior;
    d->in("y") = y;
    d->in("below") = below;
    return d;
  };
  // Continuous: without output(), after output(), and with below changed in between
  // (as the engine does: below is the up of the layer below, computed later).
  auto plain = driver(false), reused = driver(false);
  const Vector expect = plain->derivatives();
  reused->output();
  CHECK(reused->derivatives() == expect);
  reused->output();
  reused->in("below") = random_vector(rng, 3);
  auto fresh_below = driver(false);
  fresh_below->in("below") = reused->in("below");
  CHECK(reused->derivatives() == fresh_below->derivatives());
  // A later call at another time or after the state moved recomputes.
  reused->in("below") = below;
  reused->output(0.0);
  reused->xc += 0.1 * Vector::Ones(x.size());
  auto moved = driver(false);
  moved->xc = reused->xc;
  CHECK(reused->derivatives(0.01) == moved->derivatives(0.01));
  CHECK(reused->derivatives(0.01) == moved->derivatives(0.01));  // used once, then recomputed
  // Discrete: update() after output() equals update() alone.
  auto d_plain = driver(true), d_reused = driver(true);
  d_plain->update();
  d_reused->output();
  d_reused->update();
  CHECK(d_reused->xd == d_plain->xd);
}

TEST_CASE("layer precisions accept a number, one per order, the full diagonal, or variances",
          "[ai][layer]") {
  const Eigen::VectorXd per_order = (Eigen::VectorXd(3) << 1, 10, 100).finished();
  const Layer a = layer({{"n_x", num(2)}, {"order", num(2)}, {"pi_x", vec(per_order)}});
  CHECK(a.model().pi_x == (Eigen::VectorXd(6) << 1, 1, 10, 10, 100, 100).finished());
  const Layer b = layer({{"n_x", num(2)}, {"order", num(2)}, {"sigma_x", vec(per_order)}});
  CHECK(b.model().pi_x.isApprox((Eigen::VectorXd(6) << 1, 1, 0.1, 0.1, 0.01, 0.01).finished()));
  const Layer c = layer({{"n_x", num(2)}, {"order", num(2)}, {"sigma_x", num(4)}});
  CHECK(c.model().pi_x == Eigen::VectorXd::Constant(6, 0.25));
  const Eigen::VectorXd full = Eigen::VectorXd::LinSpaced(6, 1, 6);
  const Layer d = layer({{"n_x", num(2)}, {"order", num(2)}, {"pi_x", vec(full)}});
  CHECK(d.model().pi_x == full);
}

TEST_CASE("G_v can be written as the kinematic mapping", "[ai][layer][kinematics]") {
  const Layer l = layer({{"n_x", num(3)},
                         {"order", num(0)},
                         {"G_v_kinematics", str("body_to_wheels")},
                         {"r", num(0.098)},
                         {"b", num(0.5621)},
                         {"alpha", num(0.9)}});
  CHECK(l.model().n_v == 2);
  CHECK(l.model().G_v == kinematic_matrix(KinematicDirection::body_to_wheels, 0.098, 0.5621, 0.9));
}

TEST_CASE("layer parameter mistakes name the parameter", "[ai][layer]") {
  auto error = [](std::initializer_list<Entry> e) {
    try {
      Layer l(make_params("layer", e));
    } catch (const InputError& err) {
      return std::string(err.what());
    }
    return std::string("no error");
  };
  using Catch::Contains;
  CHECK_THAT(error({{"n_x", num(2)}, {"order", num(7)}}), Contains("'order'"));
  CHECK_THAT(error({{"n_x", num(2)}, {"order", num(1)}, {"pi_x", num(1)}, {"sigma_x", num(1)}}),
             Contains("not both"));
  CHECK_THAT(error({{"n_x", num(2)}, {"order", num(1)}, {"pi_x", vec(Eigen::Vector3d(1, 2, 3))}}),
             Contains("'pi_x'") && Contains("list of 2 (one per order)"));
  CHECK_THAT(error({{"n_x", num(2)}, {"order", num(1)}, {"sigma_x", num(0)}}),
             Contains("positive"));
  CHECK_THAT(error({{"n_x", num(2)}, {"order", num(1)}, {"kappa_v", num(1)}}),
             Contains("'kappa_v'") && Contains("without causal states"));
  CHECK_THAT(error({{"n_x", num(2)}, {"order", num(1)}, {"n_a", num(2)}}),
             Contains("'n_a'") && Contains("without observations"));
  CHECK_THAT(error({{"n_x", num(2)}, {"order", num(1)}, {"n_y", num(3)}}),
             Contains("'G_y'") && Contains("is required"));
  CHECK_THAT(error({{"n_x", num(2)}, {"order", num(1)}, {"G_y", mat(Eigen::Matrix3d::Identity())}}),
             Contains("must be 3 x 2"));
  CHECK_THAT(error({{"n_x", num(2)}, {"order", num(1)}, {"n_y", num(2)}, {"n_a", num(3)}}),
             Contains("'dy_da'"));
  CHECK_THAT(error({{"n_x", num(2)},
                    {"order", num(1)},
                    {"n_y", num(2)},
                    {"n_a", num(2)},
                    {"a_min", num(1)},
                    {"a_max", num(0)}}),
             Contains("'a_max'"));
  CHECK_THAT(error({{"n_x", num(3)},
                    {"order", num(1)},
                    {"G_v_kinematics", str("sideways")},
                    {"r", num(0.1)},
                    {"b", num(0.5)}}),
             Contains("wheels_to_body or body_to_wheels"));
  CHECK_THAT(error({{"n_x", num(2)}, {"order", num(1)}, {"r", num(0.1)}}),
             Contains("'r'") && Contains("has no effect"));
}

TEST_CASE("an order-0 layer with constant y settles at the closed-form equilibrium",
          "[ai][layer]") {
  // mu* = (Pi_x/tau^2 + G_y^T Pi_y G_y)^-1 (Pi_x eta/tau^2 + G_y^T Pi_y y).
  Eigen::Vector2d eta(0.5, -1.0), pi_x(3.0, 0.5);
  Eigen::Vector3d y(1.0, 2.0, 0.3), pi_y(2.0, 0.5, 1.5);
  Eigen::Matrix<double, 3, 2> G;
  G << 1, 0, 0, 1, 1, -2;
  const double tau = 0.5;
  const Eigen::Matrix2d H =
      Eigen::Matrix2d(pi_x.asDiagonal()) / (tau * tau) + G.transpose() * pi_y.asDiagonal() * G;
  const Eigen::Vector2d expected =
      H.ldlt().solve(Eigen::Vector2d(pi_x.cwiseProduct(eta) / (tau * tau)) +
                     G.transpose() * pi_y.asDiagonal() * y);
  for (const std::string rate : {"", ", rate: 500"}) {
    const std::string yaml = fmt::format(R"(
diagram: equilibrium
time: {{duration: 20, solver: cvode-bdf, rtol: 1.0e-10, atol: 1.0e-12}}
blocks:
  eta: {{type: constant, value: [0.5, -1.0]}}
  y: {{type: constant, value: [1.0, 2.0, 0.3]}}
  L: {{type: layer, n_x: 2, order: 0, tau: 0.5, kappa_x: 0.5, pi_x: [3.0, 0.5],
       n_y: 3, G_y: [[1, 0], [0, 1], [1, -2]], sigma_y: [0.5, 2.0, 0.6666666666666666]{}}}
wires: [eta.out -> L.prior, y.out -> L.y]
log: {{rate: 10, signals: [L.mu_x, L.free_energy]}}
)",
                                         rate);
    const RunResult r = run_yaml(yaml);
    INFO("layer" << rate);
    const double mu0 = r.log.column("L.mu_x[0]").back(), mu1 = r.log.column("L.mu_x[1]").back();
    // After 20 s both the CVODE run (rtol 1e-10)
    // and the Euler loop (whose fixed point is the same equilibrium) sit on it to
    // rounding (observed 4e-15); 1e-9 is ten times rtol.
    CHECK(std::abs(mu0 - expected[0]) < 1e-9);
    CHECK(std::abs(mu1 - expected[1]) < 1e-9);
    // The equilibrium is not the prior: the observations pull the beliefs away from eta.
    CHECK((Eigen::Vector2d(mu0, mu1) - eta).norm() > 0.5);
  }
}

TEST_CASE("a continuous layer's Jacobian matches central differences, bounds included",
          "[ai][layer][jacobian]") {
  std::mt19937 rng(7);
  Layer top = layer({{"n_x", num(3)},
                     {"order", num(2)},
                     {"tau", num(0.7)},
                     {"n_y", num(1)},
                     {"G_y", mat(Eigen::RowVector3d(0.5, 0, 1))},
                     {"n_v", num(2)},
                     {"G_v", mat(random_matrix(rng, 2, 3))},
                     {"dy_dv", mat(Eigen::RowVector2d(1, -1))},
                     {"pi_x", num(2)},
                     {"c", num(0.5)}});
  Layer bottom = layer({{"n_x", num(2)},
                        {"order", num(3)},
                        {"n_y", num(2)},
                        {"n_a", num(2)},
                        {"kappa_a", num(3)},
                        {"a_min", num(-1)},
                        {"a_max", num(1)}});
  // A layer feeding causal_state blocks: their gradient comes in on `causes`.
  Layer fed = layer({{"n_x", num(3)},
                     {"order", num(2)},
                     {"tau", num(0.4)},
                     {"n_y", num(1)},
                     {"G_y", mat(Eigen::RowVector3d(0, 0, 1))},
                     {"kappa_x", num(1.5)},
                     {"external_causes", Value::boolean(true)}});
  REQUIRE(fed.input_index("causes") >= 0);
  for (Layer* l : {&top, &bottom, &fed}) {
    REQUIRE(l->has_jacobian());
    std::vector<int> sizes;  // a layer declares every output size
    for (const auto& p : l->outputs()) sizes.push_back(p.size);
    for (int k = 0; k < 10; ++k) {
      std::vector<Vector> u;
      for (const auto& p : l->inputs()) u.push_back(uniform_vector(rng, p.size, -2.0, 2.0));
      // Actions up to half beyond their bounds: clamped outputs, held flows.
      const Vector x = uniform_vector(rng, l->continuous_state_size(), -1.5, 1.5);
      std::string where;
      const double err = jacobian_error(*l, sizes, u, x, Vector(), 0.0, where);
      INFO(where);
      CHECK(err < 1e-6);
    }
  }
  Layer discrete = layer({{"n_x", num(2)}, {"order", num(1)}, {"rate", num(500)}});
  CHECK_FALSE(discrete.has_jacobian());  // no continuous state: the engine never asks
}
