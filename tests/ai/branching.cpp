// Branching hierarchies (thesis ch. 8): the causal_state block against the joined
// layers it takes apart, its gradients against finite differences of the free
// energy it descends, and examples/branching_jackal.yaml on the simulated Jackal.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <limits>
#include <random>

#include "blocks/ai/causal_state.hpp"
#include "blocks/ai/layer_model.hpp"
#include "engine/errors.hpp"
#include "tests/ai/fixture.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;
using namespace aidrive::test;

namespace {

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string replaced_all(std::string text, const std::string& from, const std::string& to) {
  REQUIRE(text.find(from) != std::string::npos);
  for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size())
    text.replace(at, from.size(), to);
  return text;
}

// Largest |a - b| over every row of two columns of equal length.
double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

double largest(const std::vector<double>& a) {
  double m = 0.0;
  for (double x : a) m = std::max(m, std::abs(x));
  return m;
}

// The columns the two diagrams share, each one's largest difference.
double largest_column_difference(const RunResult& a, const RunResult& b) {
  REQUIRE(a.log.rows() == b.log.rows());
  double worst = 0.0;
  for (const std::string col :
       {"body.out[0]", "body.out[2]", "motors.out[0]", "motors.out[1]", "top.mu_x[0]",
        "top.mu_x[2]", "top.mu_x[5]", "bottom.mu_x[0]", "bottom.mu_x[1]", "bottom.action[0]",
        "bottom.action[1]", "bottom.free_energy[0]"}) {
    INFO(col);
    CHECK(largest(a.log.column(col)) > 1e-3);  // the run moved
    worst = std::max(worst, largest_difference(a.log.column(col), b.log.column(col)));
  }
  return worst;
}

}  // namespace

TEST_CASE("a causal_state block with one child reproduces the joined two-layer controller to "
          "1e-9",
          "[ai][branching]") {
  // examples/two_layer.yaml with the top's causal states taken out into a block: the
  // same parameters, the top's eps_v gradient coming back on `causes`.
  const std::string joined = source_text("examples/two_layer.yaml");
  std::string split = replaced(joined, "\nblocks:\n", R"(
blocks:
  cs: {type: causal_state, n_x: 3, order: 3, G_v_kinematics: body_to_wheels, r: $r, b: $b,
       sigma_v: [1, 100, 1.0e4, 1.0e6], kappa_v: 10.0, c: 0.05, rate: 500}
)");
  split = replaced_all(split, "top.down", "cs.down0");
  split = replaced(split, "  - bottom.up -> top.below",
                   "  - bottom.up -> cs.below0\n  - top.mu_x -> cs.mu_x\n  - cs.grad_mu_x -> top.causes");
  const std::vector<Override> shorter = {{"time.duration", "3"}};
  std::vector<Override> taken_out = shorter;
  for (const char* name : {"G_v_kinematics", "r", "b", "sigma_v", "kappa_v", "c"})
    taken_out.push_back({fmt::format("top.{}", name), "~"});
  taken_out.push_back({"top.external_causes", "true"});
  const RunResult a = run_yaml(joined, shorter);
  const RunResult b = run_yaml(split, taken_out);
  CHECK(largest_column_difference(a, b) < 1e-9);
  for (int i = 0; i < 2; ++i)
    CHECK(largest_difference(a.log.column(fmt::format("top.down[{}]", i)),
                             b.log.column(fmt::format("cs.down0[{}]", i))) < 1e-9);
}

