#include "expr/expr.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iterator>

#include "engine/suggest.hpp"

namespace aidrive::expr {

ParseError::ParseError(const std::string& message, int item, int position, std::string expression)
    : std::runtime_error(fmt::format("{} (at character {} of \"{}\")", message, position + 1,
                                     expression.size() > 160 ? expression.substr(0, 160) + "..."
                                                             : expression)),
      message_(message),
      expression_(std::move(expression)),
      item_(item),
      position_(position) {}

namespace {

using Op = Instruction::Op;

struct Function {
  std::string name;
  int arity;
  Op op;
};

const std::vector<Function>& functions() {
  static const std::vector<Function> list = {
      {"sin", 1, Op::sin},   {"cos", 1, Op::cos},     {"tan", 1, Op::tan},   {"asin", 1, Op::asin},
      {"acos", 1, Op::acos}, {"atan", 1, Op::atan},   {"exp", 1, Op::exp},   {"log", 1, Op::log},
      {"sqrt", 1, Op::sqrt}, {"tanh", 1, Op::tanh},   {"abs", 1, Op::abs},   {"pow", 2, Op::pow},
      {"atan2", 2, Op::atan2}, {"min", 2, Op::min},   {"max", 2, Op::max}};
  return list;
}

// Value and local partial derivatives d/da, d/db of one operation.
struct Local {
  double v, pa, pb;
};

[[gnu::always_inline]] inline double apply(Op op, double a, double b, double c) {
  switch (op) {
    case Op::add: return a + b;
    case Op::sub: return a - b;
    case Op::mul: return a * b;
    case Op::div: return a / b;
    case Op::neg: return -a;
    case Op::square: return a * a;
    case Op::pow_const: return std::pow(a, c);
    case Op::pow: return std::pow(a, b);
    case Op::sin: return std::sin(a);
    case Op::cos: return std::cos(a);
    case Op::tan: return std::tan(a);
    case Op::asin: return std::asin(a);
    case Op::acos: return std::acos(a);
    case Op::atan: return std::atan(a);
    case Op::exp: return std::exp(a);
    case Op::log: return std::log(a);
    case Op::sqrt: return std::sqrt(a);
    case Op::tanh: return std::tanh(a);
    case Op::abs: return std::abs(a);
    case Op::atan2: return std::atan2(a, b);
    case Op::min: return a <= b ? a : b;
    case Op::max: return a >= b ? a : b;
    case Op::sincos: return std::sin(a);  // its first result; the tape stores both
    case Op::end:
    case Op::fused_first: break;
  }
  return 0.0;
}

[[gnu::always_inline]] inline Local differentiate(Op op, double a, double b, double c) {
  switch (op) {
    case Op::add: return {a + b, 1.0, 1.0};
    case Op::sub: return {a - b, 1.0, -1.0};
    case Op::mul: return {a * b, b, a};
    case Op::div: {
      const double v = a / b, inv = 1.0 / b;
      return {v, inv, -v * inv};
    }
    case Op::neg: return {-a, -1.0, 0.0};
    case Op::square: return {a * a, 2.0 * a, 0.0};
    case Op::pow_const: return {std::pow(a, c), c * std::pow(a, c - 1.0), 0.0};
    case Op::pow: {
      const double v = std::pow(a, b);
      // d/db a^b = a^b log a, defined for a > 0 (0 where b does not move it off a <= 0)
      return {v, b * std::pow(a, b - 1.0), a > 0 ? v * std::log(a) : 0.0};
    }
    case Op::sin: return {std::sin(a), std::cos(a), 0.0};
    case Op::cos: return {std::cos(a), -std::sin(a), 0.0};
    case Op::tan: {
      const double v = std::tan(a);
      return {v, 1.0 + v * v, 0.0};
    }
    case Op::asin: return {std::asin(a), 1.0 / std::sqrt(1.0 - a * a), 0.0};
    case Op::acos: return {std::acos(a), -1.0 / std::sqrt(1.0 - a * a), 0.0};
    case Op::atan: return {std::atan(a), 1.0 / (1.0 + a * a), 0.0};
    case Op::exp: {
      const double v = std::exp(a);
      return {v, v, 0.0};
    }
    case Op::log: return {std::log(a), 1.0 / a, 0.0};
    case Op::sqrt: {
      const double v = std::sqrt(a);
      return {v, 0.5 / v, 0.0};
    }
    case Op::tanh: {
      const double v = std::tanh(a);
      return {v, 1.0 - v * v, 0.0};
    }
    case Op::abs: return {std::abs(a), a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0), 0.0};
    case Op::atan2: {  // atan2(y = a, x = b)
      const double r2 = a * a + b * b;
      return {std::atan2(a, b), b / r2, -a / r2};
    }
    case Op::min: return a <= b ? Local{a, 1.0, 0.0} : Local{b, 0.0, 1.0};
    case Op::max: return a >= b ? Local{a, 1.0, 0.0} : Local{b, 0.0, 1.0};
    case Op::sincos: {  // sin a, d sin = cos a, d cos = -sin a (pb: the cos slot's partial)
      const double s = std::sin(a), co = std::cos(a);
      return {s, co, -s};
    }
    case Op::end:
    case Op::fused_first: break;
  }
  return {0.0, 0.0, 0.0};
}

bool unary(Op op) {
  return !(op == Op::add || op == Op::sub || op == Op::mul || op == Op::div || op == Op::pow ||
           op == Op::atan2 || op == Op::min || op == Op::max);
}

}  // namespace

