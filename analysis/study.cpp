#include "analysis/study.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include "analysis/metrics.hpp"
#include "analysis/plot.hpp"
#include "analysis/stability.hpp"
#include "analysis/run_record.hpp"
#include "analysis/study_parts.hpp"
#include "analysis/yaml_fields.hpp"
#include "engine/errors.hpp"
#include "engine/suggest.hpp"

namespace aidrive {

namespace fs = std::filesystem;

// The checked readers of study and tune files (analysis/yaml_fields.hpp).
namespace yaml_fields {

std::string at(const YAML::Node& n, const std::string& file) {
  const YAML::Mark m = n.Mark();
  return m.is_null() ? file : fmt::format("{}:{}:{}", file, m.line + 1, m.column + 1);
}

std::string text(const YAML::Node& n, const std::string& file, const std::string& what) {
  if (!n || !n.IsScalar()) throw InputError(what + " must be a string", at(n, file));
  return n.Scalar();
}

double number(const YAML::Node& n, const std::string& file, const std::string& what) {
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(what + " must be a number", at(n, file));
  }
}

std::vector<Override> overrides(const YAML::Node& n, const std::string& file) {
  std::vector<Override> out;
  if (!n) return out;
  if (!n.IsSequence()) throw InputError("'set' must be a list of key=value strings", at(n, file));
  for (const auto& s : n) {
    std::string v = s.IsScalar() ? s.Scalar() : YAML::Dump(s);
    try {
      out.push_back(parse_override(v));
    } catch (const InputError& e) {
      throw InputError(e.message(), at(s, file));
    }
  }
  return out;
}

// Every key of the mapping `n` is one of `allowed`; otherwise exit 2 at the key,
// with the nearest allowed name (a typo such as `sett:` must not pass silently).
void check_keys(const YAML::Node& n, const std::string& file, const std::string& what,
                const std::vector<std::string>& allowed) {
  if (!n.IsMap()) throw InputError(what + " must be a mapping", at(n, file));
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw InputError(fmt::format("unknown {} key '{}'{}; expected {}", what, key,
                                   did_you_mean(key, allowed), fmt::join(allowed, ", ")),
                       at(kv.first, file));
  }
}

bool flag(const YAML::Node& n, const std::string& file, const std::string& what) {
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    throw InputError(what + " must be true or false", at(n, file));
  }
}

// `compare:` panels: {title, signals: [...], range: [lo, hi]} or a bare signal name.
std::vector<ComparePanel> panels(const YAML::Node& n, const std::string& file) {
  if (!n.IsSequence())
    throw InputError("'compare' must be a list of panels {title, signals}", at(n, file));
  std::vector<ComparePanel> out;
  for (const auto& p : n) {
    ComparePanel panel;
    if (p.IsScalar()) {
      panel.signals.push_back(p.Scalar());
    } else {
      if (!p.IsMap() || !p["signals"] || !p["signals"].IsSequence() || p["signals"].size() == 0)
        throw InputError("a compare panel needs a non-empty list 'signals'", at(p, file));
      if (p["title"]) panel.title = text(p["title"], file, "panel title");
      for (const auto& sig : p["signals"]) panel.signals.push_back(text(sig, file, "signal"));
      if (YAML::Node r = p["range"]) {
        if (!r.IsSequence() || r.size() != 2)
          throw InputError("a panel's range must be [low, high]", at(r, file));
        panel.ymin = number(r[0], file, "range low");
        panel.ymax = number(r[1], file, "range high");
        if (!(panel.ymin < panel.ymax))
          throw InputError("a panel's range must have low < high", at(r, file));
      }
      check_keys(p, file, "compare panel", {"title", "signals", "range"});
    }
    out.push_back(std::move(panel));
  }
  return out;
}

}  // namespace yaml_fields

using namespace yaml_fields;

namespace {

const std::set<std::string>& metric_kinds() {
  static const std::set<std::string> k = {"rise_time", "settling_time", "overshoot", "mean",
                                          "mean_error", "rms", "peak", "stable", "growth_rate",
                                          "growth_rate_without_neutral", "iae", "ise", "itae"};
  return k;
}

}  // namespace

bool is_growth_rate(const std::string& kind) {
  return kind == "growth_rate" || kind == "growth_rate_without_neutral";
}

