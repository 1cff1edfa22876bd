// `aidrive fit FILE`: estimates a diagram's parameters from recordings by weighted
// nonlinear least squares (Ceres' Levenberg-Marquardt on the scaled parameters, the
// Jacobian by finite differences of whole simulations run in parallel), then reports
// each parameter with its standard uncertainty from the Jacobian at the optimum,
// says which are not identified by the data, scores every compared signal (R^2) on
// the fitted and the held-out recordings, and writes figures, an overlay YAML and a
// journal of every evaluation (docs/fitting.md).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "analysis/fit_spec.hpp"
#include "engine/registry.hpp"

namespace aidrive {

struct FitOptions {
  int jobs = 1;          ///< simulations in parallel
  bool figures = true;
  std::string out;       ///< output folder; empty: the fit file's `out`
  std::function<void(const std::string&)> progress;  ///< one line per iteration
};

struct FitEstimate {
  std::string name;
  double start = 0, value = 0;
  double sigma = 0;         ///< standard uncertainty; +inf along a flat direction
  bool identified = true;   ///< false: relative uncertainty > 1 or on a flat direction
  bool at_bound = false;    ///< the optimum lies on a bound (sigma then means little)
  std::string note;         ///< why it is not identified
};

struct FitScore {
  std::string recording, signal, column;
  bool validation = false;
  std::size_t samples = 0;
  double r2 = 0, rms = 0;  ///< R^2 = 1 - SS_res / SS_tot; rms of simulated - recorded
};

struct FitResult {
  std::vector<FitEstimate> estimates;
  std::vector<FitScore> scores;
  double cost_start = 0, cost = 0;  ///< sum of squared weighted residuals / 2
  int iterations = 0, evaluations = 0;
  std::string termination;
  std::size_t residuals = 0;
  double residual_sigma = 0;          ///< sqrt(SSE / (m - n)), weighted units
  std::vector<double> singular_values;  ///< of the scaled Jacobian, descending
  std::vector<std::string> warnings;
  std::string out;  ///< where the outputs went
};

FitResult run_fit(const FitSpec& spec, const Registry& registry, const FitOptions& options);

/// The uncertainty part of run_fit, on its own for tests: from the Jacobian J of the
/// weighted residuals r in the scaled parameters x = p / scale, at the optimum.
/// Fills sigma, identified and note of `estimates` (value, name set), the singular
/// values and warnings of `result`.
void estimate_uncertainty(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                          const std::vector<double>& scale,
                          std::vector<FitEstimate>& estimates, FitResult& result);

}  // namespace aidrive