const std::vector<std::string>& function_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& f : functions()) out.push_back(f.name);
    return out;
  }();
  return names;
}

// Recursive descent over one expression at a time, emitting the tape as it goes
// (constants folded on the way).
struct Compiler {
  // Where an operand lives before slots are numbered: an input element, a
  // constant, or the result of a tape instruction.
  struct Ref {
    enum class Kind { input, constant, tape } kind;
    int index;
    double value;  // constants only
  };
  struct Pending {
    Op op;
    Ref a, b;
    double c;
  };

  Compiler(const Symbols& s, bool emit_tape, std::vector<int> input_offsets)
      : symbols(s), emit(emit_tape), offsets(std::move(input_offsets)) {}

  const Symbols& symbols;
  bool emit;  // false: check only (sizes may be unknown)
  std::vector<int> offsets;
  std::vector<Pending> tape;
  std::vector<bool> used;  // variables used by the current expression

  // The current expression
  const std::string* text = nullptr;
  int item = 0;
  std::size_t pos = 0;

  [[noreturn]] void fail(std::size_t at, const std::string& message) const {
    throw ParseError(message, item, static_cast<int>(std::min(at, text->size())), *text);
  }

  void skip_space() {
    while (pos < text->size() && std::isspace(static_cast<unsigned char>((*text)[pos]))) ++pos;
  }
  bool peek(char c) {
    skip_space();
    return pos < text->size() && (*text)[pos] == c;
  }
  bool accept(char c) {
    if (!peek(c)) return false;
    ++pos;
    return true;
  }
  void expect(char c, const std::string& context) {
    if (accept(c)) return;
    fail(pos, pos < text->size()
                  ? fmt::format("expected '{}' {}, found '{}'", c, context, (*text)[pos])
                  : fmt::format("expected '{}' {}, found the end", c, context));
  }

  Ref constant(double v) { return {Ref::Kind::constant, 0, v}; }

  Ref op(Op o, Ref a, Ref b = {Ref::Kind::constant, 0, 0.0}, double c = 0.0) {
    const bool folds =
        a.kind == Ref::Kind::constant && (unary(o) || b.kind == Ref::Kind::constant);
    if (folds) return constant(apply(o, a.value, b.value, c));
    // A subexpression already on the tape (e.g. cos(mu[2]) in two outputs) is reused.
    const auto same = [](const Ref& x, const Ref& y) {
      return x.kind == y.kind && x.index == y.index && (x.kind != Ref::Kind::constant ||
                                                        std::bit_cast<std::uint64_t>(x.value) ==
                                                            std::bit_cast<std::uint64_t>(y.value));
    };
    for (std::size_t i = 0; i < tape.size(); ++i)
      if (tape[i].op == o && same(tape[i].a, a) && (unary(o) || same(tape[i].b, b)) &&
          tape[i].c == c)
        return {Ref::Kind::tape, static_cast<int>(i), 0.0};
    tape.push_back({o, a, b, c});
    return {Ref::Kind::tape, static_cast<int>(tape.size()) - 1, 0.0};
  }