MetricSpec parse_metric(const YAML::Node& m, const std::string& file) {
  MetricSpec spec;
  spec.where = at(m, file);
  check_keys(m, file, "metric",
             {"name", "kind", "signal", "target", "from", "band", "bound", "window", "at"});
  spec.name = text(m["name"], file, "metric name");
  spec.kind = text(m["kind"], file, "metric kind");
  if (!metric_kinds().count(spec.kind))
    throw InputError(fmt::format("unknown metric kind '{}'; expected one of {}", spec.kind,
                                 fmt::join(metric_kinds(), ", ")),
                     at(m["kind"], file));
  if (m["at"]) spec.at = number(m["at"], file, "metric at");
  if (is_growth_rate(spec.kind)) return spec;  // no signal: the whole diagram, linearised
  if (spec.kind != "stable" || m["signal"]) {  // stable: optional, default every column
    const YAML::Node sig = m["signal"];
    if (sig && sig.IsSequence() && sig.size() > 0) {
      spec.signal = text(sig[0], file, "metric signal");
      for (std::size_t k = 1; k < sig.size(); ++k)
        spec.alternatives.push_back(text(sig[k], file, "metric signal"));
    } else {
      spec.signal = text(sig, file, "metric signal (a signal or a list of alternatives)");
    }
  }
  if (m["target"]) spec.target = text(m["target"], file, "metric target");
  if (m["from"]) spec.from = number(m["from"], file, "metric from");
  if (m["band"]) spec.band = number(m["band"], file, "metric band");
  if (m["bound"]) spec.bound = number(m["bound"], file, "metric bound");
  if (YAML::Node w = m["window"]) {
    if (!w.IsSequence() || w.size() != 2)
      throw InputError("window must be [from, to]", at(w, file));
    spec.window_from = number(w[0], file, "window start");
    spec.window_to = number(w[1], file, "window end");
  }
  return spec;
}

