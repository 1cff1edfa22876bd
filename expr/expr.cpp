#include "expr/expr.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <map>
#include <tuple>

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
    case Op::sign: return a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0);
    case Op::log_positive: return a > 0 ? std::log(a) : 0.0;
    case Op::pick_le:
    case Op::pick_ge:
    case Op::end:
    case Op::fused_first: break;
  }
  return 0.0;
}

bool unary(Op op) {
  return !(op == Op::add || op == Op::sub || op == Op::mul || op == Op::div || op == Op::pow ||
           op == Op::atan2 || op == Op::min || op == Op::max || op == Op::pick_le ||
           op == Op::pick_ge);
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

// sin(x) and cos(x) of the same slot (a rotation: v cos(h), v sin(h); a sin and the
// cos of its derivative) become one sincos at the first of the two: libm computes
// both for the price of about one.
namespace {

void fuse_sin_cos(std::vector<Instruction>& tape) {
  for (std::size_t i = 0; i < tape.size(); ++i) {
    Instruction& first = tape[i];
    if (first.op != Op::sin && first.op != Op::cos) continue;
    const Op other = first.op == Op::sin ? Op::cos : Op::sin;
    for (std::size_t j = i + 1; j < tape.size(); ++j) {
      if (tape[j].op != other || tape[j].a != first.a) continue;
      const int sin_slot = first.op == Op::sin ? first.out : tape[j].out;
      const int cos_slot = first.op == Op::sin ? tape[j].out : first.out;
      first.op = Op::sincos;
      first.out = sin_slot;
      first.out2 = cos_slot;
      tape.erase(tape.begin() + static_cast<std::ptrdiff_t>(j));
      break;
    }
  }
}

bool arithmetic(Op op) { return op == Op::add || op == Op::sub || op == Op::mul || op == Op::div; }

// The superinstruction (a op1 b) op2 d (expr.hpp: fused_first + 4 op1 + op2).
constexpr int fused(Op op1, Op op2) {
  return static_cast<int>(Op::fused_first) + 4 * static_cast<int>(op1) + static_cast<int>(op2);
}
// and -(a op1 b), after the 16 of those
constexpr int fused_neg(Op op1) { return fused(Op::add, Op::add) + 16 + static_cast<int>(op1); }

// The slots an instruction reads.
template <class F>
void for_operands(const Instruction& ins, F&& f) {
  f(ins.a);
  if (!unary(ins.op)) f(ins.b);
  if (ins.op == Op::pick_le || ins.op == Op::pick_ge) {
    f(ins.d);
    f(ins.e);
  }
}

}  // namespace

// The Jacobian tape: for every instruction, the derivative of its result with respect
// to each input it depends on, d out = (d out/d a) d a + (d out/d b) d b, emitted as
// instructions over the value slots, with constants folded, x * 0, x * 1, x + 0 and
// 0 / x simplified, and every instruction shared with one already emitted.
struct Differentiator {
  Program& p;
  std::vector<double> value;  // per id: a constant's value (0 for a run-time slot)
  std::vector<bool> constant;
  std::map<std::uint64_t, int> constant_ids;
  using Key = std::tuple<int, int, int, int, int, std::uint64_t>;
  std::map<Key, int> known;
  std::map<int, int> negation;  // id of -x -> id of x
  std::vector<Instruction> extra;                     // the derivatives' instructions
  std::vector<std::map<int, int>> tangent;            // per value id: input -> id of d id/d input

  Differentiator(Program& program, const std::vector<double>& constants, int ids)
      : p(program), value(static_cast<std::size_t>(ids), 0.0),
        constant(static_cast<std::size_t>(ids), false), tangent(static_cast<std::size_t>(ids)) {
    for (std::size_t i = 0; i < constants.size(); ++i) {
      const auto id = static_cast<std::size_t>(p.inputs_) + i;
      value[id] = constants[i];
      constant[id] = true;
      constant_ids.emplace(std::bit_cast<std::uint64_t>(constants[i]), static_cast<int>(id));
    }
    for (const Instruction& ins : p.tape_) {
      if (ins.op == Op::sincos) {
        known[key(Op::sin, ins.a, ins.a, 0, 0, 0.0)] = ins.out;
        known[key(Op::cos, ins.a, ins.a, 0, 0, 0.0)] = ins.out2;
      } else {
        known[key(ins.op, ins.a, ins.b, ins.d, ins.e, ins.c)] = ins.out;
        if (ins.op == Op::neg) negation[ins.out] = ins.a;
      }
    }
  }

  static Key key(Op op, int a, int b, int d, int e, double c) {
    return {static_cast<int>(op), a, b, d, e, std::bit_cast<std::uint64_t>(c)};
  }
  int fresh(double v, bool is_constant) {
    value.push_back(v);
    constant.push_back(is_constant);
    return static_cast<int>(value.size()) - 1;
  }
  int K(double v) {
    const auto bits = std::bit_cast<std::uint64_t>(v);
    if (auto it = constant_ids.find(bits); it != constant_ids.end()) return it->second;
    return constant_ids[bits] = fresh(v, true);
  }
  bool is(int id, double v) const {
    return constant[static_cast<std::size_t>(id)] && value[static_cast<std::size_t>(id)] == v;
  }
  bool zero(int id) const { return is(id, 0.0); }

  int emit(Op op, int a, int b = -1, double c = 0.0, int d = 0, int e = 0) {
    if (unary(op)) b = a;
    const auto ca = constant[static_cast<std::size_t>(a)], cb = constant[static_cast<std::size_t>(b)];
    const double va = value[static_cast<std::size_t>(a)], vb = value[static_cast<std::size_t>(b)];
    if (op == Op::pick_le || op == Op::pick_ge) {
      if (d == e) return d;
      if (ca && cb) return (op == Op::pick_le ? va <= vb : va >= vb) ? d : e;
    } else if (ca && cb) {
      return K(apply(op, va, vb, c));
    }
    switch (op) {
      case Op::add:
        if (zero(a)) return b;
        if (zero(b)) return a;
        break;
      case Op::sub:
        if (zero(b)) return a;
        if (zero(a)) return emit(Op::neg, b);
        break;
      case Op::mul:
        if (zero(a) || zero(b)) return K(0.0);
        if (is(a, 1.0)) return b;
        if (is(b, 1.0)) return a;
        if (is(a, -1.0)) return emit(Op::neg, b);
        if (is(b, -1.0)) return emit(Op::neg, a);
        // (-x) y = -(x y) exactly: the negation moves out, where it fuses with the product
        if (auto n = negation.find(a); n != negation.end()) return emit(Op::neg, emit(Op::mul, n->second, b));
        if (auto n = negation.find(b); n != negation.end()) return emit(Op::neg, emit(Op::mul, a, n->second));
        break;
      case Op::div:
        if (zero(a)) return K(0.0);
        if (is(b, 1.0)) return a;
        if (auto n = negation.find(a); n != negation.end()) return emit(Op::neg, emit(Op::div, n->second, b));
        break;
      case Op::neg:
        if (auto n = negation.find(a); n != negation.end()) return n->second;  // -(-x) = x
        break;
      default: break;
    }
    const Key k = key(op, a, b, d, e, c);
    if (auto it = known.find(k); it != known.end()) return it->second;
    const int out = fresh(0.0, false);
    extra.push_back(Instruction{op, a, b, c, out, -1, d, e});
    if (op == Op::neg) negation[out] = a;
    return known[k] = out;
  }

  // partial * dx, the partial emitted only when dx is not zero.
  template <class Partial>
  int times(Partial&& partial, int dx) {
    return zero(dx) ? K(0.0) : emit(Op::mul, partial(), dx);
  }

  // d out / d input k from the operands' derivatives da, db (eq.: the chain rule).
  int derivative(const Instruction& ins, int da, int db) {
    const int a = ins.a, b = ins.b, v = ins.out;
    switch (ins.op) {
      case Op::add: return emit(Op::add, da, db);
      case Op::sub: return emit(Op::sub, da, db);
      case Op::mul:
        return emit(Op::add, times([&] { return b; }, da), times([&] { return a; }, db));
      case Op::div:  // (da - v db) / b
        return emit(Op::div, emit(Op::sub, da, times([&] { return v; }, db)), b);
      case Op::neg: return emit(Op::neg, da);
      case Op::square: return times([&] { return emit(Op::mul, K(2.0), a); }, da);
      case Op::pow_const:
        return times(
            [&] {
              const double e = ins.c - 1.0;
              const int power = e == 0.0   ? K(1.0)
                                : e == 1.0 ? a
                                : e == 2.0 ? emit(Op::square, a)
                                           : emit(Op::pow_const, a, -1, e);
              return emit(Op::mul, K(ins.c), power);
            },
            da);
      case Op::pow:  // b a^(b-1) da + a^b log a db (d/db defined for a > 0, else 0)
        return emit(
            Op::add,
            times([&] { return emit(Op::mul, b, emit(Op::pow, a, emit(Op::sub, b, K(1.0)))); }, da),
            times([&] { return emit(Op::mul, v, emit(Op::log_positive, a)); }, db));
      case Op::sin: return times([&] { return emit(Op::cos, a); }, da);
      case Op::cos: return times([&] { return emit(Op::neg, emit(Op::sin, a)); }, da);
      case Op::tan:
        return times([&] { return emit(Op::add, K(1.0), emit(Op::square, v)); }, da);
      case Op::asin:
        return emit(Op::div, da, emit(Op::sqrt, emit(Op::sub, K(1.0), emit(Op::square, a))));
      case Op::acos:
        return emit(Op::neg,
                    emit(Op::div, da, emit(Op::sqrt, emit(Op::sub, K(1.0), emit(Op::square, a)))));
      case Op::atan: return emit(Op::div, da, emit(Op::add, K(1.0), emit(Op::square, a)));
      case Op::exp: return times([&] { return v; }, da);
      case Op::log: return emit(Op::div, da, a);
      case Op::sqrt: return times([&] { return emit(Op::div, K(0.5), v); }, da);
      case Op::tanh:
        return times([&] { return emit(Op::sub, K(1.0), emit(Op::square, v)); }, da);
      case Op::abs: return times([&] { return emit(Op::sign, a); }, da);
      case Op::atan2:  // atan2(y = a, x = b): (b da - a db) / (a^2 + b^2)
        return emit(Op::div,
                    emit(Op::sub, times([&] { return b; }, da), times([&] { return a; }, db)),
                    emit(Op::add, emit(Op::square, a), emit(Op::square, b)));
      case Op::min: return emit(Op::pick_le, a, b, 0.0, da, db);
      case Op::max: return emit(Op::pick_ge, a, b, 0.0, da, db);
      default: break;
    }
    throw std::logic_error("expr: no derivative for this instruction");
  }

  // Steps of a tape (slots already final): an arithmetic instruction whose only use is
  // operand a of another (or of a negation) moves into it as one superinstruction
  // (slots are written once, so computing it later gives the same number). `demanded`:
  // the slots read after the steps (the outputs and the Jacobian's computed entries).
  static std::vector<Program::Step> steps_of(const std::vector<Instruction>& tape,
                                      const std::vector<int>& demanded, int slots) {
    std::vector<int> uses(static_cast<std::size_t>(slots), 0);
    std::vector<int> producer(static_cast<std::size_t>(slots), -1);
    for (std::size_t i = 0; i < tape.size(); ++i) {
      for_operands(tape[i], [&](int s) { ++uses[static_cast<std::size_t>(s)]; });
      producer[static_cast<std::size_t>(tape[i].out)] = static_cast<int>(i);
    }
    for (int s : demanded) ++uses[static_cast<std::size_t>(s)];
    const auto step = [](const Instruction& ins) {
      return Program::Step{ins.op, ins.a, ins.b, ins.out,
                           ins.op == Op::sincos ? ins.out2 : ins.d, ins.e, ins.c};
    };
    std::vector<bool> absorbed(tape.size(), false), fuses(tape.size(), false);
    std::vector<Program::Step> fused_into(tape.size());
    for (std::size_t i = 0; i < tape.size(); ++i) {
      const Instruction& outer = tape[i];
      const int inner = producer[static_cast<std::size_t>(outer.a)];
      const bool negation = outer.op == Op::neg;
      if (!(arithmetic(outer.op) || negation) || inner < 0 || (!negation && outer.b == outer.a) ||
          uses[static_cast<std::size_t>(outer.a)] != 1)
        continue;
      const Instruction& in = tape[static_cast<std::size_t>(inner)];
      // (one that has absorbed one stays whole: one superinstruction is two operations)
      if (!arithmetic(in.op) || fuses[static_cast<std::size_t>(inner)]) continue;
      absorbed[static_cast<std::size_t>(inner)] = true;
      fuses[i] = true;
      fused_into[i] = Program::Step{
          static_cast<Op>(negation ? fused_neg(in.op) : fused(in.op, outer.op)), in.a, in.b,
          outer.out, negation ? 0 : outer.b, 0, 0.0};
    }
    std::vector<Program::Step> steps;
    for (std::size_t i = 0; i < tape.size(); ++i)
      if (!absorbed[i]) steps.push_back(fuses[i] ? fused_into[i] : step(tape[i]));
    steps.push_back(Program::Step{Op::end, 0, 0, 0, 0, 0, 0.0});
    return steps;
  }

  void set(int id, int input, int d) {
    if (!zero(d)) tangent[static_cast<std::size_t>(id)][input] = d;  // structural zeros stay out
  }

  void differentiate() {
    for (int k = 0; k < p.inputs_; ++k) tangent[static_cast<std::size_t>(k)][k] = K(1.0);
    for (const Instruction& ins : p.tape_) {
      const auto& ta = tangent[static_cast<std::size_t>(ins.a)];
      const auto& tb = tangent[static_cast<std::size_t>(ins.b)];
      std::vector<int> inputs;
      for (const auto& [k, d] : ta) inputs.push_back(k);
      if (!unary(ins.op))
        for (const auto& [k, d] : tb) inputs.push_back(k);
      std::sort(inputs.begin(), inputs.end());
      inputs.erase(std::unique(inputs.begin(), inputs.end()), inputs.end());
      for (int k : inputs) {
        const auto ia = ta.find(k), ib = tb.find(k);
        const int da = ia != ta.end() ? ia->second : K(0.0);
        const int db = ib != tb.end() ? ib->second : K(0.0);
        if (ins.op == Op::sincos) {  // d sin = cos da, d cos = -sin da
          set(ins.out, k, times([&] { return ins.out2; }, da));
          set(ins.out2, k, times([&] { return emit(Op::neg, ins.out); }, da));
        } else {
          set(ins.out, k, derivative(ins, da, db));
        }
      }
    }
  }

  // The final slots (expr.hpp, Program: [inputs | constants | the Jacobian's constant
  // image | the rest]) and the steps.
  void lay_out(const std::vector<int>& roots) {
    const int m = p.outputs_, n = p.inputs_;
    // the Jacobian tape: values, then derivatives, only what an entry needs
    std::vector<Instruction> all = p.tape_;
    std::vector<bool> live(value.size(), false);
    struct Entry {
      int r, k, id;
    };
    std::vector<Entry> entries;  // the Jacobian's structurally nonzero entries
    for (int r = 0; r < m; ++r)
      for (const auto& [k, d] : tangent[static_cast<std::size_t>(roots[static_cast<std::size_t>(r)])])
        entries.push_back({r, k, d});
    for (const Entry& e : entries) live[static_cast<std::size_t>(e.id)] = true;
    for (auto it = extra.rbegin(); it != extra.rend(); ++it)
      if (live[static_cast<std::size_t>(it->out)])
        for_operands(*it, [&](int s) { live[static_cast<std::size_t>(s)] = true; });
    for (const Instruction& ins : extra)
      if (live[static_cast<std::size_t>(ins.out)]) all.push_back(ins);
    fuse_sin_cos(all);
    p.jacobian_tape_ = all;

    // slots: inputs, the constants the tapes and the outputs read, the image, the rest
    std::vector<int> slot(value.size(), -1);
    for (int k = 0; k < n; ++k) slot[static_cast<std::size_t>(k)] = k;
    int next = n;
    const auto place_constant = [&](int s) {
      if (constant[static_cast<std::size_t>(s)] && slot[static_cast<std::size_t>(s)] < 0)
        slot[static_cast<std::size_t>(s)] = next++;
    };
    for (const auto* tape : {&p.tape_, &p.jacobian_tape_})
      for (const Instruction& ins : *tape) for_operands(ins, place_constant);
    for (int root : roots) place_constant(root);
    p.jacobian_image_ = next;
    next += m * n;
    for (const Instruction& ins : p.jacobian_tape_)
      for (int out : {ins.out, ins.out2})
        if (out >= 0 && slot[static_cast<std::size_t>(out)] < 0) slot[static_cast<std::size_t>(out)] = next++;
    p.initial_.assign(static_cast<std::size_t>(next), 0.0);
    for (std::size_t id = 0; id < value.size(); ++id)
      if (constant[id] && slot[id] >= 0) p.initial_[static_cast<std::size_t>(slot[id])] = value[id];
    for (const Entry& e : entries) {
      const auto id = static_cast<std::size_t>(e.id);
      if (constant[id])  // in the image from the start (the structural zeros stay 0)
        p.initial_[static_cast<std::size_t>(p.jacobian_image_ + e.r + e.k * m)] = value[id];
      else
        p.jacobian_entries_.push_back({e.r, e.k, e.r + e.k * m, slot[id]});
    }
    for (int root : roots) p.output_slots_.push_back(slot[static_cast<std::size_t>(root)]);

    const auto renumber = [&](std::vector<Instruction>& tape) {
      const auto at = [&](int id) { return slot[static_cast<std::size_t>(id)]; };
      for (Instruction& ins : tape) {
        ins.a = at(ins.a);
        ins.b = at(ins.b);
        ins.out = at(ins.out);
        if (ins.out2 >= 0) ins.out2 = at(ins.out2);
        if (ins.op == Op::pick_le || ins.op == Op::pick_ge) {
          ins.d = at(ins.d);
          ins.e = at(ins.e);
        }
      }
    };
    renumber(p.tape_);
    renumber(p.jacobian_tape_);
    std::vector<int> value_demanded = p.output_slots_, jacobian_demanded = p.output_slots_;
    for (const auto& e : p.jacobian_entries_) jacobian_demanded.push_back(e.slot);
    p.value_steps_ = steps_of(p.tape_, value_demanded, next);
    p.jacobian_steps_ = steps_of(p.jacobian_tape_, jacobian_demanded, next);
  }
};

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
  // Number the slots: [inputs | constants | tape] (ids; the final layout comes later).
  std::vector<double> constants;
  auto constant_of = [&](double v) {
    constants.push_back(v);
    return static_cast<int>(constants.size()) - 1;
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
  const int base_tape = p.inputs_ + static_cast<int>(constants.size());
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
  std::vector<int> root_ids;
  for (std::size_t r = 0; r < roots.size(); ++r) root_ids.push_back(slot(roots[r], root_const[r]));
  p.outputs_ = static_cast<int>(roots.size());
  fuse_sin_cos(p.tape_);
  Differentiator d(p, constants, base_tape + static_cast<int>(c.tape.size()));
  d.differentiate();
  d.lay_out(root_ids);
  return p;
}

namespace {

// Direct threading: each step ends by jumping straight to the next step's code
// through one table over every operation and superinstruction (labels as values, a
// GNU extension that GCC and Clang have: one indirect jump per step, each at its own
// place, which the processor predicts better than one shared switch), no bound test
// (the steps end with Op::end), operands read straight from the register file.
}  // namespace

void Evaluator::run(const Program::Step* s, double* v) {
  static const void* const table[] = {
      &&op_add, &&op_sub, &&op_mul, &&op_div, &&op_neg,
      &&op_square, &&op_pow_const, &&op_pow, &&op_sin, &&op_cos,
      &&op_tan, &&op_asin, &&op_acos, &&op_atan, &&op_exp,
      &&op_log, &&op_sqrt, &&op_tanh, &&op_abs, &&op_atan2,
      &&op_min, &&op_max, &&op_sincos, &&op_sign, &&op_log_positive,
      &&op_pick_le, &&op_pick_ge, &&op_end, &&fused_add_add, &&fused_add_sub,
      &&fused_add_mul, &&fused_add_div, &&fused_sub_add, &&fused_sub_sub, &&fused_sub_mul,
      &&fused_sub_div, &&fused_mul_add, &&fused_mul_sub, &&fused_mul_mul, &&fused_mul_div,
      &&fused_div_add, &&fused_div_sub, &&fused_div_mul, &&fused_div_div, &&negated_add,
      &&negated_sub, &&negated_mul, &&negated_div,
  };
  static_assert(std::size(table) == fused_neg(Op::div) + 1, "one label per operation, in order");
  static_assert(static_cast<int>(Op::fused_first) == static_cast<int>(Op::end) + 1);
#define AIDRIVE_EXPR_NEXT goto* table[static_cast<int>((++s)->op)]
  goto* table[static_cast<int>(s->op)];
op_add:
  v[s->out] = v[s->a] + v[s->b];
  AIDRIVE_EXPR_NEXT;
op_sub:
  v[s->out] = v[s->a] - v[s->b];
  AIDRIVE_EXPR_NEXT;
op_mul:
  v[s->out] = v[s->a] * v[s->b];
  AIDRIVE_EXPR_NEXT;
op_div:
  v[s->out] = v[s->a] / v[s->b];
  AIDRIVE_EXPR_NEXT;
op_neg:
  v[s->out] = -v[s->a];
  AIDRIVE_EXPR_NEXT;
op_square:
  v[s->out] = v[s->a] * v[s->a];
  AIDRIVE_EXPR_NEXT;
op_pow_const:
  v[s->out] = std::pow(v[s->a], s->c);
  AIDRIVE_EXPR_NEXT;
op_pow:
  v[s->out] = std::pow(v[s->a], v[s->b]);
  AIDRIVE_EXPR_NEXT;
op_sin:
  v[s->out] = std::sin(v[s->a]);
  AIDRIVE_EXPR_NEXT;
op_cos:
  v[s->out] = std::cos(v[s->a]);
  AIDRIVE_EXPR_NEXT;
op_tan:
  v[s->out] = std::tan(v[s->a]);
  AIDRIVE_EXPR_NEXT;
op_asin:
  v[s->out] = std::asin(v[s->a]);
  AIDRIVE_EXPR_NEXT;
op_acos:
  v[s->out] = std::acos(v[s->a]);
  AIDRIVE_EXPR_NEXT;
op_atan:
  v[s->out] = std::atan(v[s->a]);
  AIDRIVE_EXPR_NEXT;
op_exp:
  v[s->out] = std::exp(v[s->a]);
  AIDRIVE_EXPR_NEXT;
op_log:
  v[s->out] = std::log(v[s->a]);
  AIDRIVE_EXPR_NEXT;
op_sqrt:
  v[s->out] = std::sqrt(v[s->a]);
  AIDRIVE_EXPR_NEXT;
op_tanh:
  v[s->out] = std::tanh(v[s->a]);
  AIDRIVE_EXPR_NEXT;
op_abs:
  v[s->out] = std::abs(v[s->a]);
  AIDRIVE_EXPR_NEXT;
op_atan2:
  v[s->out] = std::atan2(v[s->a], v[s->b]);
  AIDRIVE_EXPR_NEXT;
op_min:
  v[s->out] = v[s->a] <= v[s->b] ? v[s->a] : v[s->b];
  AIDRIVE_EXPR_NEXT;
op_max:
  v[s->out] = v[s->a] >= v[s->b] ? v[s->a] : v[s->b];
  AIDRIVE_EXPR_NEXT;
op_sincos:
  ::sincos(v[s->a], &v[s->out], &v[s->d]);  // glibc: both slots at once
  AIDRIVE_EXPR_NEXT;
op_sign:
  v[s->out] = v[s->a] > 0 ? 1.0 : (v[s->a] < 0 ? -1.0 : 0.0);
  AIDRIVE_EXPR_NEXT;
op_log_positive:
  v[s->out] = v[s->a] > 0 ? std::log(v[s->a]) : 0.0;
  AIDRIVE_EXPR_NEXT;
op_pick_le:
  v[s->out] = v[s->a] <= v[s->b] ? v[s->d] : v[s->e];
  AIDRIVE_EXPR_NEXT;
op_pick_ge:
  v[s->out] = v[s->a] >= v[s->b] ? v[s->d] : v[s->e];
  AIDRIVE_EXPR_NEXT;
op_end:
  return;
fused_add_add:
  v[s->out] = (v[s->a] + v[s->b]) + v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_add_sub:
  v[s->out] = (v[s->a] + v[s->b]) - v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_add_mul:
  v[s->out] = (v[s->a] + v[s->b]) * v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_add_div:
  v[s->out] = (v[s->a] + v[s->b]) / v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_sub_add:
  v[s->out] = (v[s->a] - v[s->b]) + v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_sub_sub:
  v[s->out] = (v[s->a] - v[s->b]) - v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_sub_mul:
  v[s->out] = (v[s->a] - v[s->b]) * v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_sub_div:
  v[s->out] = (v[s->a] - v[s->b]) / v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_mul_add:
  v[s->out] = (v[s->a] * v[s->b]) + v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_mul_sub:
  v[s->out] = (v[s->a] * v[s->b]) - v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_mul_mul:
  v[s->out] = (v[s->a] * v[s->b]) * v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_mul_div:
  v[s->out] = (v[s->a] * v[s->b]) / v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_div_add:
  v[s->out] = (v[s->a] / v[s->b]) + v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_div_sub:
  v[s->out] = (v[s->a] / v[s->b]) - v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_div_mul:
  v[s->out] = (v[s->a] / v[s->b]) * v[s->d];
  AIDRIVE_EXPR_NEXT;
fused_div_div:
  v[s->out] = (v[s->a] / v[s->b]) / v[s->d];
  AIDRIVE_EXPR_NEXT;
negated_add:
  v[s->out] = -(v[s->a] + v[s->b]);
  AIDRIVE_EXPR_NEXT;
negated_sub:
  v[s->out] = -(v[s->a] - v[s->b]);
  AIDRIVE_EXPR_NEXT;
negated_mul:
  v[s->out] = -(v[s->a] * v[s->b]);
  AIDRIVE_EXPR_NEXT;
negated_div:
  v[s->out] = -(v[s->a] / v[s->b]);
  AIDRIVE_EXPR_NEXT;
#undef AIDRIVE_EXPR_NEXT
}

Evaluator::Evaluator(std::shared_ptr<const Program> program)
    : program_(std::move(program)), values_(program_->initial_) {
  if (values_.empty()) values_.push_back(0.0);
}

// The outputs and the Jacobian's computed entries are gathered one by one: a wide copy
// of slots the steps have just written, one by one, would wait for those stores to
// reach the cache (no store-to-load forwarding), which stalls the processor where it
// could overlap this call with the next. The image it copies wide is never written.
void Evaluator::values(double* out) {
  const Program& p = *program_;
  double* v = values_.data();
  run(p.value_steps_.data(), v);
  const int* slots = p.output_slots_.data();
  for (int r = 0, m = p.outputs_; r < m; ++r) out[r] = v[slots[r]];
}

void Evaluator::jacobian(double* out, double* J, int ld) {
  const Program& p = *program_;
  double* v = values_.data();
  run(p.jacobian_steps_.data(), v);
  const int m = p.outputs_, n = p.inputs_;
  const int* slots = p.output_slots_.data();
  for (int r = 0; r < m; ++r) out[r] = v[slots[r]];
  const double* image = v + p.jacobian_image_;  // the constant entries and the zeros
  const Program::JacobianEntry* e = p.jacobian_entries_.data();
  const Program::JacobianEntry* end = e + p.jacobian_entries_.size();
  if (ld == m) {  // J is the image, then its computed entries
    std::copy_n(image, static_cast<std::ptrdiff_t>(m) * n, J);
    for (; e < end; ++e) J[e->dense] = v[e->slot];
  } else {
    for (int k = 0; k < n; ++k)
      std::copy_n(image + static_cast<std::ptrdiff_t>(k) * m, m, J + static_cast<std::ptrdiff_t>(k) * ld);
    for (; e < end; ++e) J[e->r + static_cast<std::ptrdiff_t>(e->k) * ld] = v[e->slot];
  }
}

}  // namespace aidrive::expr
