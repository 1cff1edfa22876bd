#include "analysis/fit_spec.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>

#include "engine/errors.hpp"
#include "engine/suggest.hpp"

namespace aidrive {

namespace fs = std::filesystem;

namespace {

// The reading helpers of one fit file: every error names file:line:col.
struct Reader {
  std::string file;

  std::string at(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    return m.is_null() ? file : fmt::format("{}:{}:{}", file, m.line + 1, m.column + 1);
  }
  std::string text(const YAML::Node& n, const std::string& what) const {
    if (!n || !n.IsScalar()) throw InputError(what + " must be a string", at(n));
    return n.Scalar();
  }
  double number(const YAML::Node& n, const std::string& what) const {
    try {
      if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
      return n.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(what + " must be a number", at(n));
    }
  }
  bool flag(const YAML::Node& n, const std::string& what) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      throw InputError(what + " must be true or false", at(n));
    }
  }
  std::vector<std::string> texts(const YAML::Node& n, const std::string& what) const {
    if (n && n.IsScalar()) return {n.Scalar()};
    if (!n || !n.IsSequence() || n.size() == 0)
      throw InputError(what + " must be a name or a non-empty list of names", at(n));
    std::vector<std::string> out;
    for (const auto& s : n) out.push_back(text(s, what));
    return out;
  }
  // [low, high] with low < high.
  std::pair<double, double> range(const YAML::Node& n, const std::string& what) const {
    if (!n.IsSequence() || n.size() != 2) throw InputError(what + " must be [low, high]", at(n));
    const double lo = number(n[0], what + " low"), hi = number(n[1], what + " high");
    if (!(lo < hi)) throw InputError(what + " must have low < high", at(n));
    return {lo, hi};
  }
  // Every key of the mapping is one of `allowed` (a typo must not pass silently).
  void keys(const YAML::Node& n, const std::string& what,
            const std::vector<std::string>& allowed) const {
    if (!n.IsMap()) throw InputError(what + " must be a mapping", at(n));
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        throw InputError(fmt::format("unknown {} key '{}'{}; expected {}", what, key,
                                     did_you_mean(key, allowed), fmt::join(allowed, ", ")),
                         at(kv.first));
    }
  }
  std::vector<Override> overrides(const YAML::Node& n) const {
    std::vector<Override> out;
    if (!n) return out;
    if (!n.IsSequence()) throw InputError("'set' must be a list of key=value strings", at(n));
    for (const auto& s : n) {
      try {
        out.push_back(parse_override(s.IsScalar() ? s.Scalar() : YAML::Dump(s)));
      } catch (const InputError& e) {
        throw InputError(e.message(), at(s));
      }
    }
    return out;
  }
  // The entry `key` of mapping n, which must be there.
  YAML::Node need(const YAML::Node& n, const std::string& key, const std::string& what) const {
    if (!n[key]) throw InputError(fmt::format("{} needs '{}'", what, key), at(n));
    return n[key];
  }
  // A path written in the fit file: relative to the file's folder.
  std::string path(const YAML::Node& n, const std::string& what) const {
    const fs::path p = text(n, what);
    return p.is_absolute() ? p.string() : (fs::path(file).parent_path() / p).lexically_normal().string();
  }
};

// `delay: 0.05` (fixed) or `delay: {start: 0, bounds: [-0.2, 0.2], fit: true, scale: 0.02}`.
void delay(const Reader& r, const YAML::Node& n, FitRecording& rec) {
  if (n.IsScalar()) {
    rec.delay = r.number(n, "recording delay");
    return;
  }
  r.keys(n, "recording delay", {"start", "bounds", "fit", "scale"});
  if (n["start"]) rec.delay = r.number(n["start"], "delay start");
  rec.fit_delay = n["fit"] ? r.flag(n["fit"], "delay fit") : true;
  if (!rec.fit_delay) return;
  // The bounds fix the compared rows: every one must have a recorded sample at every
  // delay the solver may try.
  if (!n["bounds"])
    throw InputError("a fitted delay needs bounds: [low, high] (s)", r.at(n));
  std::tie(rec.delay_lower, rec.delay_upper) = r.range(n["bounds"], "delay bounds");
  if (n["scale"]) {
    rec.delay_scale = r.number(n["scale"], "delay scale");
    if (!(rec.delay_scale > 0)) throw InputError("delay scale must be positive", r.at(n["scale"]));
  }
  if (rec.delay < rec.delay_lower || rec.delay > rec.delay_upper)
    throw InputError(fmt::format("delay start {} is outside its bounds [{}, {}]", rec.delay,
                                 rec.delay_lower, rec.delay_upper),
                     r.at(n["start"] ? n["start"] : n));
}

