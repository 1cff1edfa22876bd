// The layer with a nonlinear generative model (f, g_y, g_v as expressions): the
// linear model written as expressions reproduces the built-in one, a nonlinear
// layer settles on its closed-form equilibrium, its gradients agree with finite
// differences of F, and its parse errors name the diagram's place.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <iterator>
#include <random>

#include "blocks/ai/layer.hpp"
#include "engine/errors.hpp"
#include "engine/loader.hpp"
#include "engine/simulator.hpp"
#include "tests/ai/fixture.hpp"
#include "tests/support/jacobian_check.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;
using namespace aidrive::test;

namespace {

Value strs(std::vector<std::string> s) {
  return Value::strings(std::move(s));
}

}  // namespace

TEST_CASE("the two-layer controller with its linear model written as expressions reproduces "
          "the built-in linear layers to 1e-9",
          "[ai][nonlinear]") {
  const std::vector<Override> shorter = {{"time.duration", "2.5"}};
  std::vector<Override> as_expressions = shorter;
  const std::vector<Override> model = {
      {"top.tau", "~"},
      {"top.f", R"(["(eta[0] - mu[0]) / 0.1", "(eta[1] - mu[1]) / 0.1", "-mu[2]*10 + eta[2]*10"])"},
      {"top.G_y", "~"},
      {"top.g_y", R"(["mu[2]"])"},
      {"top.G_v_kinematics", "~"},
      {"top.r", "~"},
      {"top.b", "~"},
      {"top.g_v", R"(["(mu[0] - mu[2] * b / 2) / r", "(mu[0] + b / 2 * mu[2]) / r"])"},
      {"bottom.tau", "~"},
      {"bottom.f", R"(["(eta[0] - mu[0]) / 0.1", "(eta[1] - mu[1]) / 0.1"])"},
      {"bottom.g_y", R"(["mu[0]", "mu[1]"])"},
  };
  as_expressions.insert(as_expressions.end(), model.begin(), model.end());
  const auto text = [] {
    std::ifstream in(source_path("examples/two_layer.yaml"));
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }();
  const RunResult linear = run_yaml(text, shorter);
  const RunResult nonlinear = run_yaml(text, as_expressions);
  REQUIRE(linear.log.rows() == nonlinear.log.rows());
  REQUIRE(linear.log.columns() == nonlinear.log.columns());
  double worst = 0.0, range = 0.0;
  for (const auto& c : linear.log.columns()) {
    const auto& a = linear.log.column(c);
    const auto& b = nonlinear.log.column(c);
    for (std::size_t i = 0; i < a.size(); ++i) {
      worst = std::max(worst, std::abs(a[i] - b[i]));
      range = std::max(range, std::abs(a[i]));
    }
  }
  CHECK(range > 0.1);  // the run moved
  CHECK(worst < 1e-9);
}

TEST_CASE("a nonlinear layer settles on its closed-form equilibrium", "[ai][nonlinear]") {
  // f = (eta - mu^3)/T and g_y = exp(mu): with the prior eta = c^3 and the
  // observation y = exp(c) both errors vanish at mu = c, the unique equilibrium.
  const double c = 0.8;
  const std::string yaml = fmt::format(R"yaml(
params: {{T: 0.5}}
time: {{duration: 6, solver: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}}
blocks:
  eta: {{type: constant, value: [{}]}}
  y: {{type: constant, value: [{}, 0, 0]}}
  l:
    type: layer
    n_x: 1
    order: 2
    f: ["(eta[0] - mu[0]^3) / T"]
    g_y: ["exp(mu[0])"]
    kappa_x: 4
    mu_x0: [0.1]
wires: [eta.out -> l.prior, y.out -> l.y]
log: {{signals: [l.mu_x, l.free_energy]}}
)yaml",
                                       c * c * c, std::exp(c));
  const RunResult r = run_yaml(yaml);
  CHECK(r.log.column("l.mu_x[0]").back() == Approx(c).margin(1e-6));
  CHECK(std::abs(r.log.column("l.mu_x[1]").back()) < 1e-6);
  CHECK(r.log.column("l.free_energy[0]").back() < 1e-10);
  CHECK(r.log.column("l.mu_x[0]").front() == Approx(0.1));
}

