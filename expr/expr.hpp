// Expressions over named variables and parameters, compiled once into an
// evaluation tape that gives values and exact Jacobians (forward-mode automatic
// differentiation: every instruction carries its local partial derivatives and
// the chain rule runs along the tape). Knows nothing of blocks or diagrams.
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
    end,  ///< the evaluator's sentinel after the last instruction (never on tape_)
    // Superinstructions of the value pass (never on tape_): (a op1 b) op2 d for op1, op2
    // in add, sub, mul, div, the inner result used by nothing else (e.g. (eta - mu) / tau,
    // a * x + b): fused_first + 4 op1 + op2, each of add, sub, mul, div numbered 0..3.
    fused_first
  };
  Op op;
  int a = 0, b = 0;
  double c = 0.0;  ///< the exponent of pow_const
  int out = 0;     ///< the slot written (sincos: its sin)
  int out2 = -1;   ///< sincos only: the slot of its cos
};

/// Compiled expressions. The slot vector is [flat inputs | constants | one slot
/// per instruction]; output r is the value of slot root(r).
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
  int outputs() const { return static_cast<int>(roots_.size()); }
  int slots() const { return slots_; }
  int tape_size() const { return static_cast<int>(tape_.size()); }
  /// Offset of variable v in the flat input vector.
  int offset(int v) const { return offsets_.at(static_cast<std::size_t>(v)); }
  /// Does output r use variable v at all (structurally)?
  bool uses(int r, int v) const;

 private:
  friend class Evaluator;
  friend struct Compiler;
  void fuse_sin_cos();
  int inputs_ = 0, slots_ = 0;
  std::vector<int> offsets_;
  std::vector<double> constants_;  ///< slots inputs_ .. inputs_ + constants_.size() - 1
  std::vector<Instruction> tape_;
  std::vector<int> roots_;
  std::vector<std::vector<bool>> uses_;  ///< [output][variable]
  // Sparse forward mode: slot s depends on the inputs deps_[dep_begin_[s] .. dep_begin_[s+1]),
  // and its tangent d slot / d those inputs sits at the same positions + 1 of the
  // evaluator's tangent array (position 0 holds a constant 0). Instruction i updates
  // the entries chain_[chain_begin_[i] .. chain_begin_[i+1]): T[dst] = pa T[a] + pb T[b],
  // with a or b the zero entry where the operand does not depend on that input.
  struct Chain {
    int dst, a, b;
  };
  void build_tangent_program();
  std::vector<int> dep_begin_, deps_;
  std::vector<int> chain_begin_;
  std::vector<Chain> chain_;

  // What the evaluator runs, built last from the above (build_steps). One Step per
  // instruction and a final Op::end, so the loop tests no bound. For the Jacobian,
  // a step also stores its local partials (d out/d a, d out/d b; sincos: d sin, d cos)
  // in the evaluator's partials array from position `p`, and one flat pass over
  // terms_ then applies the chain rule: each entry is T[dst] = P[partial] T[src]
  // + T[acc], acc the zero entry for the first term of a sum and dst for the second.
  struct Step {
    Instruction::Op op;
    int a, b, out;  ///< operand and result slots
    int out2;       ///< sincos: the slot of its cos; a superinstruction: its d; else 0
    int p;                ///< its first partial
    double c;             ///< pow_const's exponent
  };
  struct Term {
    int dst, src, partial, acc;
  };
  // J entry (r, k) (at `dense` = r + k outputs() when J's leading dimension is
  // outputs()) = tangent entry `t`: the Jacobian's structurally nonzero entries.
  struct JacobianEntry {
    int r, k, dense, t;
  };
  void build_steps();
  void fuse_value_steps();
  std::vector<Step> steps_;
  std::vector<Step> value_steps_;  ///< steps_ with superinstructions, for values()
  std::vector<Term> terms_;
  std::vector<JacobianEntry> jacobian_entries_;
  int partials_ = 0;
};

/// Evaluates a Program. Sized once: evaluation does not allocate.
class Evaluator {
 public:
  explicit Evaluator(std::shared_ptr<const Program> program);
  const Program& program() const { return *program_; }
  /// The flat input vector (variables at Program::offset); write before evaluating.
  double* input() { return values_.data(); }
  /// out[r] = output r (outputs() values).
  void values(double* out);
  /// out[r] = output r and J = d out / d input, outputs() x inputs(), column-major
  /// with leading dimension ld (>= outputs()).
  void jacobian(double* out, double* J, int ld);

 private:
  void run_values();
  std::shared_ptr<const Program> program_;
  std::vector<double> values_;    ///< every slot
  std::vector<double> tangents_;  ///< [0, then each slot's d slot / d its inputs] (sparse)
  std::vector<double> partials_;  ///< every step's local partial derivatives
};

}  // namespace aidrive::expr