  std::vector<std::string> known_names() const {
    std::vector<std::string> out;
    for (const auto& v : symbols.variables) out.push_back(v.name);
    for (const auto& [name, value] : symbols.parameters) out.push_back(name);
    for (const auto& f : function_names()) out.push_back(f);
    return out;
  }

  std::string known_list() const {
    std::vector<std::string> vars;
    for (const auto& v : symbols.variables)
      vars.push_back(v.scalar ? v.name : fmt::format("{}[i]", v.name));
    std::vector<std::string> params;
    for (const auto& [name, value] : symbols.parameters) params.push_back(name);
    return fmt::format("(variables: {}; parameters: {})",
                       vars.empty() ? std::string("none") : fmt::format("{}", fmt::join(vars, ", ")),
                       params.empty() ? std::string("none (a diagram's params: section)")
                                      : fmt::format("{}", fmt::join(params, ", ")));
  }

  // Nesting (parentheses, unary signs, calls, powers) is bounded so that no
  // input can exhaust the stack.
  static constexpr int max_depth = 200;
  int depth = 0;
  struct Nested {
    Compiler& c;
    explicit Nested(Compiler& compiler) : c(compiler) {
      if (++c.depth > max_depth)
        c.fail(c.pos, fmt::format("the expression nests deeper than {} levels", max_depth));
    }
    ~Nested() { --c.depth; }
  };

  Ref sum() {
    const Nested nested(*this);
    Ref left = product();
    for (;;) {
      if (accept('+'))
        left = op(Op::add, left, product());
      else if (accept('-'))
        left = op(Op::sub, left, product());
      else
        return left;
    }
  }

  Ref product() {
    Ref left = unary_term();
    for (;;) {
      if (accept('*'))
        left = op(Op::mul, left, unary_term());
      else if (accept('/'))
        left = op(Op::div, left, unary_term());
      else
        return left;
    }
  }

  Ref unary_term() {
    if (accept('-')) {
      const Nested nested(*this);
      return op(Op::neg, unary_term());
    }
    if (accept('+')) {
      const Nested nested(*this);
      return unary_term();
    }
    return power();
  }

  Ref power() {
    Ref base = primary();
    if (!accept('^')) return base;
    Ref exponent = unary_term();
    if (exponent.kind == Ref::Kind::constant) {
      if (exponent.value == 2.0) return op(Op::square, base);
      if (exponent.value == 1.0) return base;
      return op(Op::pow_const, base, constant(0.0), exponent.value);
    }
    return op(Op::pow, base, exponent);
  }

  Ref number() {
    const std::size_t start = pos;
    const std::string& s = *text;
    auto digits = [&] {
      std::size_t n = 0;
      while (pos < s.size() && std::isdigit(static_cast<unsigned char>(s[pos]))) ++pos, ++n;
      return n;
    };
    std::size_t n = digits();
    if (pos < s.size() && s[pos] == '.') {
      ++pos;
      n += digits();
    }
    if (n == 0) fail(start, "a number needs digits");
    if (pos < s.size() && (s[pos] == 'e' || s[pos] == 'E')) {
      const std::size_t e = pos++;
      if (pos < s.size() && (s[pos] == '+' || s[pos] == '-')) ++pos;
      if (digits() == 0) fail(e, "the exponent of a number needs digits (e.g. 1.5e-3)");
    }
    const double v = std::strtod(s.substr(start, pos - start).c_str(), nullptr);
    if (!std::isfinite(v)) fail(start, "number out of range");
    return constant(v);
  }

