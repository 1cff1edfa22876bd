#include "engine/loader.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <mutex>
#include <map>
#include <set>

#include "engine/errors.hpp"
#include "engine/signal_ref.hpp"
#include "engine/solvers/solver.hpp"
#include "engine/suggest.hpp"

namespace aidrive {

namespace fs = std::filesystem;

Override parse_override(const std::string& text) {
  auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set '{}': expected key=value (e.g. gain.k=2)", text));
  Override o{text.substr(0, eq), text.substr(eq + 1)};
  auto dot = o.key.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == o.key.size() ||
      o.key.find('.', dot + 1) != std::string::npos)
    throw InputError(fmt::format(
        "--set '{}': key must be block.param, time.name, log.name or params.name", text));
  if (o.value.empty()) throw InputError(fmt::format("--set '{}': empty value", text));
  return o;
}

InputError yaml_syntax_error(const std::string& text, const std::string& file,
                             const std::string& msg, int line, int column) {
  // YAML forbids tabs in indentation; yaml-cpp then reports something else
  // ("illegal map value"), so name the first tab that can be the cause.
  std::size_t start = 0;
  for (int l = 0; start <= text.size() && l <= line; ++l) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string row = text.substr(start, end - start);
    const std::size_t indent_end = row.find_first_not_of(" \t");
    const std::size_t tab = row.find('\t');
    if (tab != std::string::npos && (tab < indent_end || l == line))
      return InputError(
          fmt::format("YAML syntax error: a tab at {}:{}; YAML allows only spaces for "
                      "indentation (yaml-cpp: {})",
                      l + 1, tab + 1, msg),
          fmt::format("{}:{}:{}", file, l + 1, tab + 1));
    start = end + 1;
  }
  return InputError("YAML syntax error: " + msg,
                    fmt::format("{}:{}:{}", file, line + 1, column + 1));
}

namespace {

// Emits `n` so that loading the text again gives the same values: scalars keep
// their text (numbers round-trip exactly), quoted strings stay quoted.
void emit_node(YAML::Emitter& e, const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      e << (n.Style() == YAML::EmitterStyle::Flow && n.size() <= 8 ? YAML::Flow : YAML::Block)
        << YAML::BeginMap;
      for (const auto& kv : n) {
        e << YAML::Key;
        emit_node(e, kv.first);
        e << YAML::Value;
        emit_node(e, kv.second);
      }
      e << YAML::EndMap;
      break;
    case YAML::NodeType::Sequence:
      e << (n.Style() == YAML::EmitterStyle::Flow ? YAML::Flow : YAML::Block) << YAML::BeginSeq;
      for (const auto& item : n) emit_node(e, item);
      e << YAML::EndSeq;
      break;
    case YAML::NodeType::Scalar:
      if (n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str")
        e << YAML::DoubleQuoted << n.Scalar();
      else
        e << n.Scalar();
      break;
    default:
      e << YAML::Null;
  }
}

// The resolved diagram: every section of `root` but `record`, `diagram:` first.
std::string resolved_text(const YAML::Node& root, const std::string& name) {
  YAML::Emitter e;
  e << YAML::Block << YAML::BeginMap << YAML::Key << "diagram" << YAML::Value << name;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key == "diagram" || key == "record") continue;
    e << YAML::Key << key << YAML::Value;
    emit_node(e, kv.second);
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

const std::vector<std::string> time_keys = {"duration", "solver",   "step",  "rtol",
                                            "atol",     "max_step", "clock", "bound",
                                            "trigger_lead", "jacobian"};
const std::vector<std::string> log_keys = {"rate", "signals"};
const std::vector<std::string> top_keys = {"diagram", "description", "params", "time",
                                           "blocks",  "wires",       "log",    "plot",
                                           "record",  "plugins"};

std::string known_list(const std::vector<std::string>& names) {
  return names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "));
}

// Where an included file is looked for: relative to the including file, then
// in the diagrams/ folder of the source tree aidrive was built from.
std::vector<fs::path> include_candidates(const std::string& rel, const std::string& file) {
  if (fs::path(rel).is_absolute()) return {fs::path(rel)};
  std::vector<fs::path> out = {fs::path(file).parent_path() / rel};
#ifdef AIDRIVE_DIAGRAMS_DIR
  out.push_back(fs::path(AIDRIVE_DIAGRAMS_DIR) / rel);
#endif
  return out;
}

// A deprecated spelling still accepted: one note on stderr per process (a
// study loads the same diagram many times).
void deprecated_once(const std::string& note) {
  static std::once_flag said;
  std::call_once(said, [&] { std::cerr << "aidrive: warning: " << note << "\n"; });
}

struct Loader {
  const Registry& registry;
  std::string path;  // the main file, for messages
  YAML::Node params;
  std::map<std::string, std::string> override_where;    // "blk.param", "time.x" -> "--set ..."
  std::map<std::string, std::set<std::string>> erased;  // block -> params deleted by --set
  std::map<std::string, double> bounds;                 // block -> its `bound:`

