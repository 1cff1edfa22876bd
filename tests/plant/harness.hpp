// Calls one block directly, the way the engine would, without a diagram:
// sizes are inferred from the given input sizes, states and ports allocated.
#pragma once

#include <memory>
#include <vector>

#include "engine/block.hpp"
#include "engine/params.hpp"

namespace aidrive::test {

/// Parameters written in C++ for a unit test.
inline Params params(const std::string& type,
                     std::initializer_list<std::pair<const char*, Value>> values) {
  Params p("blk", type, "test");
  for (const auto& [name, v] : values) p.set(name, v);
  return p;
}
inline Value num(double x) {
  return Value::number(x);
}
inline Value vec(std::initializer_list<double> xs) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(xs.size()));
  Eigen::Index i = 0;
  for (double x : xs) v[i++] = x;
  return Value::vector(v);
}

class BlockHarness {
 public:
  BlockHarness(std::unique_ptr<Block> b, const std::vector<int>& input_sizes)
      : block(std::move(b)) {
    std::vector<int> in = input_sizes, out;
    for (const auto& p : block->outputs()) out.push_back(p.size);
    for (std::size_t i = 0; i < in.size(); ++i)
      if (block->inputs()[i].size >= 0) in[i] = block->inputs()[i].size;
    for (int k = 0; k < 10; ++k) block->infer_sizes(in, out);
    block->configure(in, out);
    for (int s : in) inputs.push_back(Vector::Zero(s));
    for (int s : out) outputs.push_back(Vector::Zero(s));
    xc = Vector::Zero(block->continuous_state_size());
    dxc = Vector::Zero(xc.size());
    xd = Vector::Zero(block->discrete_state_size());
    block->initial_state(VecMap(xc.data(), xc.size()), VecMap(xd.data(), xd.size()));
    block->start();
  }
  Context context(double t = 0.0) {
    pointers.clear();
    for (const auto& u : inputs) pointers.push_back(&u);
    return Context{t, std::span<const Vector* const>(pointers.data(), pointers.size()),
                   ConstVecMap(xc.data(), xc.size()), ConstVecMap(xd.data(), xd.size())};
  }
  void output(double t = 0.0) { block->output(context(t), outputs); }
  const Vector& derivatives(double t = 0.0) {
    block->derivatives(context(t), VecMap(dxc.data(), dxc.size()));
    return dxc;
  }
  /// One sample hit of a discrete block: output, then the state update.
  void hit(double t = 0.0) {
    output(t);
    Vector next = xd;
    block->update(context(t), VecMap(next.data(), next.size()));
    xd = next;
  }

  std::unique_ptr<Block> block;
  std::vector<Vector> inputs, outputs;
  Vector xc, dxc, xd;

 private:
  std::vector<const Vector*> pointers;
};

}  // namespace aidrive::test