  std::string name() {
    const std::size_t start = pos;
    const std::string& s = *text;
    while (pos < s.size() && (std::isalnum(static_cast<unsigned char>(s[pos])) || s[pos] == '_'))
      ++pos;
    return s.substr(start, pos - start);
  }

  int index(const Variable& v, std::size_t at) {
    skip_space();
    const std::size_t start = pos;
    const std::string& s = *text;
    long long i = 0;
    std::size_t n = 0;
    while (pos < s.size() && std::isdigit(static_cast<unsigned char>(s[pos]))) {
      if (i < 1000000000) i = i * 10 + (s[pos] - '0');
      ++pos, ++n;
    }
    if (n == 0) fail(start, fmt::format("the index of '{}' must be a whole number, e.g. {}[0]",
                                        v.name, v.name));
    expect(']', fmt::format("after the index of '{}'", v.name));
    if (v.size >= 0 && i >= v.size)
      fail(at, fmt::format("'{}[{}]' is out of range: '{}' has {} element{} (0..{})", v.name, i,
                           v.name, v.size, v.size == 1 ? "" : "s", v.size - 1));
    return static_cast<int>(i);
  }

  Ref call(const std::string& fname, std::size_t at) {
    const auto& fs = functions();
    auto f = std::find_if(fs.begin(), fs.end(), [&](const Function& g) { return g.name == fname; });
    if (f == fs.end())
      fail(at, fmt::format("unknown function '{}'{} (functions: {})", fname,
                           did_you_mean(fname, function_names()),
                           fmt::join(function_names(), ", ")));
    std::vector<Ref> args;
    if (!peek(')')) {
      do {
        args.push_back(sum());
      } while (accept(','));
    }
    expect(')', fmt::format("to close the call of '{}'", fname));
    if (static_cast<int>(args.size()) != f->arity)
      fail(at, fmt::format("'{}' takes {} argument{}, got {}", fname, f->arity,
                           f->arity == 1 ? "" : "s", args.size()));
    if (f->arity == 1) return op(f->op, args[0]);
    return op(f->op, args[0], args[1]);
  }

  Ref variable(std::size_t v, std::size_t at) {
    const Variable& var = symbols.variables[v];
    int i = 0;
    if (var.scalar) {
      if (peek('['))
        fail(pos, fmt::format("'{}' is a scalar: write '{}' without an index", var.name, var.name));
    } else {
      if (!accept('['))
        fail(at, fmt::format("'{}' is a vector of {}: write '{}[i]' for one element", var.name,
                             var.size >= 0 ? fmt::format("{}", var.size) : std::string("elements"),
                             var.name));
      i = index(var, at);
    }
    used[v] = true;
    return {Ref::Kind::input, emit ? offsets[v] + i : 0, 0.0};
  }

  Ref primary() {
    skip_space();
    const std::string& s = *text;
    if (pos >= s.size()) fail(pos, "expected a number, a name or '(', found the end");
    const char c = s[pos];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
    if (c == '(') {
      ++pos;
      Ref r = sum();
      expect(')', "to close '('");
      return r;
    }
    if (!(std::isalpha(static_cast<unsigned char>(c)) || c == '_'))
      fail(pos, fmt::format("unexpected '{}'; expected a number, a name or '('", c));
    const std::size_t at = pos;
    const std::string n = name();
    if (accept('(')) return call(n, at);
    for (std::size_t v = 0; v < symbols.variables.size(); ++v)
      if (symbols.variables[v].name == n) return variable(v, at);
    if (auto it = symbols.parameters.find(n); it != symbols.parameters.end()) {
      if (peek('['))
        fail(pos, fmt::format("'{}' is a parameter (a number), not a vector", n));
      return constant(it->second);
    }
    const auto& fn = function_names();
    if (std::find(fn.begin(), fn.end(), n) != fn.end())
      fail(at, fmt::format("'{}' is a function: write {}(...)", n, n));
    fail(at, fmt::format("unknown name '{}'{} {}", n, did_you_mean(n, known_names()),
                         known_list()));
  }