TEST_CASE("a causal_state block's flow and message up are the gradients of F_v plus each "
          "child's c-weighted free energy",
          "[ai][branching]") {
  // F = F_v(mu_v~, mu_x~) + sum_i c_i F_i(eta_i = S_i mu_v^(0)), F_i the free energy of a
  // real child layer: mu_v~' = D mu_v~ - kappa_v dF/dmu_v~ (eq. 5.4, 6.1) and
  // grad_mu_x = dF/dmu_x~ (eq. 5.5), against central differences, orders 0..4.
  std::mt19937 rng(11);
  for (int order = 0; order <= 4; ++order) {
    INFO("order " << order);
    const int n_x = 3, n_v = 2, L = order + 1;
    const double kappa_v = 1.7;
    const Eigen::MatrixXd G_v = random_matrix(rng, n_v, n_x);
    const Eigen::Vector2d c(0.3, -1.4);
    Driver cs(std::make_unique<CausalState>(make_params(
        "causal_state", {{"n_x", num(n_x)},
                         {"order", num(order)},
                         {"G_v", mat(G_v)},
                         {"pi_v", vec(random_vector(rng, n_v * L, 0.3, 3.0))},
                         {"kappa_v", num(kappa_v)},
                         {"children", mat(Eigen::MatrixXd{{0, 1}, {1, 0}})},  // both, swapped
                         {"c", vec(c)},
                         {"mu_v0", vec(random_vector(rng, n_v * L))}})));
    // Child 0 takes [mu_v[0], mu_v[1]], child 1 [mu_v[1], mu_v[0]]: two different layers.
    std::vector<LayerModel> child;
    std::vector<Eigen::VectorXd> child_mu, child_y;
    for (int i = 0; i < 2; ++i) {
      child.push_back(parse_layer_model(make_params(
          "layer", {{"n_x", num(2)},
                    {"order", num(order)},
                    {"tau", num(0.4 + i)},
                    {"pi_x", vec(random_vector(rng, 2 * L, 0.3, 3.0))},
                    {"G_y", mat(random_matrix(rng, 2, 2))}})));
      child_mu.push_back(random_vector(rng, 2 * L));
      child_y.push_back(random_vector(rng, 2 * L));
    }
    const auto share = [](int i, const Eigen::VectorXd& mu_v) {
      return i == 0 ? Eigen::Vector2d(mu_v[0], mu_v[1]) : Eigen::Vector2d(mu_v[1], mu_v[0]);
    };
    const auto child_F = [&](int i, const Eigen::VectorXd& eta, Eigen::VectorXd* up) {
      LayerWork w(child[i]);
      layer_errors(child[i], child_mu[i], Eigen::VectorXd(), eta, child_y[i], w);
      if (up) {
        up->resize(2);
        layer_up(child[i], w, *up);
      }
      return layer_free_energy(child[i], w);
    };
    const Eigen::VectorXd mu_x = random_vector(rng, n_x * L);
    const auto F_v = [&](const Eigen::VectorXd& mu_v, const Eigen::VectorXd& mx) {
      Eigen::VectorXd eps = mu_v;
      for (int k = 0; k < L; ++k) eps.segment(k * n_v, n_v) -= G_v * mx.segment(k * n_x, n_x);
      const auto& pi = dynamic_cast<const CausalState&>(cs.block()).model().pi_v;
      return 0.5 * eps.dot(pi.cwiseProduct(eps));
    };
    const auto F = [&](const Eigen::VectorXd& mu_v) {
      return F_v(mu_v, mu_x) + c[0] * child_F(0, share(0, mu_v), nullptr) +
             c[1] * child_F(1, share(1, mu_v), nullptr);
    };
    const Eigen::VectorXd mu_v = cs.xc;
    cs.in("mu_x") = mu_x;
    for (int i = 0; i < 2; ++i) {
      Eigen::VectorXd up;
      child_F(i, share(i, mu_v), &up);
      cs.in(fmt::format("below{}", i)) = up;  // the child's message, dF_i/d eta_i (eq. 5.4)
    }
    cs.output();
    const Eigen::VectorXd dx = cs.derivatives();
    Eigen::VectorXd D_mu = Eigen::VectorXd::Zero(n_v * L);  // D mu_v~ (eq. 2.6)
    D_mu.head(n_v * order) = mu_v.tail(n_v * order);
    const Eigen::VectorXd grad = (D_mu - dx) / kappa_v;
    CHECK(relative_error(grad, central_difference(F, mu_v), 1.0) < 1e-6);
    const Eigen::VectorXd grad_x = cs.out("grad_mu_x");
    CHECK(relative_error(grad_x,
                         central_difference(
                             [&](const Eigen::VectorXd& mx) { return F_v(mu_v, mx); }, mu_x),
                         1.0) < 1e-6);
    CHECK(cs.out("free_energy")[0] == Approx(F_v(mu_v, mu_x)).epsilon(1e-12));
    CHECK(cs.out("down0")[0] == mu_v[0]);
    CHECK(cs.out("down1")[0] == mu_v[1]);
  }
}