Study load_study(const std::string& path) {
  YAML::Node root;
  std::ifstream in(path);
  if (!in || fs::is_directory(path))
    throw InputError(fmt::format("study file '{}' does not exist", path));
  const std::string source((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    root = YAML::Load(source);
  } catch (const YAML::ParserException& e) {
    throw yaml_syntax_error(source, path, e.msg, e.mark.line, e.mark.column);
  }
  if (!root.IsMap()) throw InputError("a study file must be a mapping", path);
  Study s;
  s.path = path;
  s.name = root["study"] ? text(root["study"], path, "study") : fs::path(path).stem().string();
  s.title = root["title"] ? text(root["title"], path, "title") : s.name;
  s.figures_dir =
      root["figures"] ? text(root["figures"], path, "figures") : "runs/" + s.name + "/figures";
  s.report =
      root["report"] ? text(root["report"], path, "report") : "runs/" + s.name + "/RESULTS.md";
  s.csv = root["csv"] ? text(root["csv"], path, "csv")
                      : fs::path(s.report).replace_extension(".csv").string();
  s.logs_dir = root["logs"] ? text(root["logs"], path, "logs") : "runs/" + s.name;
  if (root["intro"]) s.intro = text(root["intro"], path, "intro");
  check_keys(root, path, "study",
             {"study", "title", "figures", "report", "csv", "logs", "intro", "defaults", "runs",
              "metrics", "compare", "run_figures"});
  bool run_figures = true;
  if (YAML::Node f = root["run_figures"]) run_figures = flag(f, path, "run_figures");
  if (YAML::Node c = root["compare"]) s.compare = panels(c, path);
  std::vector<Override> defaults;
  std::string default_diagram;
  if (YAML::Node d = root["defaults"]) {
    check_keys(d, path, "defaults", {"diagram", "set"});
    defaults = overrides(d["set"], path);
    if (d["diagram"]) default_diagram = text(d["diagram"], path, "defaults.diagram");
  }
  YAML::Node runs = root["runs"];
  if (!runs || !runs.IsSequence() || runs.size() == 0)
    throw InputError("'runs' must be a non-empty list", at(runs ? runs : root, path));
  std::set<std::string> names;
  for (const auto& r : runs) {
    RunSpec spec;
    spec.where = at(r, path);
    check_keys(r, path, "run", {"name", "diagram", "group", "figure", "set", "skip_metrics"});
    spec.name = text(r["name"], path, "run name");
    if (!names.insert(spec.name).second)
      throw InputError(fmt::format("duplicate run name '{}'", spec.name), spec.where);
    spec.diagram = r["diagram"] ? text(r["diagram"], path, "run diagram") : default_diagram;
    if (spec.diagram.empty())
      throw InputError(fmt::format("run '{}' has no diagram", spec.name), spec.where);
    spec.group = r["group"] ? text(r["group"], path, "run group") : "";
    spec.figure = r["figure"] ? flag(r["figure"], path, "run figure") : run_figures;
    spec.overrides = defaults;
    for (auto& o : overrides(r["set"], path)) spec.overrides.push_back(o);
    if (YAML::Node k = r["skip_metrics"]) {
      if (!k.IsSequence())
        throw InputError("'skip_metrics' must be a list of metric names", at(k, path));
      for (const auto& n : k) spec.skip_metrics.push_back(text(n, path, "skip_metrics"));
    }
    s.runs.push_back(std::move(spec));
  }
  if (YAML::Node ms = root["metrics"]) {
    if (!ms.IsSequence()) throw InputError("'metrics' must be a list", at(ms, path));
    for (const auto& m : ms) s.metrics.push_back(parse_metric(m, path));
  }
  for (const auto& r : s.runs)
    for (const auto& name : r.skip_metrics)
      if (std::none_of(s.metrics.begin(), s.metrics.end(),
                       [&](const MetricSpec& m) { return m.name == name; }))
        throw InputError(fmt::format("run '{}': skip_metrics names '{}', not a metric of the study",
                                     r.name, name),
                         r.where);
  return s;
}

namespace {

// IAE, ISE or ITAE of y - target from `from` to the window's end (default the log's end);
// a signal target is followed sample by sample (e.g. the command), not averaged.
template <class ValueOf>
double integral_criterion(const MetricSpec& m, const MemoryLog& log, const std::vector<double>& y,
                          const ValueOf& value_of) {
  const auto& t = log.t();
  const double t1 = m.window_to >= 0 ? m.window_to : t.back();
  const auto kind = m.kind == "iae"   ? metrics::Integral::iae
                    : m.kind == "ise" ? metrics::Integral::ise
                                      : metrics::Integral::itae;
  std::vector<double> reference;
  try {
    reference = log.column(m.target);
  } catch (const std::out_of_range&) {
    reference.assign(t.size(), value_of(m.target));
  }
  return metrics::integral_error(t, y, reference, m.from, t1, kind);
}

}  // namespace

std::optional<double> compute_metric(const MetricSpec& m, const MemoryLog& log, bool run_ok) {
  const auto& t = log.t();
  if (m.kind == "stable" && m.signal.empty()) {
    if (!run_ok) return 0.0;
    for (const auto& c : log.columns())
      if (!metrics::bounded(log.column(c), m.bound)) return 0.0;
    return 1.0;
  }
  if (m.kind == "stable" && !run_ok) return 0.0;
  if (t.empty()) return std::nullopt;
  const std::vector<double>* y = nullptr;
  for (std::size_t k = 0; !y && k <= m.alternatives.size(); ++k) {
    try {
      y = &log.column(k == 0 ? m.signal : m.alternatives[k - 1]);
    } catch (const std::out_of_range&) {
    }
  }
  if (!y) {
    std::string names = m.signal;
    for (const auto& a : m.alternatives) names += "' or '" + a;
    throw InputError(fmt::format("metric '{}': signal '{}' is not logged (log it in the diagram's "
                                 "log.signals)",
                                 m.name, names),
                     m.where);
  }
  const double t_end = t.back();
  const double w0 = m.window_from >= 0 ? m.window_from : std::max(m.from, t_end - 2.0);
  const double w1 = m.window_to >= 0 ? m.window_to : t_end;
  auto value_of = [&](const std::string& target) -> double {
    if (target == "final") return metrics::mean(t, *y, t_end - 0.5, t_end);
    char* end = nullptr;
    double d = std::strtod(target.c_str(), &end);
    if (end && *end == '\0' && !target.empty()) return d;
    try {
      return metrics::mean(t, log.column(target), w0, w1);
    } catch (const std::out_of_range&) {
      throw InputError(fmt::format("metric '{}': target '{}' is neither 'final', a number nor a "
                                   "logged signal",
                                   m.name, target),
                       m.where);
    }
  };
  std::optional<double> v;
  if (m.kind == "stable")
    v = metrics::bounded(*y, m.bound) ? 1.0 : 0.0;
  else if (m.kind == "rise_time")
    v = metrics::rise_time(t, *y, m.from, value_of(m.target));
  else if (m.kind == "settling_time")
    v = metrics::settling_time(t, *y, m.from, value_of(m.target), m.band);
  else if (m.kind == "overshoot")
    v = metrics::overshoot_percent(t, *y, m.from, value_of(m.target));
  else if (m.kind == "mean")
    v = metrics::mean(t, *y, w0, w1);
  else if (m.kind == "mean_error")
    v = metrics::mean(t, *y, w0, w1) - value_of(m.target);
  else if (m.kind == "rms")
    v = metrics::rms_deviation(t, *y, w0, w1);
  else if (m.kind == "peak")
    v = metrics::peak_abs(t, *y, w0, w1);
  else if (m.kind == "iae" || m.kind == "ise" || m.kind == "itae")
    v = integral_criterion(m, log, *y, value_of);
  if (v && !std::isfinite(*v)) return std::nullopt;
  return v;
}

namespace {}  // namespace

std::string status(const RunOutcome& o) {
  return o.ok ? "ok" : o.unstable ? "UNSTABLE" : "STOPPED";
}

namespace {

std::string cell(const MetricSpec& m, const std::optional<double>& v) {
  if (!v) return "—";
  if (m.kind == "stable") return *v > 0.5 ? "yes" : "**no**";
  if (std::abs(*v) >= 100 || (*v != 0 && std::abs(*v) < 0.01)) return fmt::format("{:.3g}", *v);
  return fmt::format("{:.3f}", *v);
}

// File name of a group's comparison figure: the study name and the group, slugged.
std::string group_figure(const Study& s, const std::string& group) {
  std::string slug;
  for (char c : s.name + (group.empty() ? "" : "-" + group)) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c));
    if (ok)
      slug += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!slug.empty() && slug.back() != '-')
      slug += '-';
  }
  while (!slug.empty() && slug.back() == '-') slug.pop_back();
  return s.figures_dir + "/" + slug + ".png";
}

