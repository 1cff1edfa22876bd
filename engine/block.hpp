// The block contract (after Drake's LeafSystem and bdsim's tiny block API).
//
// A block declares named input and output ports (sizes may be left to
// inference), which outputs are direct feedthrough of which inputs, its
// continuous and discrete state sizes and its sample time. Its structure is
// fixed once the diagram is built; its state lives in the engine and is handed
// to it through a Context, so a block never owns its state.
//
// Calls the engine makes, in this order:
//   infer_sizes()  repeatedly while building, until every port size is known
//   configure()    once, with every port size known: check sizes, size the state
//   initial_state() once per run
//   start()        once per run, before t = 0
//   output()       continuous block: whenever the solver needs it;
//                  discrete block: exactly once at each of its sample hits (held between)
//   derivatives()  continuous states only, whenever the solver needs them
//   jacobian()     continuous block with has_jacobian() only, whenever the solver
//                  needs the diagram's Jacobian (after output() at the same instant)
//   update()       discrete states only, at each sample hit, after every output of
//                  that instant was computed and logged
//   finish()       once per run, on every stop (normal end, error, interrupt)
//
// Ordering guarantee: the engine calls a block's output() before its derivatives()
// (continuous) or update() (discrete) at the same instant, with the same t, the
// same state buffer and values, and every feedthrough input already complete; so a
// block may reuse in derivatives()/update() what its output() computed from state
// and feedthrough inputs (the layer block reuses its prediction errors).
#pragma once

#include <Eigen/Dense>
#include <atomic>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace aidrive {

using Vector = Eigen::VectorXd;
using ConstVecMap = Eigen::Map<const Eigen::VectorXd>;
using VecMap = Eigen::Map<Eigen::VectorXd>;

/// One element of a port: what it holds ("yaw rate") and its unit ("rad/s").
struct Component {
  std::string label;
  std::string unit;
};

/// What a port carries: a line of doc, the unit of its elements, and per-element
/// labels (and units, where the elements differ). Declared once per block type,
/// in the BlockDoc's port list (engine/registry.hpp); the engine copies it onto
/// the built block's ports, and the log, the figures and `aidrive blocks` read it.
struct PortInfo {
  std::string doc;
  std::string unit;                   ///< of every element without its own; "" = none
  std::vector<Component> components;  ///< element i's label and unit; may be shorter
  /// Element i's unit: its component's own, else the port's.
  std::string unit_of(int i) const;
  /// Element i's label, "" when the port names none.
  std::string label_of(int i) const;
};

/// A port: a name, a size (-1 = inferred from wires or parameters) and what it
/// carries (filled from the block type's documentation by the engine).
struct Port {
  std::string name;
  int size = -1;
  PortInfo info;
};

/// When a block runs.
struct SampleTime {
  enum class Kind { continuous, discrete };
  Kind kind = Kind::continuous;
  double rate = 0.0;    ///< Hz, discrete only
  double offset = 0.0;  ///< s, discrete only: hits at offset + k / rate

  static SampleTime continuous() { return {}; }
  static SampleTime discrete(double rate_hz, double offset_s = 0.0) {
    return {Kind::discrete, rate_hz, offset_s};
  }
  bool is_discrete() const { return kind == Kind::discrete; }
};

/// What a block sees when it is called: time, its inputs and its own states.
struct Context {
  double t = 0.0;
  std::span<const Vector* const> inputs;
  ConstVecMap xc{nullptr, 0};  ///< continuous state
  ConstVecMap xd{nullptr, 0};  ///< discrete state
  /// The solver's last major step (where it stopped: a sample hit or an event)
  /// while it evaluates its stages between major steps; NaN: t is a major step.
  double t_major = std::numeric_limits<double>::quiet_NaN();
  const Vector& u(std::size_t i) const { return *inputs[i]; }
  /// The time a block decides its discontinuous modes from (which side of an
  /// event it is on). Modes change only at major steps and are held through the
  /// solver's stages (Simulink's rule), so a jump announced by next_event() takes
  /// effect exactly at the event, where every solver stops, and never leaks into
  /// the stages of the step that ends there.
  double mode_time() const { return std::isnan(t_major) ? t : t_major; }
};

/// A continuous block's partial derivatives at one instant (Block::jacobian),
/// sized by the engine before the run and zeroed before each call: with n
/// continuous states, d derivatives / d state (n x n), d derivatives / d input
/// i (n x size of i), d output o / d state (size of o x n) and d output o /
/// d input i (size of o x size of i; read only where feedthrough(o, i)).
/// A block assigns into them without resizing.
struct BlockJacobian {
  Eigen::MatrixXd dx_dx;
  std::vector<Eigen::MatrixXd> dx_du, dy_dx, dy_du;  ///< dy_du: output o, input i at o * inputs + i
  /// Sizes (and zeroes) every matrix: n states, the input and output port sizes.
  void resize(int n, const std::vector<int>& in, const std::vector<int>& out);
  void set_zero();
  Eigen::MatrixXd& dy_du_of(int out, int in) { return dy_du[out * inputs + in]; }
  const Eigen::MatrixXd& dy_du_of(int out, int in) const { return dy_du[out * inputs + in]; }
  int inputs = 0;
};

class HitTrigger;  // engine/hit_trigger.hpp

class Block {
 public:
  virtual ~Block() = default;

  const std::vector<Port>& inputs() const { return inputs_; }
  const std::vector<Port>& outputs() const { return outputs_; }
  const SampleTime& sample_time() const { return sample_time_; }
  /// Sets what port i carries (the engine does, from the block type's BlockDoc).
  void describe_input(int i, PortInfo info) { inputs_.at(i).info = std::move(info); }
  void describe_output(int i, PortInfo info) { outputs_.at(i).info = std::move(info); }
  /// Index of a named port, or -1.
  int input_index(const std::string& name) const;
  int output_index(const std::string& name) const;