  std::string where(const YAML::Node& n, const std::string& file) const {
    const YAML::Mark m = n.Mark();
    if (m.is_null()) return file;
    return fmt::format("{}:{}:{}", file, m.line + 1, m.column + 1);
  }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& file,
                         const std::string& msg) const {
    throw InputError(msg, where(n, file));
  }

  // Runs `read` (which interprets the entry `key`, e.g. "time.step"); an error
  // in an entry that a --set wrote names that --set argument, not the file.
  template <class F>
  void reading(const std::string& key, F&& read) const {
    try {
      read();
    } catch (const InputError& e) {
      auto it = override_where.find(key);
      if (it == override_where.end()) throw;
      throw InputError(e.message(), it->second);
    }
  }

  // The numbers of the params: section (what expressions may name); entries
  // that are not numbers are left out, and errors in them are reported where used.
  std::map<std::string, double> numeric_params() const {
    std::map<std::string, double> out;
    if (!params || !params.IsMap()) return out;
    for (const auto& kv : params) {
      try {
        Value v = value(kv.second, path);
        if (const double* d = std::get_if<double>(&v.data)) out[kv.first.as<std::string>()] = *d;
      } catch (const InputError&) {
      }
    }
    return out;
  }

  static bool looks_non_finite(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (!s.empty() && (s[0] == '+' || s[0] == '-')) s = s.substr(1);
    return s == ".nan" || s == "nan" || s == ".inf" || s == "inf" || s == "infinity";
  }