void write_report(const Study& s, const std::vector<RunOutcome>& out,
                  const std::map<std::string, std::string>& group_figures) {
  if (!fs::path(s.report).parent_path().empty())
    fs::create_directories(fs::path(s.report).parent_path());
  std::ofstream md(s.report);
  if (!md) throw RuntimeError(fmt::format("cannot write report '{}'", s.report));
  md << "<!-- generated by `aidrive study " << s.path << "`; edit "
     << (s.intro.empty() ? "the study file" : s.intro) << " instead -->\n";
  if (!s.intro.empty()) {
    std::ifstream in(s.intro);
    if (!in) throw InputError(fmt::format("cannot read study intro '{}'", s.intro));
    md << in.rdbuf() << "\n";
  } else {
    md << "# " << s.title << "\n\n";
  }
  std::vector<std::string> groups;
  for (const auto& o : out)
    if (std::find(groups.begin(), groups.end(), o.group) == groups.end()) groups.push_back(o.group);
  const fs::path report_dir = fs::path(s.report).parent_path();
  for (const auto& g : groups) {
    if (!g.empty()) md << "\n## " << g << "\n\n";
    if (auto f = group_figures.find(g); f != group_figures.end())
      md << "![" << (g.empty() ? s.name : g) << "]("
         << fs::relative(f->second, report_dir.empty() ? "." : report_dir).string() << ")\n\n";
    md << "| run |";
    for (const auto& m : s.metrics) md << " " << m.name << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < s.metrics.size(); ++i) md << "---:|";
    md << "\n";
    for (const auto& o : out) {
      if (o.group != g) continue;
      std::string name = o.name;
      if (!o.figure.empty())
        name = fmt::format("[{}]({})", o.name,
                           fs::relative(o.figure, report_dir.empty() ? "." : report_dir).string());
      if (o.unstable) name += " (**unstable**)";
      md << "| " << name << " |";
      for (const auto& m : s.metrics) md << " " << cell(m, o.values.at(m.name)) << " |";
      md << "\n";
    }
    for (const auto& o : out)
      if (o.group == g && !o.ok)
        md << "\n`" << o.name << (o.unstable ? "` unstable (diverged): " : "` stopped: ") << o.error
           << "\n";
  }
  std::ofstream csv(s.csv);
  if (!csv) throw RuntimeError(fmt::format("cannot write '{}'", s.csv));
  csv << "run,group,ok,status,t_end";
  // Names and groups are free text (a group may hold commas): RFC 4180 quoting.
  for (const auto& m : s.metrics) csv << "," << csv_field(m.name);
  csv << "\n";
  for (const auto& o : out) {
    std::string st = status(o);
    std::transform(st.begin(), st.end(), st.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    csv << csv_field(o.name) << "," << csv_field(o.group) << "," << (o.ok ? 1 : 0) << "," << st << "," << o.t_end;
    for (const auto& m : s.metrics) {
      const auto& v = o.values.at(m.name);
      csv << "," << (v ? fmt::format("{}", *v) : "");
    }
    csv << "\n";
  }
}

// A run's overrides as given: its own `set:` list, then the command line's.
std::vector<std::string> override_texts(const RunSpec& r, const StudyOptions& opt) {
  std::vector<std::string> out;
  for (const auto* list : {&r.overrides, &opt.overrides})
    for (const auto& o : *list) out.push_back(o.key + "=" + o.value);
  return out;
}

std::vector<Override> all_overrides(const RunSpec& r, const StudyOptions& opt) {
  auto o = r.overrides;
  o.insert(o.end(), opt.overrides.begin(), opt.overrides.end());
  return o;
}

// LOGS/study.yaml: what ran, with which aidrive, where and when, and how each run ended.
void write_manifest(const Study& s, const StudyOptions& opt, const std::vector<RunSpec const*>& todo,
                    const std::vector<RunOutcome>& out, const std::string& started,
                    double wall_seconds, const std::vector<std::string>& slurm_jobs) {
  YAML::Emitter e;
  e << YAML::Block << YAML::BeginMap;
  e << YAML::Key << "study" << YAML::Value << s.name;
  e << YAML::Key << "file" << YAML::Value << s.path;
  // Where the table and the report went (they need not be beside the logs).
  e << YAML::Key << "table" << YAML::Value << s.csv;
  e << YAML::Key << "report" << YAML::Value << s.report;
  e << YAML::Key << "aidrive" << YAML::Value << YAML::Load(build_yaml());
  e << YAML::Key << "host" << YAML::Value << host_name();
  e << YAML::Key << "started" << YAML::Value << started;
  e << YAML::Key << "wall_seconds" << YAML::Value << fmt::format("{}", wall_seconds);
  e << YAML::Key << "executor" << YAML::Value
    << (opt.executor == Executor::slurm ? "slurm" : "threads");
  e << YAML::Key << "jobs" << YAML::Value << opt.jobs;
  if (opt.executor == Executor::slurm) {
    e << YAML::Key << "slurm_jobs" << YAML::Value << YAML::Flow << slurm_jobs;
  }
  e << YAML::Key << "only" << YAML::Value << opt.only;
  e << YAML::Key << "overrides" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& o : opt.overrides) e << YAML::DoubleQuoted << (o.key + "=" + o.value);
  e << YAML::EndSeq;
  e << YAML::Key << "runs" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < out.size(); ++i) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << out[i].name
      << YAML::Key << "group" << YAML::Value << out[i].group << YAML::Key << "diagram"
      << YAML::Value << todo[i]->diagram << YAML::Key << "record" << YAML::Value
      << (out[i].name + "/run.yaml") << YAML::Key << "ok" << YAML::Value << out[i].ok
      << YAML::Key << "t_end" << YAML::Value << fmt::format("{}", out[i].t_end) << YAML::Key
      << "error" << YAML::Value << out[i].error << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  std::ofstream f(s.logs_dir + "/study.yaml");
  f << "# aidrive study manifest: one record per run in <run>/run.yaml\n" << e.c_str() << "\n";
  if (!f) throw RuntimeError(fmt::format("cannot write '{}/study.yaml'", s.logs_dir));
}