TEST_CASE("a causal_state block with a nonlinear g_v sends up the exact gradient at order 0",
          "[ai][branching]") {
  Driver cs(std::make_unique<CausalState>(make_params(
      "causal_state", {{"n_x", num(2)},
                       {"order", num(0)},
                       {"g_v", Value::strings({"mu[0] * cos(mu[1])", "mu[0] * sin(mu[1])"})},
                       {"pi_v", vec(Eigen::Vector2d(2.0, 0.5))},
                       {"mu_v0", vec(Eigen::Vector2d(0.3, -0.2))}})));
  const Eigen::Vector2d mu_x(0.7, 0.4);
  cs.in("mu_x") = mu_x;
  cs.in("below0") = Eigen::Vector2d(0.0, 0.0);
  cs.output();
  const auto F_v = [](const Eigen::VectorXd& mx) {
    const Eigen::Vector2d eps(0.3 - mx[0] * std::cos(mx[1]), -0.2 - mx[0] * std::sin(mx[1]));
    return 0.5 * (2.0 * eps[0] * eps[0] + 0.5 * eps[1] * eps[1]);
  };
  CHECK(relative_error(cs.out("grad_mu_x"), central_difference(F_v, mu_x), 1.0) < 1e-7);
  CHECK(cs.out("free_energy")[0] == Approx(F_v(mu_x)).epsilon(1e-12));
}

TEST_CASE("a causal_state block's mistakes are errors naming the parameter", "[ai][branching]") {
  const auto make = [](std::initializer_list<Entry> e) {
    return std::make_unique<CausalState>(make_params("causal_state", e));
  };
  CHECK_THROWS_WITH(make({{"n_x", num(2)}, {"order", num(1)}}), Catch::Contains("n_v"));
  CHECK_THROWS_WITH(make({{"n_x", num(2)},
                          {"order", num(1)},
                          {"n_v", num(2)},
                          {"children", mat(Eigen::MatrixXd{{0}, {2}})}}),
                    Catch::Contains("children") && Catch::Contains("not an index"));
  CHECK_THROWS_WITH(make({{"n_x", num(2)},
                          {"order", num(1)},
                          {"n_v", num(2)},
                          {"children", num(2)},
                          {"c", vec(Eigen::Vector3d(1, 1, 1))}}),
                    Catch::Contains("'c'") || Catch::Contains("c:"));
}