  // A scalar's value: $reference, boolean, number or string.
  Value scalar(const YAML::Node& n, const std::string& loc, int depth) const {
    const std::string& s = n.Scalar();
    if (s.size() > 2 && s[0] == '-' && s[1] == '$' && n.Tag() != "!") {
      // "-$name": the negated parameter.
      YAML::Node ref(s.substr(1));
      Value v = scalar(ref, loc, depth);
      if (auto* d = std::get_if<double>(&v.data))
        *d = -*d;
      else if (auto* vec = std::get_if<Eigen::VectorXd>(&v.data))
        *vec = -*vec;
      else if (auto* m = std::get_if<Eigen::MatrixXd>(&v.data))
        *m = -*m;
      else
        throw InputError(fmt::format("'{}': only numbers can be negated", s), loc);
      return v;
    }
    if (!s.empty() && s[0] == '$' && n.Tag() != "!") {
      std::string name = s.substr(1);
      if (!params || !params.IsMap() || !params[name]) {
        std::vector<std::string> known;
        if (params && params.IsMap())
          for (const auto& kv : params) known.push_back("$" + kv.first.as<std::string>());
        throw InputError(fmt::format("undefined parameter reference '{}'{}; defined: {}", s,
                                     did_you_mean(s, known),
                                     known.empty() ? "none (add a params: section)"
                                                   : fmt::format("{}", fmt::join(known, ", "))),
                         loc);
      }
      if (depth > 16) throw InputError(fmt::format("parameter reference '{}' is circular", s), loc);
      Value v = value(params[name], path, depth + 1);
      v.where = loc;
      return v;
    }
    if (n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str") return Value::string(s, loc);
    if (s == "true" || s == "True" || s == "TRUE") return Value::boolean(true, loc);
    if (s == "false" || s == "False" || s == "FALSE") return Value::boolean(false, loc);
    if (looks_non_finite(s))
      throw InputError(fmt::format("non-finite number '{}' is not allowed", s), loc);
    if (!s.empty()) {
      char* end = nullptr;
      double d = std::strtod(s.c_str(), &end);
      if (end && *end == '\0') {
        if (!std::isfinite(d)) throw InputError(fmt::format("number '{}' is out of range", s), loc);
        return Value::number(d, loc);
      }
    }
    return Value::string(s, loc);
  }

  double element(const YAML::Node& n, const std::string& file, int depth) const {
    std::string loc = where(n, file);
    if (!n.IsScalar()) throw InputError("expected a number in this list", loc);
    Value v = scalar(n, loc, depth);
    if (const double* d = std::get_if<double>(&v.data)) return *d;
    throw InputError(fmt::format("expected a number in this list, got {}", v.kind()), loc);
  }

  // Where a string scalar's text starts (after its opening quote), or "" when
  // unknown (a multi-line string).
  std::string content_where(const YAML::Node& n, const std::string& file) const {
    const YAML::Mark m = n.Mark();
    if (m.is_null() || n.Scalar().find('\n') != std::string::npos) return {};
    const int quote = n.Tag() == "!" ? 1 : 0;
    return fmt::format("{}:{}:{}", file, m.line + 1, m.column + 1 + quote);
  }

  // A list whose first element is a string: a list of strings (e.g. expressions);
  // a number in it is taken as its text.
  Value string_list(const YAML::Node& n, const std::string& file, int depth) const {
    std::vector<std::string> items, item_where;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string loc = where(n[i], file);
      if (!n[i].IsScalar()) throw InputError("expected a string in this list", loc);
      Value v = scalar(n[i], loc, depth);
      if (const auto* s = std::get_if<std::string>(&v.data)) {
        items.push_back(*s);
        item_where.push_back(n[i].Scalar() == *s ? content_where(n[i], file) : std::string());
      } else if (std::holds_alternative<double>(v.data)) {
        items.push_back(n[i].Scalar());
        item_where.push_back(content_where(n[i], file));
      } else {
        throw InputError(fmt::format("expected a string in this list, got {}", v.kind()), loc);
      }
    }
    Value out = Value::strings(std::move(items), where(n, file));
    out.item_where = std::move(item_where);
    return out;
  }

  bool starts_with_string(const YAML::Node& n, const std::string& file, int depth) const {
    if (n.size() == 0 || !n[0].IsScalar()) return false;
    try {
      return std::holds_alternative<std::string>(scalar(n[0], where(n[0], file), depth).data);
    } catch (const InputError&) {
      return false;  // reported as a bad number by the vector reader
    }
  }

  Value value(const YAML::Node& n, const std::string& file, int depth = 0) const {
    std::string loc = where(n, file);
    if (n.IsNull()) throw InputError("expected a value, got nothing", loc);
    if (n.IsScalar()) {
      Value v = scalar(n, loc, depth);
      if (const auto* s = std::get_if<std::string>(&v.data); s && n.Scalar() == *s)
        v.item_where = {content_where(n, file)};
      return v;
    }
    if (n.IsMap())
      throw InputError("expected a number, string, boolean or list, got a mapping", loc);
    if (starts_with_string(n, file, depth)) return string_list(n, file, depth);
    // A sequence: of numbers (a vector) or of sequences (a matrix, list of rows).
    if (n.size() > 0 && n[0].IsSequence()) {
      const std::size_t rows = n.size(), cols = n[0].size();
      Eigen::MatrixXd m(rows, cols);
      for (std::size_t i = 0; i < rows; ++i) {
        if (!n[i].IsSequence() || n[i].size() != cols)
          throw InputError(fmt::format("matrix row {} must be a list of {} numbers", i, cols),
                           where(n[i], file));
        for (std::size_t j = 0; j < cols; ++j) m(i, j) = element(n[i][j], file, depth);
      }
      return Value::matrix(m, loc);
    }
    Eigen::VectorXd v(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) v[i] = element(n[i], file, depth);
    return Value::vector(v, loc);
  }