FitRecording recording(const Reader& r, const YAML::Node& n) {
  r.keys(n, "recording",
         {"name", "file", "time", "offset", "delay", "duration", "validation", "set"});
  FitRecording rec;
  rec.where = r.at(n);
  rec.file = r.path(r.need(n, "file", "a recording"), "recording file");
  if (!fs::is_regular_file(rec.file))
    throw InputError(fmt::format("recording file '{}' does not exist", rec.file), r.at(n["file"]));
  rec.name = n["name"] ? r.text(n["name"], "recording name") : fs::path(rec.file).stem().string();
  if (n["time"]) rec.time = r.text(n["time"], "recording time column");
  if (n["offset"]) {
    // A shift of inputs and recorded signals together only moves the start of a
    // time-invariant diagram: the data cannot see it. What they see is the delay.
    if (n["offset"].IsMap())
      throw InputError("recording offset must be a number (s): it shifts inputs and compared "
                       "columns together, which the data cannot see; to estimate the compared "
                       "columns' lag behind the inputs, use delay: {start, bounds, fit: true}",
                       r.at(n["offset"]));
    rec.offset = r.number(n["offset"], "recording offset");
  }
  if (n["delay"]) delay(r, n["delay"], rec);
  if (n["duration"]) {
    rec.duration = r.number(n["duration"], "recording duration");
    if (!(rec.duration > 0)) throw InputError("recording duration must be positive", r.at(n["duration"]));
  }
  if (n["validation"]) rec.validation = r.flag(n["validation"], "recording validation");
  if (rec.validation && rec.fit_delay)
    throw InputError("a held-out recording (validation: true) is not fitted: give its delay as "
                     "a number (e.g. the one fitted on the others)",
                     r.at(n["delay"]));
  rec.overrides = r.overrides(n["set"]);
  return rec;
}

FitInput input(const Reader& r, const YAML::Node& n) {
  r.keys(n, "input", {"block", "columns", "hold"});
  FitInput in;
  in.where = r.at(n);
  in.block = r.text(r.need(n, "block", "an input"), "input block");
  in.columns = r.texts(r.need(n, "columns", "an input"), "input columns");
  if (n["hold"]) in.hold = r.flag(n["hold"], "input hold");
  return in;
}

FitSignal compared(const Reader& r, const YAML::Node& n) {
  r.keys(n, "compare entry", {"signal", "column", "weight", "window"});
  FitSignal s;
  s.where = r.at(n);
  s.signal = r.text(r.need(n, "signal", "a compare entry"), "compared signal");
  s.column = r.text(r.need(n, "column", "a compare entry"), "compared column");
  if (n["weight"]) {
    s.weight = r.number(n["weight"], "weight");
    if (!(s.weight > 0) || !std::isfinite(s.weight))
      throw InputError("weight must be a positive number", r.at(n["weight"]));
  }
  if (n["window"]) std::tie(s.from, s.to) = r.range(n["window"], "window");
  return s;
}

FitParameter parameter(const Reader& r, const YAML::Node& n) {
  r.keys(n, "parameter", {"name", "start", "bounds", "scale"});
  FitParameter p;
  p.where = r.at(n);
  p.name = r.text(r.need(n, "name", "a parameter"), "parameter name");
  if (p.name.find('.') == std::string::npos)
    throw InputError(fmt::format("parameter '{}': expected block.param, block.param[i] or "
                                 "params.name",
                                 p.name),
                     r.at(n["name"]));
  if (n["start"]) p.start = r.number(n["start"], "parameter start");
  if (n["bounds"]) std::tie(p.lower, p.upper) = r.range(n["bounds"], "parameter bounds");
  if (n["scale"]) {
    p.scale = r.number(n["scale"], "parameter scale");
    if (!(p.scale > 0)) throw InputError("parameter scale must be positive", r.at(n["scale"]));
  }
  if (!std::isnan(p.start) && (p.start < p.lower || p.start > p.upper))
    throw InputError(fmt::format("parameter '{}': start {} is outside its bounds [{}, {}]",
                                 p.name, p.start, p.lower, p.upper),
                     r.at(n["start"]));
  return p;
}