TEST_CASE("the branching Jackal example, its two branches tuned alike, is the hierarchical "
          "controller of diagrams/hierarchical.yaml to 1e-9, and pivots the robot",
          "[ai][branching][examples]") {
  // The hierarchical bottom layer's two wheels do not interact (G_y = I, dy/da = I,
  // diagonal precisions), so two one-wheel layers fed by a causal_state block compute
  // the same numbers; a wrong share, a swapped message or a missing c would not.
  const std::vector<Override> pivot = {{"cmd.after", "[0, 0, 0.4]"}, {"time.duration", "4"}};
  const RunResult h = run_yaml(source_text("diagrams/hierarchical.yaml"), pivot);
  std::string branching = source_text("examples/branching_jackal.yaml");
  const RunResult b = run_yaml(branching, pivot);
  REQUIRE(h.log.rows() == b.log.rows());
  for (int i = 0; i < 10; ++i) {
    const std::string col = fmt::format("plant.truth[{}]", i);
    INFO(col);
    CHECK(largest_difference(h.log.column(col), b.log.column(col)) < 1e-9);
  }
  for (int i = 0; i < 2; ++i) {
    CHECK(largest_difference(h.log.column(fmt::format("top.mu_v[{}]", i)),
                             b.log.column(fmt::format("wheels.mu_v[{}]", i))) < 1e-9);
    CHECK(largest_difference(h.log.column(fmt::format("bottom.action[{}]", i)),
                             b.log.column(fmt::format("pwm.out[{}]", i))) < 1e-9);
  }
  CHECK(largest_difference(h.log.column("bottom.mu_x[0]"), b.log.column("left.mu_x[0]")) < 1e-9);
  CHECK(largest_difference(h.log.column("bottom.mu_x[1]"), b.log.column("right.mu_x[0]")) < 1e-9);
  CHECK(largest_difference(h.log.column("top.mu_x[2]"), b.log.column("top.mu_x[2]")) < 1e-9);
  // The pivot: on the spot (v ~ 0), turning at about the command, the wheels opposite.
  CHECK(std::abs(mean_over(b, "plant.truth[0]", 3, 4)) < 0.01);
  CHECK(mean_over(b, "plant.truth[2]", 3, 4) == Approx(0.4).margin(0.08));
  CHECK(mean_over(b, "plant.truth[3]", 3, 4) < -1.0);
  CHECK(mean_over(b, "plant.truth[4]", 3, 4) > 1.0);
}

TEST_CASE("the branching Jackal example drives the thesis' circle with its two wheel layers",
          "[ai][branching][examples]") {
  const RunResult r = run_yaml(source_text("examples/branching_jackal.yaml"), {{"time.duration", "4"}});
  REQUIRE(r.stats.completed);
  // v = 0.2 m/s, omega = 0.4 rad/s; omega a little short as the thesis' hierarchical
  // controller is (its top's belief weighs the wheels against the prior, ch. 7).
  CHECK(mean_over(r, "plant.truth[0]", 3, 4) == Approx(0.2).margin(0.02));
  CHECK(mean_over(r, "plant.truth[2]", 3, 4) == Approx(0.4).margin(0.08));
  // Each side's layer follows its own share of the causal states.
  CHECK(mean_over(r, "left.mu_x[0]", 3, 4) == Approx(mean_over(r, "wheels.mu_v[0]", 3, 4)).margin(0.05));
  CHECK(mean_over(r, "right.mu_x[0]", 3, 4) == Approx(mean_over(r, "wheels.mu_v[1]", 3, 4)).margin(0.05));
  CHECK(mean_over(r, "plant.truth[4]", 3, 4) > mean_over(r, "plant.truth[3]", 3, 4) + 1.0);
}