  std::string string_of(const YAML::Node& n, const std::string& file,
                        const std::string& what) const {
    if (!n.IsScalar()) fail(n, file, fmt::format("{} must be a string", what));
    return n.Scalar();
  }

  double number_of(const YAML::Node& n, const std::string& file, const std::string& what) const {
    Value v = value(n, file);
    if (const double* d = std::get_if<double>(&v.data)) return *d;
    fail(n, file, fmt::format("{} must be a number, got {}", what, v.kind()));
  }

  double positive(const YAML::Node& n, const std::string& file, const std::string& what) const {
    double d = number_of(n, file, what);
    if (!(d > 0)) fail(n, file, fmt::format("{} must be positive, got {}", what, d));
    return d;
  }

  SimOptions time_section(const YAML::Node& t, const std::string& file) const {
    SimOptions o;
    if (!t) return o;
    if (!t.IsMap()) fail(t, file, "time must be a mapping (duration, solver, step, rtol, atol)");
    for (const auto& kv : t) {
      std::string key = kv.first.as<std::string>();
      reading("time." + key, [&] { time_entry(o, key, kv.first, kv.second, file); });
    }
    return o;
  }

  void time_entry(SimOptions& o, const std::string& key, const YAML::Node& k, const YAML::Node& v,
                  const std::string& file) const {
    {
      if (key == "duration")
        o.duration = positive(v, file, "time.duration");
      else if (key == "step")
        o.step = positive(v, file, "time.step");
      else if (key == "rtol")
        o.rtol = positive(v, file, "time.rtol");
      else if (key == "atol")
        o.atol = positive(v, file, "time.atol");
      else if (key == "max_step")
        o.max_step = positive(v, file, "time.max_step");
      else if (key == "bound")
        o.bound = positive(v, file, "time.bound");
      else if (key == "trigger_lead")
        o.trigger_lead = positive(v, file, "time.trigger_lead");
      else if (key == "solver") {
        try {
          std::string note;
          o.solver = find_solver(string_of(v, file, "time.solver"), &note).name;
          o.solver_why = "time.solver";
          if (!note.empty()) {
            auto set = override_where.find("time.solver");  // "--set time.solver=ros2"
            deprecated_once((set != override_where.end() ? set->second : where(v, file)) +
                            ": time.solver: " + note);
          }
        } catch (const InputError& e) {
          fail(v, file, e.what());
        }
      } else if (key == "jacobian") {
        std::string j = string_of(v, file, "time.jacobian");
        if (j != "blocks" && j != "difference")
          fail(v, file, "time.jacobian must be 'blocks' or 'difference'");
        o.difference_jacobian = j == "difference";
      } else if (key == "clock") {
        std::string c = string_of(v, file, "time.clock");
        if (c != "simulated" && c != "wall")
          fail(v, file, "time.clock must be 'simulated' or 'wall'");
        o.wall_clock = c == "wall";
      } else {
        fail(k, file,
             fmt::format("unknown key 'time.{}'{}; expected {}", key, did_you_mean(key, time_keys),
                         known_list(time_keys)));
      }
    }
  }

  // Merges the parameters of `include:` files under the block's own entries.
  void merge_include(YAML::Node& block, const std::string& file,
                     std::map<std::string, std::string>& param_file, int depth) const {
    YAML::Node inc = block["include"];
    if (!inc) return;
    if (depth > 8) fail(inc, file, "include nesting is too deep");
    std::string rel = string_of(inc, file, "include");
    const std::vector<fs::path> candidates = include_candidates(rel, file);
    std::error_code ec;
    fs::path p;
    for (const auto& c : candidates)
      if (p.empty() && fs::exists(c, ec)) p = c;
    if (p.empty()) {
      std::vector<std::string> tried;
      for (const auto& c : candidates) tried.push_back("'" + c.string() + "'");
      fail(inc, file,
           fmt::format("included file '{}' not found; looked for {}", rel,
                       fmt::join(tried, " and ")));
    }
    if (!fs::is_regular_file(p, ec))
      fail(inc, file, fmt::format("included file '{}' is not a regular file", p.string()));
    YAML::Node included;
    try {
      included = YAML::LoadFile(p.string());
    } catch (const YAML::BadFile&) {
      fail(inc, file, fmt::format("cannot open included file '{}'", p.string()));
    } catch (const YAML::ParserException& e) {
      std::ifstream in(p);
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      throw yaml_syntax_error(text, p.string(), e.msg, e.mark.line, e.mark.column);
    } catch (const std::exception& e) {  // e.g. a read error of the stream
      fail(inc, file, fmt::format("cannot read included file '{}': {}", p.string(), e.what()));
    }
    if (!included.IsMap())
      fail(inc, file,
           fmt::format("included file '{}' must be a mapping of parameters", p.string()));
    block.remove("include");
    merge_include(included, p.string(), param_file, depth + 1);
    for (const auto& kv : included) {
      std::string key = kv.first.as<std::string>();
      if (!block[key]) {
        block[key] = kv.second;
        param_file[key] = param_file.count(key) ? param_file[key] : p.string();
      }
    }
  }