void options(const Reader& r, const YAML::Node& n, FitSpec& s) {
  r.keys(n, "options", {"max_iterations", "step", "difference", "noise"});
  if (n["max_iterations"]) {
    const double it = r.number(n["max_iterations"], "max_iterations");
    if (!(it >= 1) || it != std::floor(it))
      throw InputError("max_iterations must be a positive integer", r.at(n["max_iterations"]));
    s.max_iterations = static_cast<int>(it);
  }
  if (n["step"]) {
    s.step = r.number(n["step"], "step");
    if (!(s.step > 0 && s.step < 1)) throw InputError("step must be in (0, 1)", r.at(n["step"]));
  }
  if (n["difference"]) {
    const std::string d = r.text(n["difference"], "difference");
    if (d != "forward" && d != "central")
      throw InputError("difference must be forward or central", r.at(n["difference"]));
    s.central = d == "central";
  }
  if (n["noise"]) {
    const std::string d = r.text(n["noise"], "noise");
    if (d != "off" && d != "keep") throw InputError("noise must be off or keep", r.at(n["noise"]));
    s.keep_noise = d == "keep";
  }
}

template <class T, class F>
std::vector<T> list(const Reader& r, const YAML::Node& root, const std::string& key, F item) {
  const YAML::Node n = root[key];
  if (!n || !n.IsSequence() || n.size() == 0)
    throw InputError(fmt::format("'{}' must be a non-empty list", key), r.at(n ? n : root));
  std::vector<T> out;
  for (const auto& e : n) out.push_back(item(r, e));
  return out;
}

void check_unique(const FitSpec& s) {
  std::set<std::string> seen;
  for (const auto& rec : s.recordings)
    if (!seen.insert(rec.name).second)
      throw InputError(fmt::format("duplicate recording name '{}'", rec.name), rec.where);
  seen.clear();
  for (const auto& p : s.parameters)
    if (!seen.insert(p.name).second)
      throw InputError(fmt::format("parameter '{}' is listed twice", p.name), p.where);
  for (const auto& rec : s.recordings)  // a fitted delay is the parameter "<recording>.delay"
    if (rec.fit_delay && seen.count(rec.name + ".delay"))
      throw InputError(fmt::format("parameter '{}.delay' clashes with recording '{}''s fitted "
                                   "delay",
                                   rec.name, rec.name),
                       rec.where);
  if (std::none_of(s.recordings.begin(), s.recordings.end(),
                   [](const FitRecording& r) { return !r.validation; }))
    throw InputError("every recording is held out (validation: true): nothing to fit", s.path);
}

}  // namespace

FitSpec load_fit(const std::string& path) {
  std::ifstream in(path);
  if (!in || fs::is_directory(path))
    throw InputError(fmt::format("fit file '{}' does not exist", path));
  const std::string source((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  YAML::Node root;
  try {
    root = YAML::Load(source);
  } catch (const YAML::ParserException& e) {
    throw yaml_syntax_error(source, path, e.msg, e.mark.line, e.mark.column);
  }
  const Reader r{path};
  if (!root.IsMap()) throw InputError("a fit file must be a mapping", path);
  r.keys(root, "fit",
         {"fit", "diagram", "out", "set", "rate", "recordings", "inputs", "compare", "parameters",
          "options"});
  FitSpec s;
  s.path = path;
  s.name = root["fit"] ? r.text(root["fit"], "fit") : fs::path(path).stem().string();
  s.diagram = r.path(r.need(root, "diagram", "a fit file"), "diagram");
  s.out = root["out"] ? r.text(root["out"], "out") : "runs/" + s.name;
  s.overrides = r.overrides(root["set"]);
  if (root["rate"]) {
    s.rate = r.number(root["rate"], "rate");
    if (!(s.rate > 0)) throw InputError("rate must be positive (Hz)", r.at(root["rate"]));
  }
  s.recordings = list<FitRecording>(r, root, "recordings", recording);
  if (root["inputs"]) s.inputs = list<FitInput>(r, root, "inputs", input);
  s.compare = list<FitSignal>(r, root, "compare", compared);
  s.parameters = list<FitParameter>(r, root, "parameters", parameter);
  if (root["options"]) options(r, root["options"], s);
  check_unique(s);
  return s;
}

}  // namespace aidrive
