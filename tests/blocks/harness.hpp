// Test harness for one block, standing in for the engine: sizes the ports
// (declared sizes, then the sizes of the signals wired to the inputs, then
// infer_sizes() to a fixed point), configures the block, holds its state and
// calls output(), derivatives() and update() the way the engine does.
#pragma once

#include <catch2/catch.hpp>
#include <initializer_list>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/block.hpp"
#include "engine/errors.hpp"
#include "engine/params.hpp"

namespace aidrive::test {

/// Params of a block named "b" of `type`, with the given values.
Params params(const std::string& type,
              std::initializer_list<std::pair<std::string, Value>> values = {});
Value num(double x);
Value vec(std::initializer_list<double> v);
Value mat(std::initializer_list<std::initializer_list<double>> rows);
Vector v(std::initializer_list<double> x);

/// The message of the InputError thrown by `f` ("" and a failed check if none).
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL_CHECK("no InputError was thrown");
  return {};
}

class Harness {
 public:
  /// `wired[i]` is the size of the signal wired to input i (-1 = unknown). It
  /// replaces a declared size, so that configure()'s own checks are exercised.
  explicit Harness(std::unique_ptr<Block> block, std::vector<int> wired = {});
  template <class B>
  static Harness of(const Params& p, std::vector<int> wired = {}) {
    return Harness(std::make_unique<B>(p), std::move(wired));
  }

  Block& block() { return *block_; }
  const std::vector<int>& in_sizes() const { return in_sizes_; }
  const std::vector<int>& out_sizes() const { return out_sizes_; }

  std::vector<Vector> u;  ///< inputs, sized; set them before calling
  Vector xc, xd;          ///< the block's states, from initial_state()

  /// Calls output() at t and returns output `i`.
  const Vector& output(double t, std::size_t i = 0);
  /// Calls derivatives() at t (entries it does not write are NaN).
  const Vector& derivatives(double t);
  /// Calls update() at t and takes the next discrete state.
  void update(double t);
  /// One discrete sample hit at t, as the engine orders it: outputs, then the
  /// update; returns output 0 (as computed before the update).
  Vector hit(double t);

 private:
  Context context(double t);
  std::unique_ptr<Block> block_;
  std::vector<int> in_sizes_, out_sizes_;
  std::vector<const Vector*> u_ptrs_;
  std::vector<Vector> y_;
  Vector dxc_, xd_next_;  // preallocated, so that calls allocate nothing here
};

/// The block's jacobian() against central differences (tests/support/jacobian_check) at
/// `draws` random states and inputs in [-2, 2], each checked to 1e-6; the worst error.
double worst_jacobian_error(Harness& h, int draws = 5);

}  // namespace aidrive::test
