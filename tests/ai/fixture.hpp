// Test fixture for the active inference blocks: builds Params without YAML and
// drives one block the way the engine does (sizes, configure, state, calls).
#pragma once

#include <functional>
#include <initializer_list>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "engine/block.hpp"
#include "engine/params.hpp"

namespace aidrive::test {

using Entry = std::pair<std::string, Value>;
/// Params of a block named "b" of `type`.
Params make_params(const std::string& type, std::initializer_list<Entry> entries);
Value num(double x);
Value vec(const Eigen::VectorXd& v);
Value mat(const Eigen::MatrixXd& m);
Value str(const std::string& s);

/// One block with its inputs, states and outputs, called by hand.
class Driver {
 public:
  /// `in_sizes` overrides unknown (-1) input sizes.
  explicit Driver(std::unique_ptr<Block> block, std::vector<int> in_sizes = {});
  Block& block() { return *block_; }
  Vector& in(const std::string& name);
  const Vector& out(const std::string& name) const;
  void output(double t = 0.0);
  const Vector& derivatives(double t = 0.0);
  void update(double t = 0.0);  ///< xd <- next discrete state
  Vector xc, xd;

 private:
  Context context(double t);
  std::unique_ptr<Block> block_;
  std::vector<Vector> u_, y_;
  std::vector<const Vector*> u_ptrs_;
  Vector dxc_, xd_next_;
};

/// Uniform random vector / matrix in [lo, hi].
Eigen::VectorXd random_vector(std::mt19937& rng, int n, double lo = -1.0, double hi = 1.0);
Eigen::MatrixXd random_matrix(std::mt19937& rng, int rows, int cols, double lo = -1.0,
                              double hi = 1.0);

/// Central finite difference (step 1e-5) of f at x, element by element: the
/// reference for every analytic gradient.
Eigen::VectorXd central_difference(const std::function<double(const Eigen::VectorXd&)>& f,
                                   const Eigen::VectorXd& x);
/// |a - reference| / max(|reference|, floor) (2-norms): relative, or absolute where
/// the reference is smaller than `floor`.
double relative_error(const Eigen::VectorXd& a, const Eigen::VectorXd& reference,
                      double floor = 1e-300);

}  // namespace aidrive::test
