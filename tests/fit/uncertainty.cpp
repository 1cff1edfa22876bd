// The uncertainty of fitted parameters from the Jacobian at the optimum.
#include <catch2/catch.hpp>
#include <cmath>

#include "analysis/fit.hpp"

using namespace aidrive;

namespace {
std::vector<FitEstimate> named(std::initializer_list<std::pair<const char*, double>> p) {
  std::vector<FitEstimate> out;
  for (const auto& [name, value] : p) {
    FitEstimate e;
    e.name = name;
    e.value = value;
    out.push_back(e);
  }
  return out;
}
}  // namespace

TEST_CASE("fit uncertainty: sigma^2 (J^T J)^-1 with sigma^2 the residual variance, in the "
          "parameters' units",
          "[fit]") {
  // Two independent parameters, J = [[2, 0], [0, 4], [0, 0], [0, 0]] in scaled units.
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(4, 2);
  J(0, 0) = 2;
  J(1, 1) = 4;
  Eigen::VectorXd r(4);
  r << 0.1, -0.1, 0.1, -0.1;  // SSE 0.04 over 4 - 2 degrees of freedom: s^2 = 0.02
  auto est = named({{"a", 1.0}, {"b", 3.0}});
  FitResult result;
  estimate_uncertainty(J, r, {0.5, 2.0}, est, result);
  CHECK(result.residual_sigma == Approx(std::sqrt(0.02)));
  CHECK(est[0].sigma == Approx(0.5 * std::sqrt(0.02) / 2));
  CHECK(est[1].sigma == Approx(2.0 * std::sqrt(0.02) / 4));
  CHECK(est[0].identified);
  CHECK(est[1].identified);
  CHECK(result.warnings.empty());
}

TEST_CASE("fit uncertainty: parameters that only act together are on a flat direction, "
          "not given a number",
          "[fit]") {
  // The residuals see only a + b: J's columns are equal, J^T J is singular.
  Eigen::MatrixXd J(3, 3);
  J << 1, 1, 0.5, 2, 2, -1, 3, 3, 2;
  Eigen::VectorXd r(3);
  r << 0.01, -0.02, 0.01;
  auto est = named({{"a", 1.0}, {"b", 1.0}, {"c", 2.0}});
  FitResult result;
  estimate_uncertainty(J, r, {1, 1, 1}, est, result);
  CHECK_FALSE(est[0].identified);
  CHECK_FALSE(est[1].identified);
  CHECK(est[2].identified);
  REQUIRE(result.warnings.size() == 1);
  CHECK_THAT(result.warnings[0],
             Catch::Matchers::Contains("0.71 a") && Catch::Matchers::Contains("0.71 b"));
}

TEST_CASE("fit uncertainty: a parameter the data barely see has a relative uncertainty above "
          "1 and is not identified",
          "[fit]") {
  Eigen::MatrixXd J(3, 2);
  J << 1, 1e-4, 0, 2e-4, 1, -1e-4;  // b moves the residuals 10^4 times less than a
  Eigen::VectorXd r(3);
  r << 0.1, -0.1, 0.05;
  auto est = named({{"a", 1.0}, {"b", 1.0}});
  FitResult result;
  estimate_uncertainty(J, r, {1, 1}, est, result);
  CHECK(est[0].identified);
  CHECK_FALSE(est[1].identified);
  CHECK(est[1].sigma > 1.0);
  CHECK_THAT(est[1].note, Catch::Matchers::Contains("relative uncertainty"));
}
