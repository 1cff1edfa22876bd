// Expressions given as block parameters: parse errors become InputErrors at the
// file:line:col of the offending character (engine/params.hpp, Params::where_in).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/params.hpp"
#include "expr/expr.hpp"

namespace aidrive::expr {

/// The expressions of parameter `name` (a string or a list of strings).
std::vector<std::string> expressions(const Params& p, const std::string& name);

/// Symbols with `variables` and the diagram's params: numbers as parameters.
Symbols symbols(const Params& p, std::vector<Variable> variables);

/// Program::check on parameter `name`; a ParseError is thrown as an InputError
/// naming the block, the parameter, the expression and its place. Returns the
/// variables each expression uses.
std::vector<std::vector<bool>> check_parameter(const Params& p, const std::string& name,
                                               const Symbols& s);

/// Program::compile on parameter `name`, errors as check_parameter's.
std::shared_ptr<const Program> compile_parameter(const Params& p, const std::string& name,
                                                 const Symbols& s);

}  // namespace aidrive::expr