// The runs the options select, in the study's order.
std::vector<const RunSpec*> select_runs(const Study& s, const StudyOptions& opt) {
  std::vector<const RunSpec*> todo;
  for (const auto& r : s.runs)
    if (opt.only.empty() || r.name.find(opt.only) != std::string::npos) todo.push_back(&r);
  if (todo.empty())
    throw InputError(fmt::format("no run of study '{}' matches '{}'", s.name, opt.only));
  return todo;
}

// Every diagram with its overrides, so that a bad run fails before anything is simulated.
std::vector<LoadedDiagram> load_runs(const std::vector<const RunSpec*>& runs,
                                     const Registry& registry, const StudyOptions& opt) {
  std::vector<LoadedDiagram> loaded;
  for (const auto* r : runs) {
    try {
      loaded.push_back(load_diagram_file(r->diagram, registry, all_overrides(*r, opt)));
    } catch (const InputError& e) {
      throw InputError(fmt::format("run '{}': {}", r->name, e.what()), r->where);
    }
  }
  return loaded;
}

// Rows go to the run's log file and to memory (for the metrics).
struct Tee : LogSink {
  LogSink *a, *b;
  Tee(LogSink& x, LogSink& y) : a(&x), b(&y) {}
  void describe(const std::vector<LogColumn>& c) override { a->describe(c), b->describe(c); }
  void header(const std::vector<std::string>& c) override { a->header(c), b->header(c); }
  void row(double t, const std::vector<double>& v) override { a->row(t, v), b->row(t, v); }
  void flush() override { a->flush(), b->flush(); }
};

void compute_metrics(const Study& s, const RunSpec& r, const MemoryLog& mem,
                     const Registry& registry, const StudyOptions& opt, RunOutcome& o) {
  for (const auto& m : s.metrics) {
    if (std::find(r.skip_metrics.begin(), r.skip_metrics.end(), m.name) != r.skip_metrics.end()) {
      o.values[m.name] = std::nullopt;  // not this run's: no value
      continue;
    }
    if (!is_growth_rate(m.kind)) {
      o.values[m.name] = compute_metric(m, mem, o.ok);
      continue;
    }
    // The largest growth rate at the operating point (docs/stability.md), of every
    // mode or without the structurally neutral states; none when the run to it fails.
    StabilityOptions so;
    so.at = m.at;
    try {
      const StabilityResult sr = analyse_stability(r.diagram, registry, all_overrides(r, opt), so);
      o.values[m.name] =
          m.kind == "growth_rate" ? sr.growth_rate : sr.growth_rate_without_neutral;
    } catch (const RuntimeError&) {
      o.values[m.name] = std::nullopt;
    }
  }
}

// One run: its log and record in <logs>/<run>/, its metrics and its figure. Empty
// when it was interrupted (no outcome: it runs again on retry). `no_plotter` gets
// why the figure was skipped, when gnuplot is missing.
std::optional<RunOutcome> run_one(const Study& s, const RunSpec& r, const LoadedDiagram& loaded,
                                  const Registry& registry, const StudyOptions& opt,
                                  std::string& no_plotter) {
  RunOutcome o;
  o.name = r.name;
  o.group = r.group;
  const std::string dir = s.logs_dir + "/" + r.name;
  fs::create_directories(dir);
  MemoryLog mem;
  CsvLog csv(dir + "/log.csv");
  Tee tee(mem, csv);
  RunRecord record;
  record.source = r.diagram;
  record.overrides = override_texts(r, opt);
  record.study = s.path;
  record.run = r.name;
  record.started = utc_now();
  write_run_record(dir + "/run.yaml", loaded, record);
  Simulator sim(*loaded.diagram, loaded.time);
  sim.set_log(&tee, loaded.log);
  sim.set_stop_flag(opt.stop);
  auto t0 = std::chrono::steady_clock::now();
  record.exit_status = 0;
  try {
    RunStats st = sim.run();
    if (st.interrupted) {  // its log and record stay, saying so; no outcome
      record.stats = &sim.stats();
      record.exit_status = 130;
      record.message = fmt::format("interrupted at t = {:.3f} s", st.t_end);
      write_run_record(dir + "/run.yaml", loaded, record);
      return std::nullopt;
    }
    o.ok = st.completed;
    o.t_end = st.t_end;
  } catch (const RuntimeError& e) {
    o.ok = false;
    o.unstable = dynamic_cast<const DivergenceError*>(&e) != nullptr;
    o.error = e.what();
    o.t_end = mem.t().empty() ? 0 : mem.t().back();
    record.exit_status = 1;
    record.message = e.what();
  }
  o.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  record.stats = &sim.stats();
  record.wall_seconds = o.wall_seconds;
  write_run_record(dir + "/run.yaml", loaded, record);
  compute_metrics(s, r, mem, registry, opt, o);
  if (opt.figures && r.figure && !loaded.plot.empty() && !mem.t().empty()) {
    o.figure = s.figures_dir + "/" + r.name + ".png";
    try {
      plot_log(dir + "/log.csv", loaded.plot, o.figure, r.name);
    } catch (const PlotterMissing& e) {
      o.figure.clear();
      no_plotter = e.what();
    }
  }
  return o;
}

