// Generalization of sampled measurements (thesis ch. 4.4): backward finite
// differences at the sensor rate give y~ = [y; y'; ...; y^(p)] from samples.
#pragma once

#include "engine/block.hpp"
#include "engine/registry.hpp"

namespace aidrive {

/// The window matrix E of eq. 4.22: y~_k = E [y_{k-p}, ..., y_k]; row i holds the
/// binomial backward-difference coefficients (-1)^(i-j) C(i, j) / h^i on the last
/// i+1 samples (Pascal's triangle with alternating signs). (p+1) x (p+1).
Eigen::MatrixXd window_matrix(int order, double h);

/// The recursive matrix Q of eq. 4.23: y~_k = Q [y_k; y^(0)_{k-1}; ...; y^(p-1)_{k-1}],
/// i.e. y^(i)_k = (y^(i-1)_k - y^(i-1)_{k-1}) / h. (p+1) x (p+1).
Eigen::MatrixXd recursive_matrix(int order, double h);

class Generalizer : public Block {
 public:
  enum class Method { recursive, window };
  explicit Generalizer(const Params& p);

  void infer_sizes(std::vector<int>& in, std::vector<int>& out) const override;
  void configure(const std::vector<int>& in, const std::vector<int>& out) override;
  int discrete_state_size() const override { return n_ * order_ + 1; }
  void output(const Context& c, std::span<Vector> y) override;
  void update(const Context& c, VecMap xd_next) override;
  /// [past (n order): the previous samples (window) or orders 0..p-1 of the last y~
  /// (recursive), started (1)].
  std::string discrete_state_name(int i) const override {
    return state_segment_name({{"past", n_ * order_}, {"started", 1, true}}, i);
  }
  bool discrete_state_is_integer(int i) const override { return i == n_ * order_; }

 private:
  void fill_history(const Context& c);  ///< the operand of E (or Q) at this sample

  int order_ = 0, n_ = -1;
  double h_ = 0.0;
  Method method_ = Method::recursive;
  Eigen::MatrixXd E_;        ///< window: E of eq. 4.22; recursive: Q of eq. 4.23
  Eigen::MatrixXd history_;  ///< n x (p+1) scratch: the operand of E (or Q), one row per component
};

BlockDoc generalizer_doc();

}  // namespace aidrive
