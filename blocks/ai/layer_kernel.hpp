// The arithmetic of one step of a `layer` block (its output, derivatives and Euler
// update), chosen once when the block is built. For the sizes the shipped diagrams
// and the benchmark use (the thesis' top and bottom layers and the non-hierarchical
// layer, docs/active_inference.md, "Implementation") a kernel with compile-time sizes
// runs the equations of layer_equations.hpp unrolled; every other layer, and every
// nonlinear model (f, g_y, g_v), takes the general path of layer_model.hpp. Both give
// the same numbers bit for bit (tests/ai/layer_kernel.cpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "blocks/ai/layer_model.hpp"

namespace aidrive {

/// Where output() writes: the data of the block's output vectors, null where the
/// layer has no such output (mu_v, down without causal states; action without actions).
struct LayerOutputs {
  double *mu_x = nullptr, *mu_v = nullptr, *down = nullptr, *action = nullptr;
  double *free_energy = nullptr, *up = nullptr;
};

/// One layer's step on raw buffers: x = [mu_x~, mu_v~, a] (length lx + lv + n_a),
/// eta (n_x), y~ (n_y(p+1), null without observations), below (n_v, null without
/// causal states), causes (n_x(p+1) or null). The errors and gradients are left in
/// the LayerWork the kernel was made with, as the functions of layer_model.hpp leave
/// them (Layer::jacobian reads them). No buffer may overlap another.
class LayerKernel {
 public:
  virtual ~LayerKernel() = default;
  /// The prediction errors (eq. 4.8, 4.9, 5.2), F_h (eq. 5.1), up (eq. 5.4), and the
  /// state outputs: mu_x~, mu_v~, down = mu_v^(0), the actions clamped to their bounds.
  virtual void output(const double* x, const double* eta, const double* y,
                      const LayerOutputs& out) = 0;
  /// Only the prediction errors (eq. 4.8, 4.9, 5.2).
  virtual void errors(const double* x, const double* eta, const double* y) = 0;
  /// dx = the belief and action flow (layer_rhs_from_errors) from the errors in the
  /// work, which errors() or output() left there for the same x, eta and y.
  virtual void flow(const double* x, const double* below, const double* causes, double* dx) = 0;
  /// x_next += dx / rate (forward Euler, h = 1/rate), then the actions clamped.
  virtual void euler(const double* dx, double* x_next) = 0;
  /// "n_x=3 n_y=1 n_v=2 n_a=0 order 3" for a compile-time-sized kernel, "general" else.
  virtual std::string name() const = 0;
  bool compile_time_sized() const { return name() != "general"; }
};

/// The kernel for `m`, working in `w` (both must outlive it): compile-time-sized when
/// the model is linear and its sizes are one of compile_time_shapes(), else general.
std::unique_ptr<LayerKernel> make_layer_kernel(const LayerModel& m, LayerWork& w);
/// The general kernel (the functions of layer_model.hpp) whatever the sizes: the
/// reference the compile-time-sized kernels are checked against.
std::unique_ptr<LayerKernel> make_general_layer_kernel(const LayerModel& m, LayerWork& w);

/// A layer's sizes, as the diagram gives them.
struct LayerShape {
  int n_x, n_y, n_v, n_a, order;
};
/// The shapes that have a compile-time-sized kernel.
const std::vector<LayerShape>& compile_time_shapes();

}  // namespace aidrive
