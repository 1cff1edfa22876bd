// Expressions over named variables and parameters, compiled once into an
// evaluation tape that gives values and exact Jacobians (the forward-mode chain rule
// applied at compile time: each Jacobian entry is an expression of the values' slots,
// emitted onto a second tape with constants folded and subexpressions shared).
// Knows nothing of blocks or diagrams.
//
//   (eta[0] - mu[0]) / tau        mu[2] * cos(mu[1])        -x[0]^2 + max(u[0], 0)
//
// Grammar (usual precedence; ^ binds tighter than unary minus and is right
// associative, so -x^2 = -(x^2) and 2^3^2 = 2^9):
//   sum     := product (('+' | '-') product)*
//   product := unary (('*' | '/') unary)*
//   unary   := ('-' | '+') unary | power
//   power   := primary ('^' unary)?
//   primary := number | name | name '[' integer ']' | name '(' sum (',' sum)* ')' | '(' sum ')'
// Functions: sin cos tan asin acos atan exp log sqrt tanh abs (one argument),
// pow atan2 min max (two). Names are variables (a vector `mu` used as `mu[i]`, a
// scalar `t` used bare) or parameters (numbers, folded into constants).
#pragma once

#include <Eigen/Dense>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace aidrive::expr {

/// A named input of the expressions: a vector (`mu[2]`) or a scalar (`t`).
struct Variable {
  std::string name;
  int size = 1;         ///< number of elements; -1 = not known yet (indices unchecked)
  bool scalar = false;  ///< used without an index (size 1)
};

/// What names mean: variables, in the order of the flat input vector, and parameters.
struct Symbols {
  std::vector<Variable> variables;
  std::map<std::string, double> parameters;
};

/// A mistake in expression number `item` at character `position` (0-based).
class ParseError : public std::runtime_error {
 public:
  ParseError(const std::string& message, int item, int position, std::string expression);
  const std::string& message() const { return message_; }  ///< without the position
  int item() const { return item_; }
  int position() const { return position_; }
  const std::string& expression() const { return expression_; }

 private:
  std::string message_, expression_;
  int item_, position_;
};

/// The names a function call may use (for suggestions and docs).
const std::vector<std::string>& function_names();

/// One step of the tape: slot `out` = op(slot a, slot b). `sincos` (sin and cos of
/// one operand, fused at compile time: one call computes both) also writes slot `out2`.
struct Instruction {
  enum class Op : unsigned char {
    add, sub, mul, div, neg, square, pow_const, pow, sin, cos, tan, asin, acos, atan,
    exp, log, sqrt, tanh, abs, atan2, min, max, sincos,
    // Only in derivatives: sign(a) (d|a|), log(a) for a > 0 else 0 (d a^b / db), and
    // a <= b ? d : e, a >= b ? d : e (d min, d max).
    sign, log_positive, pick_le, pick_ge,
    end,  ///< the evaluator's sentinel after the last step (never on a tape)
    // Superinstructions (never on a tape): (a op1 b) op2 d for op1, op2 in add, sub,
    // mul, div, the inner result used by nothing else (e.g. (eta - mu) / tau, a * x + b):
    // fused_first + 4 op1 + op2, each of add, sub, mul, div numbered 0..3; then
    // -(a op1 b) for the four (the chain rule's -sin(h) v): fused_first + 16 + op1.
    fused_first
  };
  Op op;
  int a = 0, b = 0;
  double c = 0.0;  ///< the exponent of pow_const
  int out = 0;     ///< the slot written (sincos: its sin)
  int out2 = -1;   ///< sincos only: the slot of its cos
  int d = 0, e = 0;  ///< pick_le, pick_ge: the slots chosen between
};

