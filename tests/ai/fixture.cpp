#include "tests/ai/fixture.hpp"

#include <algorithm>
#include <stdexcept>

namespace aidrive::test {

Params make_params(const std::string& type, std::initializer_list<Entry> entries) {
  Params p("b", type, "test");
  for (const auto& [name, value] : entries) p.set(name, value);
  return p;
}
Value num(double x) {
  return Value::number(x);
}
Value vec(const Eigen::VectorXd& v) {
  return Value::vector(v);
}
Value mat(const Eigen::MatrixXd& m) {
  return Value::matrix(m);
}
Value str(const std::string& s) {
  return Value::string(s);
}

Driver::Driver(std::unique_ptr<Block> block, std::vector<int> in_sizes) : block_(std::move(block)) {
  std::vector<int> in, out;
  for (std::size_t i = 0; i < block_->inputs().size(); ++i)
    in.push_back(i < in_sizes.size() && in_sizes[i] >= 0 ? in_sizes[i] : block_->inputs()[i].size);
  for (const auto& p : block_->outputs()) out.push_back(p.size);
  for (int pass = 0; pass < 4; ++pass) block_->infer_sizes(in, out);
  block_->configure(in, out);
  for (int s : in) u_.push_back(Vector::Zero(s));
  for (int s : out) y_.push_back(Vector::Zero(s));
  for (const auto& u : u_) u_ptrs_.push_back(&u);
  xc = Vector::Zero(block_->continuous_state_size());
  xd = Vector::Zero(block_->discrete_state_size());
  dxc_ = xc;
  xd_next_ = xd;
  block_->initial_state(VecMap(xc.data(), xc.size()), VecMap(xd.data(), xd.size()));
}

Vector& Driver::in(const std::string& name) {
  const int i = block_->input_index(name);
  if (i < 0) throw std::out_of_range("no input " + name);
  return u_[static_cast<std::size_t>(i)];
}

const Vector& Driver::out(const std::string& name) const {
  const int i = block_->output_index(name);
  if (i < 0) throw std::out_of_range("no output " + name);
  return y_[static_cast<std::size_t>(i)];
}

Context Driver::context(double t) {
  return Context{t, std::span<const Vector* const>(u_ptrs_.data(), u_ptrs_.size()),
                 ConstVecMap(xc.data(), xc.size()), ConstVecMap(xd.data(), xd.size())};
}

void Driver::output(double t) {
  block_->output(context(t), std::span<Vector>(y_));
}

const Vector& Driver::derivatives(double t) {
  block_->derivatives(context(t), VecMap(dxc_.data(), dxc_.size()));
  return dxc_;
}

void Driver::update(double t) {
  xd_next_ = xd;
  block_->update(context(t), VecMap(xd_next_.data(), xd_next_.size()));
  xd = xd_next_;
}

Eigen::VectorXd random_vector(std::mt19937& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = d(rng);
  return v;
}

Eigen::MatrixXd random_matrix(std::mt19937& rng, int rows, int cols, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  Eigen::MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = d(rng);
  return m;
}

Eigen::VectorXd central_difference(const std::function<double(const Eigen::VectorXd&)>& f,
                                   const Eigen::VectorXd& x) {
  const double h = 1e-5;
  Eigen::VectorXd g(x.size()), xp = x, xm = x;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    xp[i] = x[i] + h;
    xm[i] = x[i] - h;
    g[i] = (f(xp) - f(xm)) / (2 * h);
    xp[i] = xm[i] = x[i];
  }
  return g;
}

double relative_error(const Eigen::VectorXd& a, const Eigen::VectorXd& reference, double floor) {
  return (a - reference).norm() / std::max(reference.norm(), floor);
}

}  // namespace aidrive::test