// Runs `runs` on opt.jobs threads; each finished run writes its outcome file.
// Returns why figures were skipped ("" when they were not).
std::string run_threads(const Study& s, const std::vector<const RunSpec*>& runs,
                        const std::vector<LoadedDiagram>& loaded, const Registry& registry,
                        const StudyOptions& opt) {
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mutex;
  std::exception_ptr fatal;
  std::string no_plotter;
  auto stopped = [&] { return opt.stop && opt.stop->load(); };
  auto worker = [&] {
    for (std::size_t i; !stopped() && (i = next++) < runs.size();) {
      try {
        std::string why;
        const auto o = run_one(s, *runs[i], loaded[i], registry, opt, why);
        if (!o) continue;
        study_parts::write_outcome(study_parts::outcome_path(s, o->name), *o,
                                   study_parts::fingerprint(s, *runs[i], opt));
        std::lock_guard lock(mutex);
        if (no_plotter.empty()) no_plotter = why;
        ++done;
        if (opt.finished) opt.finished(static_cast<std::size_t>(runs[i] - s.runs.data()), *o);
        if (opt.progress)
          opt.progress(fmt::format("[{}/{}] {} {} ({:.1f} s simulated in {:.1f} s)", done,
                                   runs.size(), o->name, status(*o), o->t_end, o->wall_seconds));
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!fatal) fatal = std::current_exception();
        next = runs.size();
      }
    }
  };
  std::vector<std::thread> pool;
  const int jobs = std::max(1, std::min<int>(opt.jobs, static_cast<int>(runs.size())));
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  if (fatal) std::rethrow_exception(fatal);
  if (!no_plotter.empty() && opt.progress)
    opt.progress("warning: figures skipped: " + no_plotter);
  if (stopped())
    throw StudyInterrupted(fmt::format(
        "interrupted after {} of {} runs; their outcomes are kept, --retry-failed runs the rest",
        done, runs.size()));
  return no_plotter;
}

// The runs to execute now: with retry_failed those without a valid outcome;
// otherwise all, after removing their old outcomes (a stale one must not count).
std::vector<std::size_t> runs_to_execute(const Study& s, const std::vector<const RunSpec*>& todo,
                                         const StudyOptions& opt) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < todo.size(); ++i) {
    const std::string path = study_parts::outcome_path(s, todo[i]->name);
    if (!opt.retry_failed) {
      fs::remove(path);
      out.push_back(i);
    } else if (!study_parts::read_outcome(path, study_parts::fingerprint(s, *todo[i], opt))) {
      out.push_back(i);
    }
  }
  return out;
}

// Every selected run's outcome, from its file, in the study's order.
std::vector<RunOutcome> gather_outcomes(const Study& s, const std::vector<const RunSpec*>& todo,
                                        const StudyOptions& opt) {
  std::vector<RunOutcome> out;
  for (const auto* r : todo) {
    const std::string path = study_parts::outcome_path(s, r->name);
    auto o = study_parts::read_outcome(path, study_parts::fingerprint(s, *r, opt));
    if (!o) throw RuntimeError(fmt::format("run '{}' has no outcome in {}", r->name, path));
    out.push_back(std::move(*o));
  }
  return out;
}

// One figure per group with every run of the group overlaid (`compare:` panels).
std::map<std::string, std::string> draw_group_figures(const Study& s,
                                                      const std::vector<RunOutcome>& out,
                                                      const StudyOptions& opt) {
  std::map<std::string, std::string> group_figures;
  std::vector<std::string> groups;
  for (const auto& o : out)
    if (std::find(groups.begin(), groups.end(), o.group) == groups.end()) groups.push_back(o.group);
  for (const auto& g : groups) {
    std::vector<std::pair<std::string, std::string>> runs;
    for (const auto& o : out)
      if (o.group == g && o.t_end > 0)
        runs.emplace_back(o.name, s.logs_dir + "/" + o.name + "/log.csv");
    if (runs.empty()) continue;
    const std::string png = group_figure(s, g);
    try {
      plot_compare(runs, s.compare, png, g.empty() ? s.title : g);
    } catch (const PlotterMissing& e) {
      if (opt.progress) opt.progress(std::string("warning: figures skipped: ") + e.what());
      break;
    }
    group_figures[g] = png;
  }
  return group_figures;
}

}  // namespace

