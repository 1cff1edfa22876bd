#include "engine/params.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include "engine/errors.hpp"

namespace aidrive {

std::string Value::kind() const {
  struct {
    std::string operator()(double) const { return "a number"; }
    std::string operator()(bool) const { return "a boolean"; }
    std::string operator()(const std::string& s) const {
      return fmt::format("the string \"{}\"", s);
    }
    std::string operator()(const Eigen::VectorXd& v) const {
      return fmt::format("a list of {}", v.size());
    }
    std::string operator()(const Eigen::MatrixXd& m) const {
      return fmt::format("a {}x{} matrix", m.rows(), m.cols());
    }
    std::string operator()(const std::vector<std::string>& l) const {
      return fmt::format("a list of {} string{}", l.size(), l.size() == 1 ? "" : "s");
    }
  } visitor;
  return std::visit(visitor, data);
}

std::vector<std::string> Params::names() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : values_) out.push_back(k);
  return out;
}

const std::string& Params::where(const std::string& name) const {
  auto it = values_.find(name);
  return it != values_.end() && !it->second.where.empty() ? it->second.where : where_;
}

void Params::fail(const std::string& name, const std::string& message) const {
  throw InputError(fmt::format("block '{}' ({}): parameter '{}': {}", block_, type_, name, message),
                   where(name));
}

bool Params::broadcasts(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() || std::holds_alternative<double>(it->second.data);
}

std::vector<std::string> Params::strings(const std::string& name) const {
  const Value& v = value(name);
  if (const auto* l = std::get_if<std::vector<std::string>>(&v.data)) return *l;
  if (const auto* s = std::get_if<std::string>(&v.data)) return {*s};
  if (const double* d = std::get_if<double>(&v.data)) return {fmt::format("{}", *d)};
  if (const auto* vec = std::get_if<Eigen::VectorXd>(&v.data)) {
    std::vector<std::string> out;
    for (double x : *vec) out.push_back(fmt::format("{}", x));
    return out;
  }
  fail(name, "expected a string or a list of strings, got " + v.kind());
}

std::string Params::where_in(const std::string& name, int item, int pos) const {
  auto it = values_.find(name);
  if (it == values_.end()) return where_;
  const Value& v = it->second;
  if (item < 0 || static_cast<std::size_t>(item) >= v.item_where.size() ||
      v.item_where[static_cast<std::size_t>(item)].empty())
    return where(name);
  const std::string& w = v.item_where[static_cast<std::size_t>(item)];
  const auto colon = w.rfind(':');
  if (colon == std::string::npos) return w;
  char* end = nullptr;
  const long col = std::strtol(w.c_str() + colon + 1, &end, 10);
  if (!end || *end != '\0' || col < 1) return w;
  return fmt::format("{}:{}", w.substr(0, colon), col + pos);
}

const Value& Params::value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) fail(name, "is required but missing");
  return it->second;
}

double Params::number(const std::string& name) const {
  const Value& v = value(name);
  if (const double* d = std::get_if<double>(&v.data)) return *d;
  fail(name, "expected a number, got " + v.kind());
}

double Params::number(const std::string& name, double fallback) const {
  return has(name) ? number(name) : fallback;
}

int Params::integer(const std::string& name) const {
  double d = number(name);
  if (d != std::floor(d) || std::abs(d) > 1e9)
    fail(name, fmt::format("expected an integer, got {}", d));
  return static_cast<int>(d);
}

int Params::integer(const std::string& name, int fallback) const {
  return has(name) ? integer(name) : fallback;
}

bool Params::boolean(const std::string& name) const {
  const Value& v = value(name);
  if (const bool* b = std::get_if<bool>(&v.data)) return *b;
  fail(name, "expected true or false, got " + v.kind());
}

bool Params::boolean(const std::string& name, bool fallback) const {
  return has(name) ? boolean(name) : fallback;
}

std::string Params::string(const std::string& name) const {
  const Value& v = value(name);
  if (const auto* s = std::get_if<std::string>(&v.data)) return *s;
  fail(name, "expected a string, got " + v.kind());
}

std::string Params::string(const std::string& name, const std::string& fallback) const {
  return has(name) ? string(name) : fallback;
}

Eigen::VectorXd Params::vector(const std::string& name) const {
  const Value& v = value(name);
  if (const auto* vec = std::get_if<Eigen::VectorXd>(&v.data)) return *vec;
  if (const double* d = std::get_if<double>(&v.data)) return Eigen::VectorXd::Constant(1, *d);
  fail(name, "expected a number or a list of numbers, got " + v.kind());
}

Eigen::VectorXd Params::vector(const std::string& name, const Eigen::VectorXd& fallback) const {
  return has(name) ? vector(name) : fallback;
}

Eigen::MatrixXd Params::matrix(const std::string& name) const {
  const Value& v = value(name);
  if (const auto* m = std::get_if<Eigen::MatrixXd>(&v.data)) return *m;
  if (const auto* vec = std::get_if<Eigen::VectorXd>(&v.data)) return vec->transpose();
  if (const double* d = std::get_if<double>(&v.data)) return Eigen::MatrixXd::Constant(1, 1, *d);
  fail(name, "expected a matrix (a list of rows), got " + v.kind());
}

Eigen::MatrixXd Params::matrix(const std::string& name, const Eigen::MatrixXd& fallback) const {
  return has(name) ? matrix(name) : fallback;
}

}  // namespace aidrive