  Ref expression(const std::string& e, int i) {
    text = &e;
    item = i;
    pos = 0;
    depth = 0;
    used.assign(symbols.variables.size(), false);
    skip_space();
    if (pos >= e.size()) fail(0, "empty expression");
    Ref r = sum();
    skip_space();
    if (pos < e.size()) {
      const char c = e[pos];
      fail(pos, c == ')' ? std::string("unmatched ')'")
                         : fmt::format("unexpected '{}' after a complete expression "
                                       "(a missing operator?)",
                                       c));
    }
    return r;
  }
};

bool Program::uses(int r, int v) const {
  return uses_.at(static_cast<std::size_t>(r)).at(static_cast<std::size_t>(v));
}

std::vector<std::vector<bool>> Program::check(const std::vector<std::string>& expressions,
                                              const Symbols& symbols) {
  Compiler c(symbols, false, {});
  std::vector<std::vector<bool>> uses;
  for (std::size_t i = 0; i < expressions.size(); ++i) {
    c.expression(expressions[i], static_cast<int>(i));
    uses.push_back(c.used);
  }
  return uses;
}

Program Program::compile(const std::vector<std::string>& expressions, const Symbols& symbols) {
  Program p;
  for (const auto& v : symbols.variables) {
    if (v.size < 0)
      throw std::logic_error(fmt::format("expr: the size of '{}' is not known yet", v.name));
    p.offsets_.push_back(p.inputs_);
    p.inputs_ += v.scalar ? 1 : v.size;
  }
  Compiler c(symbols, true, p.offsets_);
  std::vector<Compiler::Ref> roots;
  for (std::size_t i = 0; i < expressions.size(); ++i) {
    roots.push_back(c.expression(expressions[i], static_cast<int>(i)));
    p.uses_.push_back(c.used);
  }
  // Number the slots: [inputs | constants | tape].
  auto constant_of = [&](double v) {
    p.constants_.push_back(v);
    return static_cast<int>(p.constants_.size()) - 1;
  };
  // Constants first (their count fixes where the tape starts).
  struct Fixed {
    int a = -1, b = -1;
  };
  std::vector<Fixed> fixed(c.tape.size());
  std::vector<int> root_const(roots.size(), -1);
  for (std::size_t i = 0; i < c.tape.size(); ++i) {
    const auto& t = c.tape[i];
    if (t.a.kind == Compiler::Ref::Kind::constant) fixed[i].a = constant_of(t.a.value);
    if (!unary(t.op) && t.b.kind == Compiler::Ref::Kind::constant)
      fixed[i].b = constant_of(t.b.value);
  }
  for (std::size_t r = 0; r < roots.size(); ++r)
    if (roots[r].kind == Compiler::Ref::Kind::constant) root_const[r] = constant_of(roots[r].value);
  const int base_const = p.inputs_;
  const int base_tape = p.inputs_ + static_cast<int>(p.constants_.size());
  auto slot = [&](const Compiler::Ref& ref, int const_index) {
    switch (ref.kind) {
      case Compiler::Ref::Kind::input: return ref.index;
      case Compiler::Ref::Kind::constant: return base_const + const_index;
      case Compiler::Ref::Kind::tape: return base_tape + ref.index;
    }
    return 0;
  };
  for (std::size_t i = 0; i < c.tape.size(); ++i) {
    const auto& t = c.tape[i];
    Instruction ins{t.op, slot(t.a, fixed[i].a), 0, t.c, base_tape + static_cast<int>(i)};
    ins.b = unary(t.op) ? ins.a : slot(t.b, fixed[i].b);
    p.tape_.push_back(ins);
  }
  p.slots_ = base_tape + static_cast<int>(p.tape_.size());
  for (std::size_t r = 0; r < roots.size(); ++r) p.roots_.push_back(slot(roots[r], root_const[r]));
  p.fuse_sin_cos();
  p.build_tangent_program();
  p.build_steps();
  return p;
}