/// Compiled expressions: a value tape, and a Jacobian tape that is the value tape
/// followed by the derivatives' own instructions. The derivatives are exact: each
/// Jacobian entry is the expression the chain rule gives (forward mode, symbolically
/// at compile time), with constants folded (d (eta - mu) / tau / d mu is -1/tau, no
/// instruction), subexpressions shared with the values (d (v cos h) / d v is the cos
/// already on the tape), and sin and cos of one operand one sincos (the cos that
/// d sin(h) needs comes with the sin).
class Program {
 public:
  /// Parses and compiles; throws ParseError. Every variable's size must be
  /// known (>= 0) to compile; check() accepts unknown sizes.
  static Program compile(const std::vector<std::string>& expressions, const Symbols& symbols);
  /// Parses only: syntax, names and (where sizes are known) indices. Throws
  /// ParseError. Returns which variables each expression uses ([expression][variable]).
  static std::vector<std::vector<bool>> check(const std::vector<std::string>& expressions,
                                              const Symbols& symbols);

  int inputs() const { return inputs_; }    ///< length of the flat input vector
  int outputs() const { return outputs_; }
  int slots() const { return static_cast<int>(initial_.size()); }
  /// Instructions of the values (after sin/cos fusion) and of values with the Jacobian.
  int tape_size() const { return static_cast<int>(tape_.size()); }
  int jacobian_tape_size() const { return static_cast<int>(jacobian_tape_.size()); }
  /// Offset of variable v in the flat input vector.
  int offset(int v) const { return offsets_.at(static_cast<std::size_t>(v)); }
  /// Does output r use variable v at all (structurally)?
  bool uses(int r, int v) const;

 private:
  friend class Evaluator;
  friend struct Compiler;
  friend struct Differentiator;
  int inputs_ = 0, outputs_ = 0;
  std::vector<int> offsets_;
  std::vector<Instruction> tape_, jacobian_tape_;
  std::vector<std::vector<bool>> uses_;  ///< [output][variable]

  // What the evaluator runs. The register file is [inputs | constants | the Jacobian's
  // image (outputs() x inputs(), column-major: its constant entries, the structural
  // zeros 0) | the rest]; a call copies the image into J, then each computed entry
  // from its slot, and each output from its slot. Each list of steps ends with
  // Op::end, so the loop tests no bound.
  struct Step {
    Instruction::Op op;
    int a, b, out;
    int d;     ///< sincos: the slot of its cos; a superinstruction: its third operand; pick: a <= b's
    int e;     ///< pick: the other choice
    double c;  ///< pow_const's exponent
  };
  struct JacobianEntry {
    int r, k, dense, slot;  ///< J(r, k), at r + k outputs() in the image
  };
  std::vector<double> initial_;  ///< the register file before the first call
  int jacobian_image_ = 0;
  std::vector<int> output_slots_;
  std::vector<JacobianEntry> jacobian_entries_;  ///< the computed ones
  std::vector<Step> value_steps_, jacobian_steps_;
};

/// Evaluates a Program. Sized once: evaluation does not allocate.
class Evaluator {
 public:
  explicit Evaluator(std::shared_ptr<const Program> program);
  const Program& program() const { return *program_; }
  /// The flat input vector (variables at Program::offset); write before evaluating.
  double* input() { return values_.data(); }
  /// input()[offset + i] = from[i], i < n, one element at a time: std::copy's wide
  /// moves would read a caller's array that it has just written one element at a time
  /// (a state update), which waits for those stores to reach the cache.
  void set_input(int offset, const double* from, int n) {
    double* z = values_.data() + offset;
    for (int i = 0; i < n; ++i) z[i] = from[i];
  }
  /// out[r] = output r (outputs() values).
  void values(double* out);
  /// out[r] = output r and J = d out / d input, outputs() x inputs(), column-major
  /// with leading dimension ld (>= outputs()).
  void jacobian(double* out, double* J, int ld);

 private:
  static void run(const Program::Step* steps, double* v);
  std::shared_ptr<const Program> program_;
  std::vector<double> values_;  ///< the register file (Program: inputs, constants, the Jacobian's image, the rest)
};

}  // namespace aidrive::expr
