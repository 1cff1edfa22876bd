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
                                          "iae", "ise", "itae"};
  return k;
}

}  // namespace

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
  if (spec.kind == "growth_rate") return spec;  // no signal: the whole diagram, linearised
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
    check_keys(r, path, "run", {"name", "diagram", "group", "figure", "set"});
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
    s.runs.push_back(std::move(spec));
  }
  if (YAML::Node ms = root["metrics"]) {
    if (!ms.IsSequence()) throw InputError("'metrics' must be a list", at(ms, path));
    for (const auto& m : ms) s.metrics.push_back(parse_metric(m, path));
  }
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

// LOGS/study.yaml: what ran, with which aidrive, where and when, and how each run ended.
void write_manifest(const Study& s, const StudyOptions& opt, const std::vector<RunSpec const*>& todo,
                    const std::vector<RunOutcome>& out, const std::string& started,
                    double wall_seconds) {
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
  e << YAML::Key << "jobs" << YAML::Value << opt.jobs;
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

}  // namespace

std::vector<RunOutcome> run_study(const Study& s, const Registry& registry,
                                  const StudyOptions& opt) {
  const std::string started = utc_now();
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<const RunSpec*> todo;
  for (const auto& r : s.runs)
    if (opt.only.empty() || r.name.find(opt.only) != std::string::npos) todo.push_back(&r);
  if (todo.empty())
    throw InputError(fmt::format("no run of study '{}' matches '{}'", s.name, opt.only));
  // Load every diagram first, so a bad run fails before anything is simulated.
  std::vector<LoadedDiagram> loaded;
  for (const auto* r : todo) {
    auto o = r->overrides;
    o.insert(o.end(), opt.overrides.begin(), opt.overrides.end());
    try {
      loaded.push_back(load_diagram_file(r->diagram, registry, o));
    } catch (const InputError& e) {
      throw InputError(fmt::format("run '{}': {}", r->name, e.what()), r->where);
    }
  }
  if (opt.figures) fs::create_directories(s.figures_dir);
  std::vector<RunOutcome> out(todo.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex mutex;
  std::exception_ptr fatal;
  std::string no_plotter;  // why figures were skipped (gnuplot missing), if they were
  auto worker = [&] {
    for (std::size_t i; (i = next++) < todo.size();) {
      const RunSpec& r = *todo[i];
      RunOutcome& o = out[i];
      o.name = r.name;
      o.group = r.group;
      try {
        const std::string dir = s.logs_dir + "/" + r.name;
        fs::create_directories(dir);
        MemoryLog mem;
        CsvLog csv(dir + "/log.csv");
        struct Tee : LogSink {
          LogSink *a, *b;
          void describe(const std::vector<LogColumn>& c) override { a->describe(c), b->describe(c); }
          void header(const std::vector<std::string>& c) override { a->header(c), b->header(c); }
          void row(double t, const std::vector<double>& v) override { a->row(t, v), b->row(t, v); }
          void flush() override { a->flush(), b->flush(); }
        } tee;
        tee.a = &mem;
        tee.b = &csv;
        RunRecord record;
        record.source = r.diagram;
        record.overrides = override_texts(r, opt);
        record.study = s.path;
        record.run = r.name;
        record.started = utc_now();
        write_run_record(dir + "/run.yaml", loaded[i], record);
        Simulator sim(*loaded[i].diagram, loaded[i].time);
        sim.set_log(&tee, loaded[i].log);
        auto t0 = std::chrono::steady_clock::now();
        record.exit_status = 0;
        try {
          RunStats st = sim.run();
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
        o.wall_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        record.stats = &sim.stats();
        record.wall_seconds = o.wall_seconds;
        write_run_record(dir + "/run.yaml", loaded[i], record);
        for (const auto& m : s.metrics) {
          if (m.kind != "growth_rate") {
            o.values[m.name] = compute_metric(m, mem, o.ok);
            continue;
          }
          // The largest growth rate at the operating point (docs/stability.md);
          // none when the run to it fails.
          StabilityOptions so;
          so.at = m.at;
          auto ov = r.overrides;
          ov.insert(ov.end(), opt.overrides.begin(), opt.overrides.end());
          try {
            o.values[m.name] = analyse_stability(r.diagram, registry, ov, so).growth_rate;
          } catch (const RuntimeError&) {
            o.values[m.name] = std::nullopt;
          }
        }
        if (opt.figures && r.figure && !loaded[i].plot.empty() && !mem.t().empty()) {
          o.figure = s.figures_dir + "/" + r.name + ".png";
          try {
            plot_log(dir + "/log.csv", loaded[i].plot, o.figure, r.name);
          } catch (const PlotterMissing& e) {
            o.figure.clear();
            std::lock_guard lock(mutex);
            if (no_plotter.empty()) no_plotter = e.what();
          }
        }
        std::lock_guard lock(mutex);
        ++done;
        if (opt.progress)
          opt.progress(fmt::format("[{}/{}] {} {} ({:.1f} s simulated in {:.1f} s)", done.load(),
                                   todo.size(), r.name, status(o), o.t_end, o.wall_seconds));
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!fatal) fatal = std::current_exception();
        next = todo.size();
      }
    }
  };
  std::vector<std::thread> pool;
  const int jobs = std::max(1, std::min<int>(opt.jobs, static_cast<int>(todo.size())));
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  if (fatal) std::rethrow_exception(fatal);
  std::map<std::string, std::string> group_figures;
  if (!no_plotter.empty() && opt.progress)
    opt.progress("warning: figures skipped: " + no_plotter);
  if (opt.figures && !s.compare.empty() && no_plotter.empty()) {
    std::vector<std::string> groups;
    for (const auto& o : out)
      if (std::find(groups.begin(), groups.end(), o.group) == groups.end())
        groups.push_back(o.group);
    for (const auto& g : groups) {
      std::vector<std::pair<std::string, std::string>> runs;
      for (std::size_t i = 0; i < out.size(); ++i)
        if (out[i].group == g && out[i].t_end > 0)
          runs.emplace_back(out[i].name, s.logs_dir + "/" + out[i].name + "/log.csv");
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
  }
  write_report(s, out, group_figures);
  write_manifest(s, opt, todo, out, started,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  return out;
}

}  // namespace aidrive
