#include "tests/support/sim_helpers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <regex>
#include <stdexcept>

#include "blocks/ai/register.hpp"
#include "blocks/generic/register.hpp"
#include "plant/register.hpp"

namespace aidrive::test {

const Registry& all_blocks() {
  static const Registry registry = [] {
    Registry r;
    register_generic_blocks(r);
    register_ai_blocks(r);
    register_plant_blocks(r);
    return r;
  }();
  return registry;
}

std::vector<Override> mutation_overrides(const std::string& yaml) {
  std::vector<Override> out;
  const char* env = std::getenv("AIDRIVE_MUTATION");
  if (!env) return out;
  const std::string all = env;
  std::size_t pos = 0;
  while (pos <= all.size()) {
    const std::size_t end = std::min(all.find(';', pos), all.size());
    const std::string item = all.substr(pos, end - pos);
    pos = end + 1;
    if (item.empty()) continue;
    Override o = parse_override(item);
    const std::string block = o.key.substr(0, o.key.find('.'));
    // A block entry is "  name:" (or "  name: {") at two spaces under `blocks:`.
    const bool applies = block == "params" || block == "time" ||
                         std::regex_search(yaml, std::regex("\n  " + block + ":"));
    if (applies) out.push_back(o);
  }
  return out;
}

Params mutated(Params p) {
  for (const Override& o : mutation_overrides("\n  " + p.block() + ":")) {
    const std::size_t dot = o.key.find('.');
    if (o.key.substr(0, dot) != p.block()) continue;  // params./time. have no block here
    const std::string name = o.key.substr(dot + 1);
    if (o.value.front() == '[')
      throw InputError(
          fmt::format("--set '{}={}': a list cannot be applied to a block built "
                      "directly (tests/support/sim_helpers.cpp)",
                      o.key, o.value));
    char* end = nullptr;
    const double x = std::strtod(o.value.c_str(), &end);
    if (o.value == "true" || o.value == "false")
      p.set(name, Value::boolean(o.value == "true"));
    else if (end == o.value.c_str() + o.value.size())
      p.set(name, Value::number(x));
    else
      p.set(name, Value::string(o.value));
  }
  return p;
}

RunResult run_yaml(const std::string& yaml, const std::vector<Override>& given) {
  std::vector<Override> overrides = given;
  for (auto& o : mutation_overrides(yaml)) overrides.push_back(o);
  LoadedDiagram d = load_diagram_string(yaml, all_blocks(), overrides);
  RunResult result;
  Simulator sim(*d.diagram, d.time);
  sim.set_log(&result.log, d.log);
  result.stats = sim.run();
  return result;
}

RunResult run_file(const std::string& relative, const std::vector<std::string>& sets) {
  std::vector<Override> overrides;
  for (const auto& s : sets) overrides.push_back(parse_override(s));
  LoadedDiagram d = load_diagram_file(source_path(relative), all_blocks(), overrides);
  RunResult result;
  Simulator sim(*d.diagram, d.time);
  sim.set_log(&result.log, d.log);
  result.stats = sim.run();
  return result;
}

std::vector<std::string> plus(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

LogDifference largest_difference(const MemoryLog& reference, const MemoryLog& other) {
  if (reference.columns() != other.columns() || reference.rows() != other.rows())
    throw std::invalid_argument(fmt::format(
        "largest_difference: logs of {} and {} columns, {} and {} rows", reference.columns().size(),
        other.columns().size(), reference.rows(), other.rows()));
  LogDifference worst;
  for (const auto& name : reference.columns()) {
    const auto& x = reference.column(name);
    const auto& y = other.column(name);
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    double d = 0;
    for (std::size_t k = 0; k < x.size(); ++k) d = std::max(d, std::abs(x[k] - y[k]));
    d /= std::max(*hi - *lo, 1e-6);
    if (d > worst.relative) worst = {d, name};
  }
  return worst;
}

std::string source_path(const std::string& relative) {
  return std::string(AIDRIVE_SOURCE_DIR) + "/" + relative;
}

std::string source_text(const std::string& relative) {
  std::ifstream in(source_path(relative));
  if (!in) throw std::runtime_error("source_text: cannot read " + source_path(relative));
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

double mean_over(const RunResult& r, const std::string& column, double t0, double t1) {
  const auto& t = r.log.t();
  const auto& c = r.log.column(column);
  double s = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t0 && t[k] < t1) s += c[k], ++n;
  if (n == 0)
    throw std::runtime_error(fmt::format("mean_over: no row of '{}' in [{}, {})", column, t0, t1));
  return s / n;
}

double value_at(const RunResult& r, const std::string& column, double t) {
  const auto& ts = r.log.t();
  for (std::size_t k = 0; k < ts.size(); ++k)
    if (ts[k] >= t) return r.log.column(column)[k];
  throw std::runtime_error(fmt::format("value_at: no row of '{}' at t >= {}", column, t));
}

}  // namespace aidrive::test
