#include "blocks/generic/sum.hpp"

#include <fmt/format.h>

#include "blocks/generic/common.hpp"

namespace aidrive {

namespace {
const char* const default_signs = "++";
}  // namespace

BlockDoc Sum::doc() {
  return {"sum",
          "Adds or subtracts its inputs element-wise: out = s1 in1 + s2 in2 + ...",
          {{"signs", fmt::format("\"{}\"", default_signs),
            "one '+' or '-' per input, e.g. \"+-\" for in1 - in2"}},
          {{"in1, in2, ...", "n", "one input per sign, all of size n (from any wire)"}},
          {{"out", "n", "the signed sum"}}};
}

Sum::Sum(const Params& p) : params_(p) {
  const std::string signs = p.string("signs", default_signs);
  p.require(!signs.empty(), "signs", "must have at least one '+' or '-'");
  for (char s : signs) {
    p.require(s == '+' || s == '-', "signs",
              fmt::format("may only contain '+' and '-', got \"{}\"", signs));
    signs_.push_back(s == '+' ? 1.0 : -1.0);
    add_input(fmt::format("in{}", signs_.size()), -1);
  }
  add_output("out", -1);
}

void Sum::infer_sizes(std::vector<int>& in, std::vector<int>& out) const {
  // The first known input sets the size (configure() reports any other that differs).
  int n = out[0];
  for (auto it = in.rbegin(); it != in.rend(); ++it)
    if (*it >= 0) n = *it;
  if (n < 0) return;
  for (int& s : in)
    if (s < 0) s = n;
  if (out[0] < 0) out[0] = n;
}

void Sum::configure(const std::vector<int>& in, const std::vector<int>& out) {
  for (std::size_t i = 1; i < in.size(); ++i)
    require_port_size(params_, "input", inputs()[i].name, in[i], in[0],
                      fmt::format("input '{}' has size {}", inputs()[0].name, in[0]));
  require_port_size(params_, "output", "out", out[0], in[0],
                    fmt::format("the inputs have size {}", in[0]));
}

// One pass over the elements for the common two-input sum (a - b, a + b).
void Sum::output(const Context& c, std::span<Vector> y) {
  if (signs_.size() == 2) {
    y[0].noalias() = signs_[0] * c.u(0) + signs_[1] * c.u(1);
    return;
  }
  y[0] = signs_[0] * c.u(0);
  for (std::size_t i = 1; i < signs_.size(); ++i) y[0] += signs_[i] * c.u(i);
}

// d out / d in_i = s_i I.
void Sum::jacobian(const Context&, BlockJacobian& J) {
  for (std::size_t i = 0; i < signs_.size(); ++i)
    J.dy_du_of(0, static_cast<int>(i)).diagonal().setConstant(signs_[i]);
}

}  // namespace aidrive
