#include "blocks/generic/expression.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "blocks/generic/common.hpp"
#include "expr/parameters.hpp"

namespace aidrive {

BlockDoc Expression::doc() {
  return {"expression",
          "Outputs as expressions of named inputs (and, with dx, a continuous state x): "
          "y = g(u, x, t), dx/dt = f(u, x, t); + - * / ^, sin cos tan asin acos atan exp log "
          "sqrt tanh abs pow atan2 min max, numbers and the diagram's params: by name; exact "
          "Jacobians by automatic differentiation (docs/diagrams.md, Expressions)",
          {{"inputs", "[u]",
            "names of the input ports, e.g. [u, w]; each is a vector used as name[i] (sizes "
            "from the wires); [] = none"},
           {"y", "", "output expressions, one per element of y, e.g. [\"x[0]\", \"2 * u[1]\"]"},
           {"dx", "none (no state)",
            "state derivative expressions, one per element of the state x (used as x[i])"},
           {"x0", "0", "initial state: a number or a list of one per dx expression"}},
          {{"u", "from the wire",
            "the input (a vector, u[i]) unless `inputs` names the ports, each used as name[i]"}},
          {{"y", "number of y expressions", "y"}}};
}

namespace {
bool identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}
}  // namespace

Expression::Expression(const Params& p) : params_(p) {
  input_names_ = p.has("inputs") ? p.strings("inputs") : std::vector<std::string>{"u"};
  const auto& fn = expr::function_names();
  for (std::size_t i = 0; i < input_names_.size(); ++i) {
    const std::string& n = input_names_[i];
    p.require(identifier(n), "inputs", fmt::format("'{}' is not a name (letters, digits, _)", n));
    p.require(n != "x" && n != "t", "inputs", fmt::format("'{}' is the state or the time", n));
    p.require(std::find(fn.begin(), fn.end(), n) == fn.end(), "inputs",
              fmt::format("'{}' is a function", n));
    p.require(!p.constants().count(n), "inputs",
              fmt::format("'{}' is also a parameter in params:", n));
    p.require(std::find(input_names_.begin(), input_names_.begin() + static_cast<long>(i), n) ==
                  input_names_.begin() + static_cast<long>(i),
              "inputs", fmt::format("'{}' is named twice", n));
  }
  if (p.has("dx")) n_x_ = static_cast<int>(expr::expressions(p, "dx").size());
  n_y_ = static_cast<int>(expr::expressions(p, "y").size());
  // Syntax and names now (sizes of the inputs are known at configure()).
  const std::vector<int> unknown(input_names_.size(), -1);
  const auto uses = expr::check_parameter(p, "y", expr::symbols(p, variables(unknown)));
  y_uses_input_.assign(input_names_.size(), false);
  for (const auto& u : uses)
    for (std::size_t i = 0; i < input_names_.size(); ++i) y_uses_input_[i] = y_uses_input_[i] || u[i];
  if (n_x_ > 0) {
    expr::check_parameter(p, "dx", expr::symbols(p, variables(unknown)));
    const Vector x0 = p.vector("x0", Vector::Zero(n_x_));
    p.require(p.broadcasts("x0") || x0.size() == n_x_, "x0",
              fmt::format("must be a number or a list of {} (one per dx), got {}", n_x_, x0.size()));
    x0_ = broadcast(x0, n_x_);
  } else {
    p.require(!p.has("x0"), "x0", "has no effect without dx");
  }
  for (const auto& n : input_names_) add_input(n);
  add_output("y", n_y_);
  scratch_ = Vector::Zero(n_x_);
  y_scratch_ = Vector::Zero(n_y_);
}

std::vector<expr::Variable> Expression::variables(const std::vector<int>& sizes) const {
  std::vector<expr::Variable> v;
  for (std::size_t i = 0; i < input_names_.size(); ++i) v.push_back({input_names_[i], sizes[i]});
  if (n_x_ > 0) v.push_back({"x", n_x_});
  v.push_back({"t", 1, true});
  return v;
}

void Expression::configure(const std::vector<int>& in, const std::vector<int>&) {
  const expr::Symbols s = expr::symbols(params_, variables(in));
  y_.emplace(expr::compile_parameter(params_, "y", s));
  if (n_x_ > 0) dx_.emplace(expr::compile_parameter(params_, "dx", s));
  dy_dz_ = Eigen::MatrixXd::Zero(n_y_, y_->program().inputs());
  if (n_x_ > 0) dx_dz_ = Eigen::MatrixXd::Zero(n_x_, dx_->program().inputs());
}

bool Expression::feedthrough(int, int in) const {
  return y_uses_input_.at(static_cast<std::size_t>(in));
}

void Expression::initial_state(VecMap xc, VecMap) const {
  xc = x0_;
}

// z = [inputs...; x; t] into the evaluator's input vector.
void Expression::load(const Context& c, expr::Evaluator& e) const {
  int at = 0;
  for (std::size_t i = 0; i < input_names_.size(); ++i) {
    const Vector& u = c.u(i);
    e.set_input(at, u.data(), static_cast<int>(u.size()));
    at += static_cast<int>(u.size());
  }
  e.set_input(at, c.xc.data(), static_cast<int>(c.xc.size()));
  e.input()[at + c.xc.size()] = c.t;
}

void Expression::output(const Context& c, std::span<Vector> y) {
  load(c, *y_);
  y_->values(y[0].data());
}

void Expression::derivatives(const Context& c, VecMap dxc) {
  load(c, *dx_);
  dx_->values(dxc.data());
}

void Expression::split(const Context& c, const Eigen::MatrixXd& dz, Eigen::MatrixXd* d_du,
                       Eigen::MatrixXd& d_dx) const {
  Eigen::Index column = 0;
  for (std::size_t i = 0; i < input_names_.size(); ++i) {
    const Eigen::Index m = c.u(i).size();
    d_du[i] = dz.middleCols(column, m);
    column += m;
  }
  d_dx = dz.middleCols(column, n_x_);
}

void Expression::jacobian(const Context& c, BlockJacobian& J) {
  load(c, *y_);
  y_->jacobian(y_scratch_.data(), dy_dz_.data(), static_cast<int>(dy_dz_.rows()));
  split(c, dy_dz_, J.dy_du.data(), J.dy_dx[0]);  // the one output y: dy_du[0 * inputs + i]
  if (n_x_ == 0) return;
  load(c, *dx_);
  dx_->jacobian(scratch_.data(), dx_dz_.data(), static_cast<int>(dx_dz_.rows()));
  split(c, dx_dz_, J.dx_du.data(), J.dx_dx);
}

}  // namespace aidrive