namespace study_parts {

std::string outcome_path(const Study& s, const std::string& run) {
  return s.logs_dir + "/" + run + "/outcome.yaml";
}

// FNV-1a over the text of everything that decides a run's outcome.
std::string fingerprint(const Study& s, const RunSpec& r, const StudyOptions& opt) {
  std::string text = fmt::format("{}\n{}\n{}\n{}\n", r.name, r.diagram, r.group,
                                 opt.figures && r.figure);
  for (const auto& o : override_texts(r, opt)) text += o + "\n";
  for (const auto& m : r.skip_metrics) text += "skip " + m + "\n";
  for (const auto& m : s.metrics)
    text += fmt::format("{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}\n", m.name, m.kind, m.signal,
                        fmt::join(m.alternatives, ","), m.target, m.from, m.band, m.window_from,
                        m.window_to, m.bound, m.at);
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

void write_outcome(const std::string& path, const RunOutcome& o, const std::string& fingerprint) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "run" << YAML::Value << o.name;
  e << YAML::Key << "group" << YAML::Value << o.group;
  e << YAML::Key << "spec" << YAML::Value << fingerprint;
  e << YAML::Key << "ok" << YAML::Value << o.ok;
  e << YAML::Key << "unstable" << YAML::Value << o.unstable;
  e << YAML::Key << "error" << YAML::Value << o.error;
  // Shortest round-trip forms: read back, every number is the same double.
  e << YAML::Key << "t_end" << YAML::Value << fmt::format("{}", o.t_end);
  e << YAML::Key << "wall_seconds" << YAML::Value << fmt::format("{}", o.wall_seconds);
  e << YAML::Key << "figure" << YAML::Value << o.figure;
  e << YAML::Key << "values" << YAML::Value << YAML::BeginMap;
  for (const auto& [name, v] : o.values) {
    e << YAML::Key << name << YAML::Value;
    if (v)
      e << fmt::format("{}", *v);
    else
      e << YAML::Null;
  }
  e << YAML::EndMap << YAML::EndMap;
  // Written whole, then renamed: a reader sees the old file or the new one, never half.
  const std::string tmp = path + ".part";
  {
    std::ofstream f(tmp);
    f << "# aidrive study: how this run ended (the report is built from these files)\n"
      << e.c_str() << "\n";
    if (!f) throw RuntimeError(fmt::format("cannot write '{}'", tmp));
  }
  fs::rename(tmp, path);
}

std::optional<RunOutcome> read_outcome(const std::string& path, const std::string& fingerprint) {
  if (!fs::exists(path)) return std::nullopt;
  try {
    const YAML::Node n = YAML::LoadFile(path);
    if (n["spec"].as<std::string>() != fingerprint) return std::nullopt;
    RunOutcome o;
    o.name = n["run"].as<std::string>();
    o.group = n["group"].as<std::string>();
    o.ok = n["ok"].as<bool>();
    o.unstable = n["unstable"].as<bool>();
    o.error = n["error"].as<std::string>();
    o.t_end = std::strtod(n["t_end"].Scalar().c_str(), nullptr);
    o.wall_seconds = std::strtod(n["wall_seconds"].Scalar().c_str(), nullptr);
    o.figure = n["figure"].as<std::string>();
    for (const auto& kv : n["values"])
      o.values[kv.first.as<std::string>()] =
          kv.second.IsNull() ? std::nullopt
                             : std::optional<double>(std::strtod(kv.second.Scalar().c_str(), nullptr));
    return o;
  } catch (const YAML::Exception&) {
    return std::nullopt;  // unreadable: as if missing, the run runs again
  }
}

}  // namespace study_parts

namespace {

// A number as load_study reads it back to the same double.
std::string number_text(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return fmt::format("{}", v);
}

void emit_metric(YAML::Emitter& e, const MetricSpec& m) {
  e << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << m.name;
  e << YAML::Key << "kind" << YAML::Value << m.kind;
  if (!m.signal.empty()) {
    e << YAML::Key << "signal" << YAML::Value;
    if (m.alternatives.empty()) {
      e << m.signal;
    } else {
      e << YAML::BeginSeq << m.signal;
      for (const auto& a : m.alternatives) e << a;
      e << YAML::EndSeq;
    }
  }
  e << YAML::Key << "target" << YAML::Value << m.target;
  e << YAML::Key << "from" << YAML::Value << number_text(m.from);
  e << YAML::Key << "band" << YAML::Value << number_text(m.band);
  e << YAML::Key << "bound" << YAML::Value << number_text(m.bound);
  if (m.window_from >= 0 || m.window_to >= 0)
    e << YAML::Key << "window" << YAML::Value << YAML::BeginSeq << number_text(m.window_from)
      << number_text(m.window_to) << YAML::EndSeq;
  if (!std::isnan(m.at)) e << YAML::Key << "at" << YAML::Value << number_text(m.at);
  e << YAML::EndMap;
}

void emit_panel(YAML::Emitter& e, const ComparePanel& p) {
  e << YAML::Flow << YAML::BeginMap;
  if (!p.title.empty()) e << YAML::Key << "title" << YAML::Value << p.title;
  e << YAML::Key << "signals" << YAML::Value << p.signals;
  if (!std::isnan(p.ymin) && !std::isnan(p.ymax))
    e << YAML::Key << "range" << YAML::Value << YAML::BeginSeq << number_text(p.ymin)
      << number_text(p.ymax) << YAML::EndSeq;
  e << YAML::EndMap;
}

}  // namespace

