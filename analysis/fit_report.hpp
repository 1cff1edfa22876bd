// The outputs of a fit (analysis/fit.hpp), in its folder: fit.yaml (the estimates,
// their uncertainties and identifiability, R^2 per signal, warnings), overlay.yaml
// (the fitted values as a block's parameter file that includes the original),
// <recording>/fit.csv and fit.png (simulated against recorded, and the residuals).
#pragma once

#include <vector>

#include "analysis/fit.hpp"
#include "analysis/fit_model.hpp"

namespace aidrive {

/// Simulates every recording at the fitted values p, scores it (result.scores) and
/// writes the files above.
void write_fit_outputs(const FitModel& model, const std::vector<double>& p, bool figures,
                       FitResult& result);

/// R^2 = 1 - sum (s - y)^2 / sum (y - mean y)^2 of simulated s against recorded y.
double r_squared(const std::vector<double>& simulated, const std::vector<double>& recorded);

}  // namespace aidrive