  // A --set of time.x, log.x or params.x must name something that exists:
  // a time or log key, or a parameter the diagram's params: section defines.
  static void check_override_target(const YAML::Node& root, const std::string& head,
                                    const std::string& name, const std::string& arg) {
    std::vector<std::string> known = head == "time"  ? time_keys
                                     : head == "log" ? log_keys
                                                     : std::vector<std::string>{};
    if (head == "params") {
      const YAML::Node params = root["params"];
      if (params && params.IsMap())
        for (const auto& kv : params) known.push_back(kv.first.as<std::string>());
    }
    if (std::find(known.begin(), known.end(), name) != known.end()) return;
    if (head == "params")
      throw InputError(fmt::format("{}: the diagram defines no parameter '{}'{}; its params: {}",
                                   arg, name, did_you_mean(name, known),
                                   known.empty() ? "none" : known_list(known)));
    throw InputError(fmt::format("{}: unknown key '{}.{}'{}; expected {}", arg, head, name,
                                 did_you_mean(name, known), known_list(known)));
  }

  LoadedDiagram load(YAML::Node root, const std::vector<Override>& overrides) {
    if (!root || root.IsNull()) throw InputError("the diagram file is empty", path);
    if (!root.IsMap())
      throw InputError(
          "a diagram file must be a mapping (diagram, params, time, blocks, wires, log)",
          where(root, path));
    // `record:` is what `aidrive run` writes into run.yaml; loading ignores it.
    // `plugins` is read before loading, by diagram_plugins() (engine/plugins.hpp).
    for (const auto& kv : root) {
      std::string key = kv.first.as<std::string>();
      if (std::find(top_keys.begin(), top_keys.end(), key) == top_keys.end())
        fail(kv.first, path,
             fmt::format("unknown section '{}'{}; expected one of {}", key,
                         did_you_mean(key, top_keys), known_list(top_keys)));
    }
    YAML::Node blocks = root["blocks"];
    if (!blocks || !blocks.IsMap() || blocks.size() == 0)
      fail(blocks ? blocks : root, path,
           "'blocks' must be a non-empty mapping of block name to {type: ...}");

    // Overrides edit the tree before anything is interpreted.
    for (const auto& o : overrides) {
      auto dot = o.key.find('.');
      std::string head = o.key.substr(0, dot), name = o.key.substr(dot + 1);
      YAML::Node v;
      try {
        v = YAML::Load(o.value);
      } catch (const YAML::Exception& e) {
        throw InputError(fmt::format("--set {}={}: bad value: {}", o.key, o.value, e.msg));
      }
      // A null value (`~` or `null`) deletes the entry, so its default applies.
      const bool erase = v.IsNull();
      const std::string arg = fmt::format("--set {}={}", o.key, o.value);
      if (head == "time" || head == "log" || head == "params") {
        check_override_target(root, head, name, arg);
        override_where[o.key] = arg;
        if (!root[head]) root[head] = YAML::Node(YAML::NodeType::Map);
        if (erase)
          root[head].remove(name);
        else
          root[head][name] = v;
      } else {
        if (!blocks[head]) {
          std::vector<std::string> names;
          for (const auto& kv : blocks) names.push_back(kv.first.as<std::string>());
          throw InputError(fmt::format("{}: there is no block '{}'{}; blocks: {}", arg, head,
                                       did_you_mean(head, names), known_list(names)));
        }
        if (name == "type" && erase)
          throw InputError(fmt::format("--set {}=~: a block's type cannot be deleted", o.key));
        if (erase) {
          blocks[head].remove(name);
          erased[head].insert(name);  // also when an include supplies it, see below
        } else {
          blocks[head][name] = v;
          erased[head].erase(name);
        }
        override_where[o.key] = arg;
      }
    }

    LoadedDiagram out;
    out.path = path;
    params = root["params"];
    if (params && !params.IsMap())
      fail(params, path, "'params' must be a mapping of name to value");
    const std::map<std::string, double> constants = numeric_params();
    if (YAML::Node n = root["diagram"])
      out.name = string_of(n, path, "diagram");
    else
      out.name = path == "<string>" ? "diagram" : fs::path(path).stem().string();
    for (char c : out.name)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
        fail(root["diagram"], path,
             fmt::format("diagram name '{}' may use only letters, digits, '-', '_' and '.'",
                         out.name));
    out.time = time_section(root["time"], path);

    DiagramBuilder builder;
    for (auto kv : blocks) {
      std::string name = kv.first.as<std::string>();
      YAML::Node b = kv.second;
      std::string bwhere = where(kv.first, path);
      if (!b.IsMap())
        fail(b, path, fmt::format("block '{}' must be a mapping with a 'type'", name));
      std::map<std::string, std::string> param_file;
      merge_include(b, path, param_file, 0);
      for (const auto& key : erased[name]) b.remove(key);
      if (!b["type"]) fail(kv.first, path, fmt::format("block '{}' has no 'type'", name));
      std::string type = string_of(b["type"], path, "type");
      const Registry::Entry* entry = registry.find(type);
      if (!entry)
        throw InputError(
            fmt::format("block '{}': unknown block type '{}'{}; known types: {}", name, type,
                        did_you_mean(type, registry.types()), fmt::join(registry.types(), ", ")),
            where(b["type"], path));
      Params p(name, type, bwhere);
      p.set_constants(constants);
      for (const auto& pkv : b) {
        std::string key = pkv.first.as<std::string>();
        if (key == "type") continue;
        std::string file = param_file.count(key) ? param_file[key] : path;
        bool known = false;
        for (const auto& pd : entry->doc.params) known = known || pd.name == key;
        std::string loc = override_where.count(name + "." + key)
                              ? override_where[name + "." + key]
                              : where(pkv.first.Mark().is_null() ? pkv.second : pkv.first, file);
        if (key == "bound" && !known) {  // the engine's divergence bound, for any block
          reading(name + "." + key, [&] { bounds[name] = positive(pkv.second, file, "bound"); });
          continue;
        }
        if (!known) {
          std::vector<std::string> names;
          for (const auto& pd : entry->doc.params) names.push_back(pd.name);
          throw InputError(fmt::format("block '{}' ({}): unknown parameter '{}'{}; known: {}", name,
                                       type, key, did_you_mean(key, names), known_list(names)),
                           loc);
        }
        Value v = [&] {
          try {
            return value(pkv.second, file);
          } catch (const InputError& e) {
            if (override_where.count(name + "." + key))
              throw InputError(fmt::format("block '{}' parameter '{}': {}", name, key, e.what()),
                               loc);
            throw;
          }
        }();
        if (override_where.count(name + "." + key)) {
          v.where = loc;
          v.item_where.clear();  // positions in the --set text, not in the file
        }
        if (key.find("seed") != std::string::npos)
          if (const double* d = std::get_if<double>(&v.data))
            out.seeds.emplace_back(name + "." + key, fmt::format("{}", *d));
        p.set(key, std::move(v));
      }
      const YAML::Node& given = b;
      for (const auto& pd : entry->doc.params)
        if (pd.name.find("noise") != std::string::npos)
          out.noise_params.push_back(name + "." + pd.name);
      for (const auto& pd : entry->doc.params)  // seeds left to the block's default
        if (pd.name.find("seed") != std::string::npos && !given[pd.name] && !pd.fallback.empty())
          out.seeds.emplace_back(name + "." + pd.name, pd.fallback);
      Built built;
      try {
        built = entry->make(p);
      } catch (const InputError&) {
        throw;
      } catch (const std::exception& e) {
        throw InputError(fmt::format("block '{}' ({}): {}", name, type, e.what()), bwhere);
      }
      builder.add(name, std::move(built), type, bwhere, &entry->doc);
    }

    if (YAML::Node wires = root["wires"]) {
      if (!wires.IsSequence()) fail(wires, path, "'wires' must be a list of 'a.out -> b.in'");
      for (const auto& w : wires) {
        std::string text = string_of(w, path, "a wire");
        auto arrow = text.find("->");
        if (arrow == std::string::npos)
          fail(w, path, fmt::format("wire '{}': expected 'block.port -> block.port'", text));
        auto trim = [](std::string s) {
          s.erase(0, s.find_first_not_of(" \t"));
          s.erase(s.find_last_not_of(" \t") + 1);
          return s;
        };
        std::string from = trim(text.substr(0, arrow)), to = trim(text.substr(arrow + 2));
        builder.connect(from, to, where(w, path));
      }
    }
    out.diagram = builder.build();
    if (out.time.solver_why.empty()) {  // no time.solver: the default rule
      const SolverChoice choice = default_solver(*out.diagram);
      out.time.solver = choice.solver->name;
      out.time.solver_why = choice.why;
    }
    for (auto& slot : out.diagram->slots) {  // a composite's bound covers its inner blocks
      auto it = bounds.find(slot.name.substr(0, slot.name.find('/')));
      if (it != bounds.end()) slot.bound = it->second;
    }

    if (YAML::Node log = root["log"]) {
      if (!log.IsMap()) fail(log, path, "'log' must be a mapping (rate, signals)");
      for (const auto& kv : log) {
        std::string key = kv.first.as<std::string>();
        reading("log." + key, [&] {
          if (key == "rate")
            out.log.rate = positive(kv.second, path, "log.rate");
          else if (key == "signals") {
            if (!kv.second.IsSequence()) fail(kv.second, path, "log.signals must be a list");
            for (const auto& s : kv.second) {
              std::string sig = string_of(s, path, "a log signal");
              if (optional_missing(*out.diagram, sig)) continue;
              check_signal(*out.diagram, sig, where(s, path));
              out.log.signals.push_back(sig);
            }
          } else {
            fail(kv.first, path,
                 fmt::format("unknown key 'log.{}'{}; expected {}", key,
                             did_you_mean(key, log_keys), known_list(log_keys)));
          }
        });
      }
    }

    if (YAML::Node plot = root["plot"]) {
      if (!plot.IsSequence()) fail(plot, path, "'plot' must be a list of panels");
      for (const auto& panel : plot) {
        PlotPanel pp;
        // Constructed, not assigned: assigning a yaml-cpp node overwrites the node it refers to.
        const YAML::Node sigs = panel.IsMap() ? YAML::Node(panel["signals"]) : YAML::Node(panel);
        if (panel.IsMap()) {
          static const std::vector<std::string> panel_keys = {"title", "signals", "x", "range",
                                                              "scale"};
          const YAML::Node keys = panel;
          for (auto kv = keys.begin(); kv != keys.end(); ++kv) {
            const std::string key = kv->first.as<std::string>();
            if (std::find(panel_keys.begin(), panel_keys.end(), key) == panel_keys.end())
              fail(kv->first, path,
                   fmt::format("unknown key '{}' in a plot panel{}; expected {}", key,
                               did_you_mean(key, panel_keys), known_list(panel_keys)));
          }
          if (panel["title"]) pp.title = string_of(panel["title"], path, "plot title");
          if (!sigs) fail(panel, path, "a plot panel needs 'signals'");
          if (YAML::Node x = panel["x"]) {  // an x-y panel, e.g. the robot's path
            pp.x = string_of(x, path, "plot x");
            if (pp.x.find('[') == std::string::npos)
              fail(x, path, fmt::format("plot x '{}' must be one element, block.port[i]", pp.x));
            if (optional_missing(*out.diagram, pp.x)) continue;  // the panel goes with it
            check_signal(*out.diagram, pp.x, where(x, path));
          }
          if (YAML::Node range = panel["range"]) {  // a fixed y range, [lo, hi]
            if (!range.IsSequence() || range.size() != 2)
              fail(range, path, "plot range must be [lo, hi]");
            pp.ymin = number_of(range[0], path, "plot range");
            pp.ymax = number_of(range[1], path, "plot range");
            if (!(pp.ymin < pp.ymax)) fail(range, path, "plot range must have lo < hi");
          }
          if (YAML::Node scale = panel["scale"]) {
            const std::string sc = string_of(scale, path, "plot scale");
            if (sc != "linear" && sc != "log") fail(scale, path, "plot scale must be linear or log");
            pp.log_y = sc == "log";
          }
        }
        if (sigs.IsScalar())
          pp.signals.push_back(sigs.Scalar());
        else if (sigs.IsSequence())
          for (const auto& s : sigs) pp.signals.push_back(string_of(s, path, "a plot signal"));
        else
          fail(sigs, path, "plot signals must be a name or a list of names");
        std::vector<std::string> present;
        for (auto& s : pp.signals) {
          if (optional_missing(*out.diagram, s)) continue;
          check_signal(*out.diagram, s, where(sigs, path));
          present.push_back(s);
        }
        pp.signals = std::move(present);
        if (!pp.signals.empty()) out.plot.push_back(std::move(pp));
      }
    }
    out.resolved = resolved_text(root, out.name);
    return out;
  }

