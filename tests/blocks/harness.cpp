#include "tests/blocks/harness.hpp"

#include "tests/support/jacobian_check.hpp"

#include <algorithm>
#include <limits>
#include <random>
#include <stdexcept>

namespace aidrive::test {

Params params(const std::string& type,
              std::initializer_list<std::pair<std::string, Value>> values) {
  Params p("b", type, "test.yaml:1:1");
  for (const auto& [name, value] : values) p.set(name, value);
  return p;
}

Value num(double x) {
  return Value::number(x);
}

Vector v(std::initializer_list<double> x) {
  Vector out(static_cast<Eigen::Index>(x.size()));
  Eigen::Index i = 0;
  for (double e : x) out[i++] = e;
  return out;
}

Value vec(std::initializer_list<double> x) {
  return Value::vector(v(x));
}

Value mat(std::initializer_list<std::initializer_list<double>> rows) {
  const auto cols = static_cast<Eigen::Index>(rows.begin()->size());
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), cols);
  Eigen::Index r = 0;
  for (const auto& row : rows) m.row(r++) = v(row).transpose();
  return Value::matrix(m);
}

Harness::Harness(std::unique_ptr<Block> block, std::vector<int> wired) : block_(std::move(block)) {
  for (const Port& p : block_->inputs()) in_sizes_.push_back(p.size);
  for (const Port& p : block_->outputs()) out_sizes_.push_back(p.size);
  for (std::size_t i = 0; i < wired.size() && i < in_sizes_.size(); ++i)
    if (wired[i] >= 0) in_sizes_[i] = wired[i];
  for (std::size_t pass = 0; pass <= in_sizes_.size() + out_sizes_.size(); ++pass)
    block_->infer_sizes(in_sizes_, out_sizes_);
  for (int s : in_sizes_)
    if (s < 0) throw std::logic_error("an input size was not inferred");
  for (int s : out_sizes_)
    if (s < 0) throw std::logic_error("an output size was not inferred");
  block_->configure(in_sizes_, out_sizes_);

  xc = Vector::Zero(block_->continuous_state_size());
  xd = Vector::Zero(block_->discrete_state_size());
  block_->initial_state(VecMap(xc.data(), xc.size()), VecMap(xd.data(), xd.size()));
  for (int s : in_sizes_) u.push_back(Vector::Zero(s));
  for (int s : out_sizes_) y_.push_back(Vector::Zero(s));
  u_ptrs_.reserve(u.size());
  dxc_.resize(xc.size());
  xd_next_.resize(xd.size());
}

Context Harness::context(double t) {
  u_ptrs_.clear();
  for (const Vector& ui : u) u_ptrs_.push_back(&ui);
  return Context{t, std::span<const Vector* const>(u_ptrs_.data(), u_ptrs_.size()),
                 ConstVecMap(xc.data(), xc.size()), ConstVecMap(xd.data(), xd.size())};
}

const Vector& Harness::output(double t, std::size_t i) {
  block_->output(context(t), y_);
  return y_.at(i);
}

const Vector& Harness::derivatives(double t) {
  dxc_.setConstant(std::numeric_limits<double>::quiet_NaN());  // unwritten entries show
  block_->derivatives(context(t), VecMap(dxc_.data(), dxc_.size()));
  return dxc_;
}

void Harness::update(double t) {
  xd_next_ = xd;
  block_->update(context(t), VecMap(xd_next_.data(), xd_next_.size()));
  xd = xd_next_;
}

Vector Harness::hit(double t) {
  Vector out = output(t);
  update(t);
  return out;
}

double worst_jacobian_error(Harness& h, int draws) {
  std::mt19937 rng(3);
  REQUIRE(h.block().has_jacobian());
  double worst = 0.0;
  for (int k = 0; k < draws; ++k) {
    for (auto& u : h.u) u = uniform_vector(rng, u.size(), -2.0, 2.0);
    h.xc = uniform_vector(rng, h.xc.size(), -2.0, 2.0);
    std::string where;
    worst = std::max(worst, jacobian_error(h.block(), h.out_sizes(), h.u, h.xc, h.xd, 0.0, where));
    INFO(where);
    CHECK(worst < 1e-6);
  }
  return worst;
}

}  // namespace aidrive::test