TEST_CASE("a nonlinear layer's gradients agree with finite differences of F at orders 0..6",
          "[ai][nonlinear]") {
  // The local-linear form: on orders k >= 1 the errors use the Jacobians at
  // mu_x^(0) (and eta), so dF/dmu_x^(k) (k >= 1) and dF/dmu_v~ are exact gradients
  // of F, dF/dmu_x^(0) is exact at order 0, and dF/d eta is exact when df/dmu does
  // not depend on eta, as here (docs/active_inference.md).
  std::mt19937 rng(7);
  for (int order = 0; order <= 6; ++order) {
    Layer l(make_params(
        "layer", {{"n_x", num(2)},
                  {"order", num(order)},
                  {"f", strs({"mu[1] * cos(mu[0]) - eta[0]^2", "tanh(eta[1]) - mu[1] / 0.3 + mu[0] * mu[1]"})},
                  {"g_y", strs({"exp(0.5 * mu[0]) + mu[1]", "mu[0] * mu[1]", "sin(mu[1])"})},
                  {"g_v", strs({"mu[0]^2 - mu[1]"})},
                  {"pi_x", num(1.7)},
                  {"pi_y", num(0.6)},
                  {"pi_v", num(2.1)}}));
    const LayerModel& m = l.model();
    const int lx = m.len(2), lv = m.len(1), ly = m.len(3);
    LayerWork w(m);
    const Eigen::VectorXd mu_x = random_vector(rng, lx), mu_v = random_vector(rng, lv),
                          eta = random_vector(rng, 2), y = random_vector(rng, ly);
    const auto F = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                       const Eigen::VectorXd& e) {
      LayerWork fw(m);
      layer_errors(m, x, v, e, y, fw);
      return layer_free_energy(m, fw);
    };
    layer_errors(m, mu_x, mu_v, eta, y, w);
    Eigen::VectorXd g_x(lx), g_v(lv), up(2);
    layer_dF_dmu_x(m, w, g_x);
    layer_dF_dmu_v(m, w, Eigen::VectorXd::Zero(1), g_v);
    layer_up(m, w, up);
    const double h = 1e-6;
    const auto fd = [&](auto shift) {
      return (shift(h) - shift(-h)) / (2 * h);
    };
    for (int i = 0; i < lx; ++i) {
      if (order > 0 && i < 2) continue;  // order 0 of mu_x: local-linear, see above
      INFO("order " << order << ", mu_x element " << i);
      CHECK(g_x[i] == Approx(fd([&](double d) {
                        Eigen::VectorXd x = mu_x;
                        x[i] += d;
                        return F(x, mu_v, eta);
                      })).margin(1e-6));
    }
    for (int i = 0; i < lv; ++i) {
      INFO("order " << order << ", mu_v element " << i);
      CHECK(g_v[i] == Approx(fd([&](double d) {
                        Eigen::VectorXd v = mu_v;
                        v[i] += d;
                        return F(mu_x, v, eta);
                      })).margin(1e-6));
    }
    for (int i = 0; i < 2; ++i) {
      INFO("order " << order << ", eta element " << i);
      CHECK(up[i] == Approx(fd([&](double d) {
                      Eigen::VectorXd e = eta;
                      e[i] += d;
                      return F(mu_x, mu_v, e);
                    })).margin(1e-6));
    }
  }
}

TEST_CASE("a layer's expression errors name the diagram's line and column and suggest names",
          "[ai][nonlinear]") {
  const std::string yaml = R"(params: {T: 0.5}
blocks:
  eta: {type: constant, value: [1]}
  l:
    type: layer
    n_x: 1
    order: 1
    f: ["(eta[0] - mu[0]) / TT"]
wires: [eta.out -> l.prior]
)";
  try {
    load_diagram_string(yaml, all_blocks());
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.where() == "<string>:8:29");  // the 'TT' inside the quoted expression
    CHECK_THAT(e.message(), Catch::Contains("unknown name 'TT'; did you mean 'T'?"));
    CHECK_THAT(e.message(), Catch::Contains("parameter 'f'"));
  }
  // g_y may use mu only; f needs n_x expressions; tau has no effect with f.
  const auto error = [](const std::string& text) {
    try {
      load_diagram_string(text, all_blocks());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(error(R"(blocks:
  l: {type: layer, n_x: 1, order: 0, g_y: ["eta[0]"]}
)"),
             Catch::Contains("unknown name 'eta'"));
  CHECK_THAT(error(R"(blocks:
  l: {type: layer, n_x: 2, order: 0, f: ["-mu[0]"]}
)"),
             Catch::Contains("needs n_x = 2 expressions, got 1"));
  CHECK_THAT(error(R"(blocks:
  l: {type: layer, n_x: 1, order: 0, tau: 2, f: ["-mu[0]"]}
)"),
             Catch::Contains("has no effect with f"));
  CHECK_THAT(error(R"(blocks:
  l: {type: layer, n_x: 1, order: 0, G_y: [[1]], g_y: ["mu[0]"]}
)"),
             Catch::Contains("give either g_y or G_y"));
}

TEST_CASE("the pendulum example's layer recovers the angle and the angular velocity from the "
          "bob's position alone",
          "[ai][nonlinear]") {
  std::ifstream in(source_path("examples/nonlinear_pendulum.yaml"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const RunResult r = run_yaml(text, {{"time.duration", "4"}});
  const auto& t = r.log.t();
  double theta = 0.0, omega = 0.0, swing = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 2.0) continue;
    theta = std::max(theta, std::abs(r.log.column("pendulum.y[0]")[i] -
                                     r.log.column("belief.mu_x[0]")[i]));
    omega = std::max(omega, std::abs(r.log.column("pendulum.y[1]")[i] -
                                     r.log.column("belief.mu_x[1]")[i]));
    swing = std::max(swing, std::abs(r.log.column("pendulum.y[1]")[i]));
  }
  CHECK(swing > 3.0);  // still swinging
  CHECK(theta < 0.06);
  CHECK(omega < 0.3);
}

TEST_CASE("a nonlinear layer leaves its Jacobian to the engine's differences, so the assembled "
          "diagram Jacobian stays exact",
          "[ai][nonlinear][jacobian]") {
  // The layer's analytic Jacobian is that of the linear model (tau, G_y, G_v); with
  // f, g_y or g_v as expressions the engine differences the layer instead.
  const LoadedDiagram d = load_diagram_file(source_path("examples/nonlinear_pendulum.yaml"),
                                            all_blocks(), {{"time.duration", "1"}});
  Simulator sim(*d.diagram, d.time);
  sim.run();
  const Eigen::MatrixXd assembled = sim.jacobian();
  const Eigen::MatrixXd difference = sim.jacobian(true);
  REQUIRE(assembled.rows() == difference.rows());
  REQUIRE(assembled.rows() > 2);  // the pendulum's state and the layer's beliefs
  CHECK(worst_entry_difference(assembled, difference) < 1e-4);
}