  // "b.port?" is optional: dropped when the diagram has no such output (a
  // simulated plant's `truth` that a hardware block lacks); the '?' is removed.
  static bool optional_missing(const Diagram& d, std::string& sig) {
    if (sig.empty() || sig.back() != '?') return false;
    sig.pop_back();
    return d.find_output(sig.substr(0, sig.find('['))).slot < 0;
  }

  static void check_signal(const Diagram& d, const std::string& sig, const std::string& loc) {
    const auto parsed = parse_signal_ref(sig);
    const std::string ref = sig.substr(0, sig.find('['));
    PortRef r = d.find_output(ref);
    if (r.slot >= 0 && sig.find('[') != std::string::npos) {
      // "block.port[i]": i in range, written as plain digits (as the simulator reads it).
      const int size = d.slots[r.slot].out_sizes[r.port];
      if (!parsed || parsed->index >= size)
        throw InputError(
            fmt::format("log signal '{}': expected '{}[i]' with 0 <= i < {}", sig, ref, size), loc);
    }
    if (r.slot < 0) {
      std::string hint;
      auto dot = ref.find('.');
      int s = dot == std::string::npos ? -1 : d.find_slot(ref.substr(0, dot));
      if (s >= 0) {
        std::vector<std::string> ports;
        for (const auto& p : d.slots[s].block->outputs()) ports.push_back(p.name);
        hint =
            fmt::format("{}; block '{}' has outputs: {}", did_you_mean(ref.substr(dot + 1), ports),
                        ref.substr(0, dot), fmt::join(ports, ", "));
      }
      throw InputError(fmt::format("log signal '{}' does not exist{}", sig, hint), loc);
    }
  }
};

}  // namespace

LoadedDiagram load_diagram_string(const std::string& yaml, const Registry& registry,
                                  const std::vector<Override>& overrides, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw yaml_syntax_error(yaml, path, e.msg, e.mark.line, e.mark.column);
  }
  Loader loader{registry, path, {}, {}, {}, {}};
  try {
    return loader.load(root, overrides);
  } catch (const YAML::Exception& e) {
    throw InputError("malformed diagram: " + e.msg,
                     e.mark.is_null()
                         ? path
                         : fmt::format("{}:{}:{}", path, e.mark.line + 1, e.mark.column + 1));
  }
}

LoadedDiagram load_diagram_file(const std::string& path, const Registry& registry,
                                const std::vector<Override>& overrides) {
  if (!fs::exists(path)) throw InputError(fmt::format("diagram file '{}' does not exist", path));
  if (fs::is_directory(path))
    throw InputError(fmt::format("'{}' is a directory, not a diagram file", path));
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("cannot read diagram file '{}'", path));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return load_diagram_string(text, registry, overrides, path);
}

}  // namespace aidrive
