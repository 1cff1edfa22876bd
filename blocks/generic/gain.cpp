#include "blocks/generic/gain.hpp"

#include <fmt/format.h>

#include "blocks/generic/common.hpp"

namespace aidrive {

BlockDoc Gain::doc() {
  return {"gain",
          "Multiplies its input by k: a number (any size), a list (element-wise) or a matrix "
          "(a list of rows: out = K in).",
          {{"k", "", "a number, a list of per-element gains, or a matrix given as a list of rows"}},
          {{"in", "n", "input; n = cols of K, the size of a list k, or from the wire"}},
          {{"out", "m", "k in; m = rows of K, else n"}}};
}

Gain::Gain(const Params& p) : params_(p) {
  const Value& k = p.value("k");
  if (const double* d = std::get_if<double>(&k.data)) {
    kind_ = Kind::scalar;
    k_ = *d;
  } else if (std::holds_alternative<Eigen::VectorXd>(k.data)) {
    kind_ = Kind::elementwise;
    k_diag_ = p.vector("k");
    p.require(k_diag_.size() > 0, "k", "must not be empty");
  } else if (std::holds_alternative<Eigen::MatrixXd>(k.data)) {
    kind_ = Kind::matrix;
    K_ = p.matrix("k");
    p.require(K_.size() > 0, "k", "must not be empty");
  } else {
    p.fail("k", "expected a number, a list or a matrix (a list of rows), got " + k.kind());
  }
  // Sizes fixed by k are declared, so that the engine checks them on the wire.
  const int in_size = kind_ == Kind::matrix        ? static_cast<int>(K_.cols())
                      : kind_ == Kind::elementwise ? static_cast<int>(k_diag_.size())
                                                   : -1;
  const int out_size = kind_ == Kind::matrix ? static_cast<int>(K_.rows()) : in_size;
  add_input("in", in_size);
  add_output("out", out_size);
}

void Gain::infer_sizes(std::vector<int>& in, std::vector<int>& out) const {
  if (kind_ == Kind::scalar) same_size(in[0], out[0]);
}

void Gain::configure(const std::vector<int>& in, const std::vector<int>& out) {
  switch (kind_) {
    case Kind::scalar:
      require_port_size(params_, "output", "out", out[0], in[0],
                        fmt::format("input 'in' has size {}", in[0]));
      break;
    case Kind::elementwise: {
      const int n = static_cast<int>(k_diag_.size());
      const std::string why = fmt::format("k is a list of {}", n);
      require_port_size(params_, "input", "in", in[0], n, why);
      require_port_size(params_, "output", "out", out[0], n, why);
      break;
    }
    case Kind::matrix: {
      const std::string why = fmt::format("k is {}x{}", K_.rows(), K_.cols());
      require_port_size(params_, "input", "in", in[0], static_cast<int>(K_.cols()), why);
      require_port_size(params_, "output", "out", out[0], static_cast<int>(K_.rows()), why);
      break;
    }
  }
}

void Gain::output(const Context& c, std::span<Vector> y) {
  const Vector& u = c.u(0);
  switch (kind_) {
    case Kind::scalar:
      y[0] = k_ * u;
      break;
    case Kind::elementwise:
      y[0] = k_diag_.cwiseProduct(u);
      break;
    case Kind::matrix:
      y[0].noalias() = K_ * u;
      break;
  }
}

// d out / d in = k I, diag(k) or K.
void Gain::jacobian(const Context&, BlockJacobian& J) {
  Eigen::MatrixXd& D = J.dy_du_of(0, 0);
  switch (kind_) {
    case Kind::scalar:
      D.diagonal().setConstant(k_);
      break;
    case Kind::elementwise:
      D.diagonal() = k_diag_;
      break;
    case Kind::matrix:
      D = K_;
      break;
  }
}

}  // namespace aidrive
