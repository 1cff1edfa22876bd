// Checks a block's Jacobian hook (Block::jacobian) against central finite
// differences of its own output() and derivatives().
#pragma once

#include <random>
#include <string>
#include <vector>

#include "engine/block.hpp"

namespace aidrive::test {

/// The worst disagreement between jacobian() and central differences at (t,
/// xc, u), each entry relative to max(1, |difference quotient|); `where` names
/// that entry ("d derivatives[2] / d input 'twist'[0]: 3.1 vs 3.2"). Feedthrough
/// entries only for dy/du. The block must be configured with these sizes
/// (`out`: its output sizes as configured).
double jacobian_error(Block& b, const std::vector<int>& out, const std::vector<Vector>& u,
                      const Vector& xc, const Vector& xd, double t, std::string& where);

/// The largest |a - b| of any entry, relative to max(1, |b|): two Jacobians of a
/// diagram (assembled and differenced) compared.
double worst_entry_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

/// Uniform in [lo, hi] per element.
Vector uniform_vector(std::mt19937& rng, Eigen::Index n, double lo, double hi);

}  // namespace aidrive::test