// sin(x) and cos(x) of the same slot (a rotation: v cos(h), v sin(h)) become one
// sincos at the first of the two: libm computes both for the price of about one.
void Program::fuse_sin_cos() {
  for (std::size_t i = 0; i < tape_.size(); ++i) {
    Instruction& first = tape_[i];
    if (first.op != Op::sin && first.op != Op::cos) continue;
    const Op other = first.op == Op::sin ? Op::cos : Op::sin;
    for (std::size_t j = i + 1; j < tape_.size(); ++j) {
      if (tape_[j].op != other || tape_[j].a != first.a) continue;
      const int sin_slot = first.op == Op::sin ? first.out : tape_[j].out;
      const int cos_slot = first.op == Op::sin ? tape_[j].out : first.out;
      first.op = Op::sincos;
      first.out = sin_slot;
      first.out2 = cos_slot;
      tape_.erase(tape_.begin() + static_cast<std::ptrdiff_t>(j));
      break;
    }
  }
}

// Which inputs each slot depends on (sorted), and for each instruction the
// chain-rule updates of its tangent entries: the tangents are as sparse as the
// expressions (a slot of one input has one entry, not inputs()).
void Program::build_tangent_program() {
  std::vector<std::vector<int>> deps(static_cast<std::size_t>(slots_));
  for (int i = 0; i < inputs_; ++i) deps[static_cast<std::size_t>(i)] = {i};
  for (const Instruction& ins : tape_) {
    const auto& da = deps[static_cast<std::size_t>(ins.a)];
    const auto& db = deps[static_cast<std::size_t>(ins.b)];
    auto& ds = deps[static_cast<std::size_t>(ins.out)];
    std::set_union(da.begin(), da.end(), db.begin(), db.end(), std::back_inserter(ds));
    if (ins.op == Op::sincos) deps[static_cast<std::size_t>(ins.out2)] = da;
  }
  dep_begin_.assign(1, 0);
  for (const auto& d : deps) {
    deps_.insert(deps_.end(), d.begin(), d.end());
    dep_begin_.push_back(static_cast<int>(deps_.size()));
  }
  // Entry (slot s, input k) of the tangent array, or 0 (the zero entry).
  const auto entry = [&](int s, int k) {
    const auto begin = deps_.begin() + dep_begin_[static_cast<std::size_t>(s)];
    const auto end = deps_.begin() + dep_begin_[static_cast<std::size_t>(s) + 1];
    const auto it = std::lower_bound(begin, end, k);
    return it != end && *it == k ? 1 + static_cast<int>(it - deps_.begin()) : 0;
  };
  chain_begin_.assign(1, 0);
  for (const Instruction& ins : tape_) {
    for (int k : deps[static_cast<std::size_t>(ins.out)])
      chain_.push_back({entry(ins.out, k), entry(ins.a, k), unary(ins.op) ? 0 : entry(ins.b, k)});
    if (ins.op == Op::sincos)  // d cos = pb d a: the operand's entry on the b side
      for (int k : deps[static_cast<std::size_t>(ins.out2)])
        chain_.push_back({entry(ins.out2, k), 0, entry(ins.a, k)});
    chain_begin_.push_back(static_cast<int>(chain_.size()));
  }
}

namespace {

// Its own function: there the compiler makes the two one sincos call, which it does
// not next to the switch's other sin and cos cases.
[[gnu::noinline]] void sin_and_cos(double a, double& sin_a, double& cos_a) {
  const double s = std::sin(a), c = std::cos(a);
  sin_a = s;
  cos_a = c;
}

bool arithmetic(Op op) { return op == Op::add || op == Op::sub || op == Op::mul || op == Op::div; }

// The superinstruction (a op1 b) op2 d (expr.hpp: fused_first + 4 op1 + op2).
constexpr int fused(Op op1, Op op2) {
  return static_cast<int>(Op::fused_first) + 4 * static_cast<int>(op1) + static_cast<int>(op2);
}

}  // namespace