namespace {

// examples/two_layer.yaml with the top's causal states in causal_state blocks whose
// G_v is written out (rows of body_to_wheels, eq. 4.6): `causal` is the blocks, the
// wires from them to the bottom layer and back, and the signal that replaces top.down.
RunResult two_layer_with(const std::string& causal, const std::string& wires,
                         const std::string& down) {
  std::string yaml = replaced(source_text("examples/two_layer.yaml"), "\nblocks:\n",
                              "\nblocks:\n" + causal);
  yaml = replaced(yaml, "  - top.down -> bottom.prior\n  - bottom.up -> top.below\n", wires);
  yaml = replaced_all(yaml, "top.down", down);
  std::vector<Override> taken_out = {{"time.duration", "3"}, {"top.external_causes", "true"}};
  for (const char* name : {"G_v_kinematics", "r", "b", "sigma_v", "kappa_v", "c"})
    taken_out.push_back({fmt::format("top.{}", name), "~"});
  return run_yaml(yaml, taken_out);
}

// Row `wheel` (0 left, 1 right) of body_to_wheels for examples/two_layer.yaml's r, b.
std::string wheel_row(int wheel) {
  const double r = 0.098, b = 0.5621;
  return fmt::format("[{:.17g}, 0, {:.17g}]", 1 / r, (wheel == 0 ? -1 : 1) * b / (2 * r));
}

// A causal_state block named `name` over the top's mu_x with the given rows of G_v.
std::string causal_block(const std::string& name, const std::string& rows) {
  return fmt::format(
      "  {}: {{type: causal_state, n_x: 3, order: 3, G_v: [{}],\n"
      "       sigma_v: [1, 100, 1.0e4, 1.0e6], kappa_v: 10.0, c: 0.05, rate: 500}}\n",
      name, rows);
}

// Two one-wheel causal_state blocks, the bottom's prior their mux and its message up
// split back by selectors; `mux_order` and `select` say which block goes where.
RunResult muxed_two_layer(const std::string& mux_order, const std::string& select_left,
                          const std::string& select_right) {
  const std::string blocks =
      causal_block("cs_left", wheel_row(0)) + causal_block("cs_right", wheel_row(1)) +
      "  priors: {type: mux, sizes: [1, 1]}\n"
      "  up_left: {type: selector, indices: [" + select_left + "]}\n"
      "  up_right: {type: selector, indices: [" + select_right + "]}\n"
      "  causes: {type: sum, signs: \"++\"}\n";
  const std::string wires = mux_order +
                            "  - priors.out -> bottom.prior\n"
                            "  - bottom.up -> up_left.in\n  - bottom.up -> up_right.in\n"
                            "  - up_left.out -> cs_left.below0\n"
                            "  - up_right.out -> cs_right.below0\n"
                            "  - top.mu_x -> cs_left.mu_x\n  - top.mu_x -> cs_right.mu_x\n"
                            "  - cs_left.grad_mu_x -> causes.in1\n"
                            "  - cs_right.grad_mu_x -> causes.in2\n"
                            "  - causes.out -> top.causes\n";
  return two_layer_with(blocks, wires, "priors.out");
}

const char* const mux_in_order =
    "  - cs_left.down0 -> priors.in1\n  - cs_right.down0 -> priors.in2\n";
const char* const mux_swapped =
    "  - cs_right.down0 -> priors.in1\n  - cs_left.down0 -> priors.in2\n";

// How far a wrongly wired mux diagram is from `reference`: its largest column
// difference, or infinity when it diverges (the engine stops it).
double wrong_wiring_difference(const RunResult& reference, const std::string& mux_order,
                               const std::string& select_left, const std::string& select_right) {
  try {
    return largest_column_difference(reference,
                                     muxed_two_layer(mux_order, select_left, select_right));
  } catch (const DivergenceError&) {
    return std::numeric_limits<double>::infinity();
  }
}

}  // namespace

TEST_CASE("a layer whose prior is a mux of two causal_state blocks, its message up split "
          "back by selectors, is the layer fed by one block of both rows to 1e-9",
          "[ai][branching]") {
  // Diagonal Pi_v: each component of mu_v~ flows on its own row of G_v (eq. 5.2, 5.4),
  // and dF_v/dmu_x~ (eq. 5.5) is the sum of the rows' parts, so the wheels' causal
  // states in two blocks are the same equations as in one.
  const RunResult one = two_layer_with(
      causal_block("cs", wheel_row(0) + ", " + wheel_row(1)),
      "  - cs.down0 -> bottom.prior\n  - bottom.up -> cs.below0\n"
      "  - top.mu_x -> cs.mu_x\n  - cs.grad_mu_x -> top.causes\n",
      "cs.down0");
  const RunResult muxed = muxed_two_layer(mux_in_order, "0", "1");
  CHECK(largest_column_difference(one, muxed) < 1e-9);
  for (int i = 0; i < 2; ++i)
    CHECK(largest_difference(one.log.column(fmt::format("cs.down0[{}]", i)),
                             muxed.log.column(fmt::format("priors.out[{}]", i))) < 1e-9);
  // Wired wrong, it is another controller (here one that diverges): the wheels'
  // priors swapped in the mux, or each block given the other wheel's message.
  CHECK(wrong_wiring_difference(one, mux_swapped, "0", "1") > 1e-2);
  CHECK(wrong_wiring_difference(one, mux_in_order, "1", "0") > 1e-2);
}