namespace study_parts {

void write_study_file(const Study& s, const std::vector<const RunSpec*>& runs,
                      const StudyOptions& opt, const std::string& path) {
  YAML::Emitter e;
  e << YAML::Block << YAML::BeginMap;
  e << YAML::Key << "study" << YAML::Value << s.name;
  e << YAML::Key << "title" << YAML::Value << s.title;
  e << YAML::Key << "figures" << YAML::Value << s.figures_dir;
  e << YAML::Key << "report" << YAML::Value << s.report;
  e << YAML::Key << "csv" << YAML::Value << s.csv;
  e << YAML::Key << "logs" << YAML::Value << s.logs_dir;
  if (!s.intro.empty()) e << YAML::Key << "intro" << YAML::Value << s.intro;
  e << YAML::Key << "runs" << YAML::Value << YAML::BeginSeq;
  for (const auto* r : runs) {
    e << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "name" << YAML::Value << r->name;
    e << YAML::Key << "diagram" << YAML::Value << r->diagram;
    if (!r->group.empty()) e << YAML::Key << "group" << YAML::Value << r->group;
    e << YAML::Key << "figure" << YAML::Value << r->figure;
    if (!r->skip_metrics.empty()) {
      e << YAML::Key << "skip_metrics" << YAML::Value << YAML::BeginSeq;
      for (const auto& m : r->skip_metrics) e << YAML::DoubleQuoted << m;
      e << YAML::EndSeq;
    }
    e << YAML::Key << "set" << YAML::Value << YAML::BeginSeq;
    for (const auto& o : override_texts(*r, opt)) e << YAML::DoubleQuoted << o;
    e << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndSeq;
  if (!s.metrics.empty()) {
    e << YAML::Key << "metrics" << YAML::Value << YAML::BeginSeq;
    for (const auto& m : s.metrics) emit_metric(e, m);
    e << YAML::EndSeq;
  }
  if (!s.compare.empty()) {
    e << YAML::Key << "compare" << YAML::Value << YAML::BeginSeq;
    for (const auto& p : s.compare) emit_panel(e, p);
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  std::ofstream f(path);
  f << "# written by aidrive study for its SLURM tasks: the runs of " << s.path
    << ", every override in each run's set list\n"
    << e.c_str() << "\n";
  if (!f) throw RuntimeError(fmt::format("cannot write '{}'", path));
}

}  // namespace study_parts

std::vector<RunOutcome> run_study(const Study& s, const Registry& registry,
                                  const StudyOptions& opt) {
  const std::string started = utc_now();
  const auto t_start = std::chrono::steady_clock::now();
  const std::vector<const RunSpec*> todo = select_runs(s, opt);
  std::vector<LoadedDiagram> loaded = load_runs(todo, registry, opt);
  const std::vector<std::size_t> now = runs_to_execute(s, todo, opt);
  std::vector<const RunSpec*> runs;
  std::vector<LoadedDiagram> runs_loaded;
  for (std::size_t i : now) runs.push_back(todo[i]), runs_loaded.push_back(std::move(loaded[i]));
  if (opt.figures) fs::create_directories(s.figures_dir);
  std::vector<std::string> slurm_jobs;
  std::string no_plotter;
  if (!runs.empty() && opt.executor == Executor::slurm)
    slurm_jobs.push_back(study_parts::run_on_slurm(s, runs, opt));
  else if (!runs.empty())
    no_plotter = run_threads(s, runs, runs_loaded, registry, opt);
  if (opt.retry_failed && opt.progress)
    opt.progress(fmt::format("{} of {} runs ran now, {} kept their outcomes", runs.size(),
                             todo.size(), todo.size() - runs.size()));
  const std::vector<RunOutcome> out = gather_outcomes(s, todo, opt);
  std::map<std::string, std::string> group_figures;
  if (opt.figures && !s.compare.empty() && no_plotter.empty())
    group_figures = draw_group_figures(s, out, opt);
  write_report(s, out, group_figures);
  write_manifest(s, opt, todo, out, started,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(),
                 slurm_jobs);
  return out;
}

void run_study_shard(const Study& s, const Registry& registry, const StudyOptions& opt, int shard,
                     int runs_per_task) {
  const std::size_t k = static_cast<std::size_t>(std::max(1, runs_per_task));
  const std::size_t first = static_cast<std::size_t>(std::max(0, shard)) * k;
  if (first >= s.runs.size())
    throw InputError(fmt::format("--task-shard {}: the study has {} runs ({} per task)", shard,
                                 s.runs.size(), k));
  std::vector<const RunSpec*> runs;
  for (std::size_t i = first; i < std::min(s.runs.size(), first + k); ++i)
    runs.push_back(&s.runs[i]);
  std::vector<LoadedDiagram> loaded = load_runs(runs, registry, opt);
  if (opt.figures) fs::create_directories(s.figures_dir);
  run_threads(s, runs, loaded, registry, opt);
}

}  // namespace aidrive