// The value pass's superinstructions: an arithmetic step whose only use is operand a
// of another arithmetic step moves into it (slots are written once, so computing it
// later gives the same number). The Jacobian keeps every step: it needs each one's
// partials.
void Program::fuse_value_steps() {
  std::vector<int> uses(static_cast<std::size_t>(slots_), 0);
  std::vector<int> producer(static_cast<std::size_t>(slots_), -1);
  for (std::size_t i = 0; i + 1 < steps_.size(); ++i) {
    const Step& s = steps_[i];
    ++uses[static_cast<std::size_t>(s.a)];
    if (!unary(s.op)) ++uses[static_cast<std::size_t>(s.b)];
    producer[static_cast<std::size_t>(s.out)] = static_cast<int>(i);
  }
  for (int r : roots_) ++uses[static_cast<std::size_t>(r)];
  std::vector<bool> absorbed(steps_.size(), false), fuses(steps_.size(), false);
  std::vector<Step> fused_into(steps_.size());
  for (std::size_t i = 0; i + 1 < steps_.size(); ++i) {
    const Step& outer = steps_[i];
    const int inner = producer[static_cast<std::size_t>(outer.a)];
    if (!arithmetic(outer.op) || inner < 0 || outer.b == outer.a ||
        uses[static_cast<std::size_t>(outer.a)] != 1)
      continue;
    const Step& in = steps_[static_cast<std::size_t>(inner)];
    // (a step that has absorbed one stays whole: one superinstruction is two operations)
    if (!arithmetic(in.op) || fuses[static_cast<std::size_t>(inner)]) continue;
    absorbed[static_cast<std::size_t>(inner)] = true;
    fuses[i] = true;
    fused_into[i] = Step{static_cast<Op>(fused(in.op, outer.op)), in.a, in.b, outer.out, outer.b,
                         outer.p, 0.0};
  }
  for (std::size_t i = 0; i < steps_.size(); ++i)
    if (!absorbed[i]) value_steps_.push_back(fuses[i] ? fused_into[i] : steps_[i]);
}

void Program::build_steps() {
  for (std::size_t i = 0; i < tape_.size(); ++i) {
    const Instruction& ins = tape_[i];
    const int p = partials_;
    partials_ += 2;  // d out/d a at p, d out/d b at p + 1
    steps_.push_back(Step{ins.op, ins.a, ins.b, ins.out, std::max(ins.out2, 0), p, ins.c});
    for (int e = chain_begin_[i]; e < chain_begin_[i + 1]; ++e) {
      const Chain& ch = chain_[static_cast<std::size_t>(e)];
      // every entry of a slot's tangent is an entry of an operand's (deps are a union)
      if (ch.a != 0) terms_.push_back({ch.dst, ch.a, p, 0});
      if (ch.b != 0) terms_.push_back({ch.dst, ch.b, p + 1, ch.a != 0 ? ch.dst : 0});
    }
  }
  steps_.push_back(Step{Op::end, 0, 0, 0, 0, 0, 0.0});
  fuse_value_steps();
  for (std::size_t r = 0; r < roots_.size(); ++r) {
    const auto root = static_cast<std::size_t>(roots_[r]);
    for (int d = dep_begin_[root]; d < dep_begin_[root + 1]; ++d) {
      const int row = static_cast<int>(r), k = deps_[static_cast<std::size_t>(d)];
      jacobian_entries_.push_back({row, k, row + k * outputs(), 1 + d});
    }
  }
}

Evaluator::Evaluator(std::shared_ptr<const Program> program)
    : program_(std::move(program)),
      values_(static_cast<std::size_t>(std::max(program_->slots(), 1)), 0.0),
      tangents_(program_->deps_.size() + 1, 0.0),
      partials_(static_cast<std::size_t>(program_->partials_), 0.0) {
  const Program& p = *program_;
  for (int i = 0; i < p.inputs_; ++i) tangents_[1 + static_cast<std::size_t>(i)] = 1.0;  // d input / d input
  std::copy(p.constants_.begin(), p.constants_.end(), values_.begin() + p.inputs_);
}

