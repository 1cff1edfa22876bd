#include "expr/parameters.hpp"

#include <fmt/format.h>

#include "engine/errors.hpp"

namespace aidrive::expr {

std::vector<std::string> expressions(const Params& p, const std::string& name) {
  std::vector<std::string> e = p.strings(name);
  p.require(!e.empty(), name, "needs at least one expression");
  return e;
}

Symbols symbols(const Params& p, std::vector<Variable> variables) {
  return {std::move(variables), p.constants()};
}

namespace {
template <class F>
auto reporting(const Params& p, const std::string& name, F&& f) {
  try {
    return f();
  } catch (const ParseError& e) {
    const std::size_t count = p.strings(name).size();
    throw InputError(
        fmt::format("block '{}' ({}): parameter '{}'{}: {}", p.block(), p.type(), name,
                    count > 1 ? fmt::format(", expression {}", e.item()) : std::string(), e.what()),
        p.where_in(name, e.item(), e.position()));
  }
}
}  // namespace

std::vector<std::vector<bool>> check_parameter(const Params& p, const std::string& name,
                                               const Symbols& s) {
  return reporting(p, name, [&] { return Program::check(expressions(p, name), s); });
}

std::shared_ptr<const Program> compile_parameter(const Params& p, const std::string& name,
                                                 const Symbols& s) {
  return reporting(p, name, [&] {
    return std::make_shared<const Program>(Program::compile(expressions(p, name), s));
  });
}

}  // namespace aidrive::expr
