#include "blocks/generic/state_space.hpp"

#include <fmt/format.h>

#include "blocks/generic/common.hpp"

namespace aidrive {

BlockDoc StateSpace::doc() {
  return {"state_space",
          "Continuous linear system dx/dt = A x + B u, y = C x + D u (matrices as lists of rows).",
          {{"A", "", "n x n state matrix"},
           {"B", "", "n x m input matrix"},
           {"C", "", "p x n output matrix"},
           {"D", "zero", "p x m feedthrough matrix (nonzero D makes out depend on in directly)"},
           {"initial", "zero", "initial state x(0): a list of n (a number broadcasts)"}},
          {{"in", "m (cols of B)", "u"}},
          {{"out", "p (rows of C)", "y"}}};
}

namespace {
std::string shape(const Eigen::MatrixXd& m) {
  return fmt::format("{}x{}", m.rows(), m.cols());
}
}  // namespace

StateSpace::StateSpace(const Params& p)
    : params_(p), A_(p.matrix("A")), B_(p.matrix("B")), C_(p.matrix("C")) {
  const auto n = A_.rows();
  p.require(n > 0 && A_.cols() == n, "A",
            fmt::format("must be square and non-empty, got {}", shape(A_)));
  p.require(
      B_.rows() == n && B_.cols() > 0, "B",
      fmt::format("must have {} rows (like A) and at least one column, got {}", n, shape(B_)));
  p.require(
      C_.cols() == n && C_.rows() > 0, "C",
      fmt::format("must have {} columns (like A) and at least one row, got {}", n, shape(C_)));
  D_ = p.matrix("D", Eigen::MatrixXd::Zero(C_.rows(), B_.cols()));
  p.require(D_.rows() == C_.rows() && D_.cols() == B_.cols(), "D",
            fmt::format("must be {}x{} (rows of C x cols of B), got {}", C_.rows(), B_.cols(),
                        shape(D_)));
  has_feedthrough_ = (D_.array() != 0.0).any();
  const Vector initial = p.vector("initial", Vector::Zero(n));
  p.require(p.broadcasts("initial") || initial.size() == n, "initial",
            fmt::format("must be a number or a list of size {} (rows of A), got size {}", n,
                        initial.size()));
  initial_ = broadcast(initial, static_cast<int>(n));
  add_input("in", static_cast<int>(B_.cols()));
  add_output("out", static_cast<int>(C_.rows()));
}

void StateSpace::configure(const std::vector<int>& in, const std::vector<int>& out) {
  require_port_size(params_, "input", "in", in[0], static_cast<int>(B_.cols()),
                    "B is " + shape(B_));
  require_port_size(params_, "output", "out", out[0], static_cast<int>(C_.rows()),
                    "C is " + shape(C_));
}

bool StateSpace::feedthrough(int, int) const {
  return has_feedthrough_;
}

void StateSpace::initial_state(VecMap xc, VecMap) const {
  xc = initial_;
}

void StateSpace::output(const Context& c, std::span<Vector> y) {
  y[0].noalias() = C_ * c.xc;
  if (has_feedthrough_) y[0].noalias() += D_ * c.u(0);
}

void StateSpace::derivatives(const Context& c, VecMap dxc) {
  dxc.noalias() = A_ * c.xc;
  dxc.noalias() += B_ * c.u(0);
}

// The system's own matrices: dx/dt = A x + B u, y = C x + D u.
void StateSpace::jacobian(const Context&, BlockJacobian& J) {
  J.dx_dx = A_;
  J.dx_du[0] = B_;
  J.dy_dx[0] = C_;
  J.dy_du_of(0, 0) = D_;
}

}  // namespace aidrive