// One dispatch per instruction: a jump table on the op, no bound test (the tape
// ends with Op::end), operands read straight from the slot array.
// One flat jump table over every operation and superinstruction, no bound test (the
// steps end with Op::end), operands read straight from the slot array (the array has
// at least one slot, so the end step's reads are in it).
void Evaluator::run_values() {
  double* v = values_.data();
  for (const Program::Step* s = program_->value_steps_.data();; ++s) {
    const double a = v[s->a], b = v[s->b];
    double& o = v[s->out];
    switch (static_cast<int>(s->op)) {
      case static_cast<int>(Op::end): return;
      case static_cast<int>(Op::sincos): sin_and_cos(a, o, v[s->out2]); break;
      case fused(Op::add, Op::add): o = (a + b) + v[s->out2]; break;
      case fused(Op::add, Op::sub): o = (a + b) - v[s->out2]; break;
      case fused(Op::add, Op::mul): o = (a + b) * v[s->out2]; break;
      case fused(Op::add, Op::div): o = (a + b) / v[s->out2]; break;
      case fused(Op::sub, Op::add): o = (a - b) + v[s->out2]; break;
      case fused(Op::sub, Op::sub): o = (a - b) - v[s->out2]; break;
      case fused(Op::sub, Op::mul): o = (a - b) * v[s->out2]; break;
      case fused(Op::sub, Op::div): o = (a - b) / v[s->out2]; break;
      case fused(Op::mul, Op::add): o = (a * b) + v[s->out2]; break;
      case fused(Op::mul, Op::sub): o = (a * b) - v[s->out2]; break;
      case fused(Op::mul, Op::mul): o = (a * b) * v[s->out2]; break;
      case fused(Op::mul, Op::div): o = (a * b) / v[s->out2]; break;
      case fused(Op::div, Op::add): o = (a / b) + v[s->out2]; break;
      case fused(Op::div, Op::sub): o = (a / b) - v[s->out2]; break;
      case fused(Op::div, Op::mul): o = (a / b) * v[s->out2]; break;
      case fused(Op::div, Op::div): o = (a / b) / v[s->out2]; break;
      default: o = apply(s->op, a, b, s->c);
    }
  }
}

void Evaluator::values(double* out) {
  run_values();
  const double* v = values_.data();
  const int* roots = program_->roots_.data();
  const int m = program_->outputs();
  for (int r = 0; r < m; ++r) out[r] = v[roots[r]];
}

void Evaluator::jacobian(double* out, double* J, int ld) {
  const Program& p = *program_;
  double* v = values_.data();
  double* P = partials_.data();
  for (const Program::Step* s = p.steps_.data(); s->op != Op::end; ++s) {
    const Local l = differentiate(s->op, v[s->a], v[s->b], s->c);
    v[s->out] = l.v;
    if (s->op == Op::sincos) v[s->out2] = l.pa;  // cos a
    P[s->p] = l.pa;
    P[s->p + 1] = l.pb;
  }
  // the chain rule, d s = pa d a + pb d b, on the entries each slot has (T[0] = 0)
  double* T = tangents_.data();
  const Program::Term* t = p.terms_.data();
  for (const Program::Term* end = t + p.terms_.size(); t < end; ++t)
    T[t->dst] = P[t->partial] * T[t->src] + T[t->acc];
  const int m = p.outputs(), n = p.inputs_;
  if (ld == m)  // zero J at once (one contiguous block), then write each output's entries
    std::fill_n(J, static_cast<std::ptrdiff_t>(m) * n, 0.0);
  else
    for (int k = 0; k < n; ++k) std::fill_n(J + static_cast<std::ptrdiff_t>(k) * ld, m, 0.0);
  const int* roots = p.roots_.data();
  for (int r = 0; r < m; ++r) out[r] = v[roots[r]];
  const Program::JacobianEntry* j = p.jacobian_entries_.data();
  const Program::JacobianEntry* end = j + p.jacobian_entries_.size();
  if (ld == m)  // J's entries at their offsets in the contiguous m x n block
    for (; j < end; ++j) J[j->dense] = T[j->t];
  else
    for (; j < end; ++j) J[j->r + static_cast<std::ptrdiff_t>(j->k) * ld] = T[j->t];
}

}  // namespace aidrive::expr
