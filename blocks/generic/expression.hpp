// expression: outputs (and optionally state derivatives) written as expressions
// of named inputs, a state x, time t and the diagram's params: numbers, e.g. a
// pendulum  dx: ["x[1]", "-g / l * sin(x[0]) + u[0]"],  y: ["x[0]"].
// Compiled once to a tape with exact Jacobians (expr/expr.hpp).
#pragma once

#include <memory>
#include <optional>

#include "engine/registry.hpp"
#include "expr/expr.hpp"

namespace aidrive {

class Expression : public Block {
 public:
  explicit Expression(const Params& p);
  static BlockDoc doc();
  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  int continuous_state_size() const override { return n_x_; }
  bool feedthrough(int out, int in) const override;
  void initial_state(VecMap xc, VecMap xd) const override;
  void output(const Context& c, std::span<Vector> y) override;
  void derivatives(const Context& c, VecMap dxc) override;
  /// Exact partial derivatives by the tape's automatic differentiation.
  bool has_jacobian() const override { return true; }
  void jacobian(const Context& c, BlockJacobian& J) override;

 private:
  std::vector<expr::Variable> variables(const std::vector<int>& sizes) const;
  void load(const Context& c, expr::Evaluator& e) const;
  /// The columns of dz (z = [every input, in the order of `inputs`; x; t]) split
  /// into d/du for each input and d/dx; t's column is not needed.
  void split(const Context& c, const Eigen::MatrixXd& dz, Eigen::MatrixXd* d_du,
             Eigen::MatrixXd& d_dx) const;

  Params params_;
  std::vector<std::string> input_names_;
  int n_y_ = 0, n_x_ = 0;
  std::vector<bool> y_uses_input_;
  Vector x0_;
  std::optional<expr::Evaluator> y_, dx_;
  Vector scratch_, y_scratch_;  // values beside the Jacobians
  Eigen::MatrixXd dy_dz_, dx_dz_;  // sized at configure()
};

}  // namespace aidrive
