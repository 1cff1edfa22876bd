// Typed, already-parsed block parameters. Blocks read their parameters from
// here and never see YAML; every value remembers where it was written so an
// error can name the file, line and column.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace aidrive {

/// One parameter value: a number, a boolean, a string, a vector (a flat list),
/// a matrix (a list of rows) or a list of strings (e.g. expressions).
struct Value {
  std::variant<double, bool, std::string, Eigen::VectorXd, Eigen::MatrixXd,
               std::vector<std::string>>
      data;
  std::string where;  ///< "file:line:col", or empty
  /// A string's or each listed string's first character, "file:line:col" (so that
  /// a position inside the text can be named); empty when unknown.
  std::vector<std::string> item_where;

  static Value number(double x, std::string where = {}) { return {x, std::move(where), {}}; }
  static Value vector(Eigen::VectorXd v, std::string where = {}) {
    return {std::move(v), std::move(where), {}};
  }
  static Value matrix(Eigen::MatrixXd m, std::string where = {}) {
    return {std::move(m), std::move(where), {}};
  }
  static Value boolean(bool b, std::string where = {}) { return {b, std::move(where), {}}; }
  static Value string(std::string s, std::string where = {}) {
    return {std::move(s), std::move(where), {}};
  }
  static Value strings(std::vector<std::string> s, std::string where = {}) {
    return {std::move(s), std::move(where), {}};
  }
  std::string kind() const;  ///< "number", "vector of 3", ...
};

/// The parameters of one block instance.
class Params {
 public:
  Params() = default;
  Params(std::string block, std::string type, std::string where = {})
      : block_(std::move(block)), type_(std::move(type)), where_(std::move(where)) {}

  void set(const std::string& name, Value v) { values_[name] = std::move(v); }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  /// True when the parameter is absent or a bare number: only a number
  /// broadcasts to a size; a list, even of one element, has its own length.
  bool broadcasts(const std::string& name) const;
  std::vector<std::string> names() const;
  const std::string& block() const { return block_; }
  const std::string& type() const { return type_; }
  /// Location of a parameter, or of the block when the parameter is absent.
  const std::string& where(const std::string& name) const;

  // Required getters throw InputError when the parameter is missing or has the wrong kind.
  double number(const std::string& name) const;
  double number(const std::string& name, double fallback) const;
  int integer(const std::string& name) const;
  int integer(const std::string& name, int fallback) const;
  bool boolean(const std::string& name) const;
  bool boolean(const std::string& name, bool fallback) const;
  std::string string(const std::string& name) const;
  std::string string(const std::string& name, const std::string& fallback) const;
  /// A number is accepted as a vector of size 1.
  Eigen::VectorXd vector(const std::string& name) const;
  Eigen::VectorXd vector(const std::string& name, const Eigen::VectorXd& fallback) const;
  /// A number is a 1x1 matrix; a flat list is a single row.
  Eigen::MatrixXd matrix(const std::string& name) const;
  Eigen::MatrixXd matrix(const std::string& name, const Eigen::MatrixXd& fallback) const;
  /// A string is a list of one; a number is taken as its text (`0` is the
  /// expression "0").
  std::vector<std::string> strings(const std::string& name) const;
  /// Where character `pos` (0-based) of string `item` of a parameter was written:
  /// "file:line:col" when the file position of that string is known (a string
  /// on one line), else the parameter's location.
  std::string where_in(const std::string& name, int item, int pos) const;
  /// The diagram's `params:` numbers by name (expressions may use them); set by the loader.
  void set_constants(std::map<std::string, double> c) { constants_ = std::move(c); }
  const std::map<std::string, double>& constants() const { return constants_; }
  /// Raw access (e.g. for "scalar or matrix" parameters).
  const Value& value(const std::string& name) const;

  /// Throws an InputError naming this block, the parameter and its location.
  [[noreturn]] void fail(const std::string& name, const std::string& message) const;
  /// fail(name, message) unless `ok`.
  void require(bool ok, const std::string& name, const std::string& message) const {
    if (!ok) fail(name, message);
  }

 private:
  std::string block_, type_, where_;
  std::map<std::string, Value> values_;
  std::map<std::string, double> constants_;
};

}  // namespace aidrive