  /// Fill unknown (-1) sizes from known ones. Called repeatedly while the
  /// diagram is built; the default infers nothing.
  virtual void infer_sizes(std::vector<int>& in, std::vector<int>& out) const {
    (void)in;
    (void)out;
  }
  /// Called once every port size is known: check them (throw InputError on a
  /// mismatch) and size the state. Declared sizes are already checked.
  virtual void configure(const std::vector<int>& in, const std::vector<int>& out) {
    (void)in;
    (void)out;
  }
  virtual int continuous_state_size() const { return 0; }
  virtual int discrete_state_size() const { return 0; }
  /// Does output `out` depend on input `in` at the same instant? Conservative default: yes.
  virtual bool feedthrough(int out, int in) const {
    (void)out;
    (void)in;
    return true;
  }

  virtual void initial_state(VecMap xc, VecMap xd) const {
    (void)xc;
    (void)xd;
  }
  virtual void start() {}
  /// Write every output. `y[i]` already has the size of output i; assign into
  /// it without reallocating (`y[0].noalias() = A * x`).
  virtual void output(const Context& c, std::span<Vector> y) = 0;
  virtual void derivatives(const Context& c, VecMap dxc) {
    (void)c;
    (void)dxc;
  }
  /// Does jacobian() give this continuous block's partial derivatives? Default
  /// no: the engine then takes them by finite differences of output() and
  /// derivatives() (docs/engine.md, "Jacobians").
  virtual bool has_jacobian() const { return false; }
  /// The partial derivatives at c (only if has_jacobian()): `J` comes sized and
  /// zeroed; the engine has just called output() with the same c (so a block may
  /// reuse what it computed there, as for derivatives()). Where the block is not
  /// smooth, the derivative of the smooth side the block is on at c (e.g. zero
  /// past a saturation).
  virtual void jacobian(const Context& c, BlockJacobian& J) {
    (void)c;
    (void)J;
  }
  /// Next discrete state; `xd_next` starts as a copy of the current one.
  virtual void update(const Context& c, VecMap xd_next) {
    (void)c;
    (void)xd_next;
  }
  /// Earliest time > t at which a continuous block's output jumps (e.g. a step),
  /// so that the solver stops there. Such a block decides the jump in output()
  /// from c.mode_time(), not c.t. Default: none.
  virtual double next_event(double t) const {
    (void)t;
    return std::numeric_limits<double>::infinity();
  }
  /// Called on every stop; `normal` is false after an error or an interrupt.
  virtual void finish(bool normal) { (void)normal; }
  /// A block that must run against the wall clock (hardware I/O).
  virtual bool needs_wall_clock() const { return false; }
  /// Lines to print at the end of a run (e.g. overrun counts); default none.
  virtual std::vector<std::string> report() const { return {}; }

  /// What continuous / discrete state element i holds, for results, logs and
  /// errors, as a port element is written ("mu_x[5]", "current[1]"); the engine
  /// puts the block's name in front ("top.mu_x[5]"). "" (the default): the engine
  /// names it "xc[i]" / "xd[i]". state_segment_name() builds such names.
  virtual std::string continuous_state_name(int i) const {
    (void)i;
    return {};
  }
  virtual std::string discrete_state_name(int i) const {
    (void)i;
    return {};
  }
  /// Discrete state element i holds a count, a flag or an index (a ring's head, "started"),
  /// not a value on a continuum: analyses that linearise hold it fixed. Default: no.
  virtual bool discrete_state_is_integer(int i) const {
    (void)i;
    return false;
  }

  /// The run's stop request (a signal in the CLI), set by the engine before start().
  void set_stop_flag(const std::atomic<bool>* flag) { stop_flag_ = flag; }
  /// True once a stop was requested: a block that waits in start() (for a link)
  /// polls it and returns early; the engine then ends the run as interrupted
  /// without a single hit.
  bool stop_requested() const {
    return stop_flag_ && stop_flag_->load(std::memory_order_relaxed);
  }
  /// Set by the Simulator before start() (null outside a run): under the wall
  /// clock, notify() from any thread releases the diagram's next hit early.
  void set_hit_trigger(HitTrigger* trigger) { hit_trigger_ = trigger; }
  HitTrigger* hit_trigger() const { return hit_trigger_; }

 protected:
  /// Declares a port's structure; what it carries is declared once, in the
  /// block type's BlockDoc.
  int add_input(std::string name, int size = -1);
  int add_output(std::string name, int size = -1);
  void set_sample_time(SampleTime st) { sample_time_ = st; }

 private:
  std::vector<Port> inputs_, outputs_;
  SampleTime sample_time_;
  const std::atomic<bool>* stop_flag_ = nullptr;
  HitTrigger* hit_trigger_ = nullptr;
};

/// One named stretch of a state vector, for Block::continuous_state_name and friends.
struct StateSegment {
  std::string name;  ///< "mu_x"; a segment of size 1 without index when `scalar`
  int size = 0;
  bool scalar = false;
};

/// The name of element i of a state laid out as consecutive segments: "mu_x[5]",
/// "mu_v[0]" (index within its segment), "started" for a scalar one; "" past the end.
std::string state_segment_name(std::initializer_list<StateSegment> segments, int i);

/// Helper for infer_sizes: if exactly one of a, b is known, copy it to the other.
inline void same_size(int& a, int& b) {
  if (a < 0 && b >= 0) a = b;
  if (b < 0 && a >= 0) b = a;
}

}  // namespace aidrive
