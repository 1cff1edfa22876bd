// One evaluation of `aidrive tune`: the stage's scenarios run as a study with the
// candidate's values, then the objective and the constraints from its metrics.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>

#include "analysis/tune.hpp"
#include "engine/errors.hpp"

namespace aidrive {

namespace fs = std::filesystem;

namespace {

// The value node of a parameter in a resolved diagram (undefined when not set).
YAML::Node value_node(const YAML::Node& root, const TuneParameter& p) {
  if (p.block == "params") return root["params"] ? root["params"][p.name] : YAML::Node();
  const YAML::Node blocks = root["blocks"];
  if (!blocks || !blocks[p.block]) return YAML::Node();
  return blocks[p.block][p.name];
}

// A number, or a `$name` of the diagram's params: section.
std::optional<double> numeric(const YAML::Node& root, const YAML::Node& n) {
  if (!n || !n.IsScalar()) return std::nullopt;
  std::string s = n.Scalar();
  if (!s.empty() && s[0] == '$' && root["params"] && root["params"][s.substr(1)])
    return numeric(root, root["params"][s.substr(1)]);
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

std::string number_text(double v) { return fmt::format("{:.17g}", v); }

// What a diagram's value is, for an error: "a list of 5 elements", "a number (4)".
std::string shape_text(const YAML::Node& n) {
  if (n.IsSequence())
    return fmt::format("a list of {} element{}", n.size(), n.size() == 1 ? "" : "s");
  if (n.IsMap()) return "a map";
  return fmt::format("a single value ({})", n.Scalar());
}

std::vector<std::size_t> stage_metrics(const TuneSpec& spec, const TuneStage& st) {
  std::set<std::string> used;
  for (const auto& t : st.objective) used.insert(t.metric);
  for (const auto& c : st.constraints) used.insert(c.metric);
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < spec.metrics.size(); ++i)
    if (used.count(spec.metrics[i].name)) out.push_back(i);
  return out;
}

}  // namespace

std::vector<Override> scenario_overrides(const TuneScenario& sc, const TuneOptions& opt,
                                         const LoadedDiagram& base, const long* seed) {
  std::vector<Override> o = sc.overrides;
  o.insert(o.end(), opt.overrides.begin(), opt.overrides.end());
  if (!sc.noise)
    for (const auto& p : base.noise_params) o.push_back({p, "0"});
  if (seed)
    for (const auto& s : base.seeds) o.push_back({s.first, std::to_string(*seed)});
  return o;
}

namespace {

const std::vector<std::string>& scenarios_of(const std::vector<std::string>& named,
                                             const std::vector<std::string>& stage) {
  return named.empty() ? stage : named;
}

// The stage's growth-rate metrics that no objective term or constraint of the stage
// uses on this scenario: its runs skip them (each costs a stability analysis).
std::vector<std::string> skipped_analyses(const TuneSpec& spec, const TuneStage& st,
                                          const std::string& scenario) {
  auto on_scenario = [&](const std::vector<std::string>& named) {
    return named.empty() || std::find(named.begin(), named.end(), scenario) != named.end();
  };
  std::vector<std::string> skip;
  for (std::size_t i : stage_metrics(spec, st)) {
    const MetricSpec& m = spec.metrics[i];
    if (!is_growth_rate(m.kind)) continue;
    bool used = false;
    for (const auto& t : st.objective)
      used = used || (t.metric == m.name && on_scenario(t.scenarios));
    for (const auto& c : st.constraints)
      used = used || (c.metric == m.name && on_scenario(c.scenarios));
    if (!used) skip.push_back(m.name);
  }
  return skip;
}

// Fills e.objective, constraints, violations and penalised from the per-scenario metrics.
void score(const TuneSpec& spec, const TuneStage& st, const std::vector<std::string>& names,
           const std::map<std::string, std::optional<double>>& values, Evaluation& e) {
  auto value = [&](const std::string& scen, const std::string& metric) -> double {
    const auto it = values.find(scen + ":" + metric);
    if (it == values.end() || !it->second)
      throw RuntimeError(fmt::format("metric '{}' is undefined on scenario '{}'", metric, scen));
    return *it->second;
  };
  double objective = 0, violation = 0;
  for (const auto& t : st.objective)
    for (const auto& scen : scenarios_of(t.scenarios, names)) {
      const auto sc = std::find_if(spec.scenarios.begin(), spec.scenarios.end(),
                                   [&](const auto& s) { return s.name == scen; });
      objective += t.weight * sc->weight * value(scen, t.metric);
    }
  for (const auto& c : st.constraints)
    for (const auto& scen : scenarios_of(c.scenarios, names)) {
      const double v = value(scen, c.metric);
      for (bool upper : {false, true}) {
        const std::optional<double>& bound = upper ? c.max : c.min;
        if (!bound) continue;
        const std::string label = constraint_label(c, scen, upper);
        const double scale = c.scale > 0 ? c.scale : *bound != 0 ? std::abs(*bound) : 1.0;
        const double excess = std::max(0.0, upper ? v - *bound : *bound - v) / scale;
        e.constraints[label] = v;
        if (excess > 0) e.violations[label] = excess;
        violation += excess;
      }
    }
  e.objective = objective;
  e.penalised = objective + spec.penalty * violation;
  e.status = violation > 0 ? "infeasible" : "ok";
}

}  // namespace

std::string constraint_label(const TuneConstraint& c, const std::string& scenario, bool upper) {
  return fmt::format("{}@{}{}{}", c.metric, scenario, upper ? "<=" : ">=",
                     upper ? *c.max : *c.min);
}

void resolve_starts(TuneSpec& spec, const Registry& registry, const std::vector<Override>& extra) {
  const TuneScenario& first = spec.scenarios.front();
  std::vector<Override> o = first.overrides;
  o.insert(o.end(), extra.begin(), extra.end());
  LoadedDiagram d;
  try {
    d = load_diagram_file(first.diagram, registry, o);
  } catch (const InputError& e) {
    throw InputError(fmt::format("scenario '{}': {}", first.name, e.what()), first.where);
  }
  const YAML::Node root = YAML::Load(d.resolved);
  for (auto& p : spec.parameters) {
    const YAML::Node given = value_node(root, p);
    YAML::Node n = given;  // a handle: assigning to it would rewrite the diagram's node
    if (p.element >= 0 && given) {
      if (!given.IsSequence() || static_cast<int>(given.size()) <= p.element)
        throw InputError(
            fmt::format("parameter '{}': '{}.{}' of diagram '{}' is {}, so it has "
                        "no element {} (elements count from 0)",
                        p.path, p.block, p.name, first.diagram, shape_text(given), p.element),
            p.where);
      n.reset(given[p.element]);
    } else if (p.element >= 0) {
      throw InputError(fmt::format("parameter '{}': diagram '{}' does not set '{}.{}', so its "
                                   "elements cannot be tuned one by one",
                                   p.path, first.diagram, p.block, p.name),
                       p.where);
    }
    if (p.start_given) continue;
    const std::optional<double> v = numeric(root, n);
    if (!v)
      throw InputError(fmt::format("parameter '{}': diagram '{}' gives no number for it (a "
                                   "default or an expression); give its start",
                                   p.path, first.diagram),
                       p.where);
    // A start outside the bounds is clamped onto them (the report shows both).
    p.start = std::clamp(*v, p.min, p.max);
  }
}

std::vector<Override> parameter_overrides(const TuneSpec& spec, const std::vector<double>& values,
                                          const LoadedDiagram& diagram) {
  std::vector<Override> out;
  std::map<std::string, YAML::Node> lists;  // "block.param" -> the list being edited
  std::vector<std::string> order;
  const YAML::Node root = YAML::Load(diagram.resolved);
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const TuneParameter& p = spec.parameters[i];
    const std::string key = p.block + "." + p.name;
    if (p.element < 0) {
      out.push_back({key, number_text(values[i])});
      continue;
    }
    if (!lists.count(key)) {
      const YAML::Node n = value_node(root, p);
      if (!n || !n.IsSequence() || static_cast<int>(n.size()) <= p.element)
        throw InputError(
            fmt::format("parameter '{}': '{}' of diagram '{}' is {}, so it has no "
                        "element {} (elements count from 0)",
                        p.path, key, diagram.path, n ? shape_text(n) : "not set", p.element),
            p.where);
      lists[key] = YAML::Clone(n);
      order.push_back(key);
    }
    lists[key][p.element] = number_text(values[i]);
  }
  for (const auto& key : order) {
    YAML::Emitter em;
    em << YAML::Flow << lists[key];
    out.push_back({key, em.c_str()});
  }
  return out;
}

namespace {

// One point of a batch: its runs in the batch's study, and their outcomes as they end.
struct Point {
  Evaluation e;
  std::vector<std::string> names;            ///< the stage's scenarios
  std::vector<std::string> scenario_of_run;  ///< per run of this point
  std::size_t first = 0;                     ///< its first run in the study
  std::vector<std::optional<RunOutcome>> outcomes;  ///< per run, as they end
  std::size_t ended = 0;
  bool done = false;
};

// The point's runs, appended to the study: each scenario (once per seed) with the
// point's values. A bad value or override fails only this point (input_error).
void add_runs(const TuneSpec& spec, const TuneStage& st, const Registry& registry,
              const TuneOptions& opt, std::size_t index, Point& p, Study& study) {
  std::vector<RunSpec> runs;
  for (std::size_t si : st.scenarios) {
    const TuneScenario& sc = spec.scenarios[si];
    p.names.push_back(sc.name);
    std::vector<Override> base_o = sc.overrides;
    base_o.insert(base_o.end(), opt.overrides.begin(), opt.overrides.end());
    const LoadedDiagram base = load_diagram_file(sc.diagram, registry, base_o);
    const std::vector<Override> params = parameter_overrides(spec, p.e.values, base);
    const std::vector<long> seeds = sc.seeds.empty() ? std::vector<long>{-1} : sc.seeds;
    for (long seed : seeds) {
      RunSpec r;
      r.name = fmt::format("p{}-{}", index,
                           sc.seeds.empty() ? sc.name : fmt::format("{}-seed{}", sc.name, seed));
      r.diagram = sc.diagram;
      r.figure = false;
      r.where = sc.where;
      r.skip_metrics = skipped_analyses(spec, st, sc.name);
      r.overrides = scenario_overrides(sc, opt, base, sc.seeds.empty() ? nullptr : &seed);
      r.overrides.insert(r.overrides.end(), params.begin(), params.end());
      load_diagram_file(r.diagram, registry, r.overrides);  // a bad run fails here, alone
      runs.push_back(std::move(r));
      p.scenario_of_run.push_back(sc.name);
    }
  }
  p.first = study.runs.size();
  p.outcomes.resize(runs.size());
  for (auto& r : runs) study.runs.push_back(std::move(r));
}

void fail(Evaluation& e, const std::string& why, bool input_error, double failed) {
  e.status = "failed";
  e.error = why;
  e.input_error = input_error;
  e.objective = std::numeric_limits<double>::quiet_NaN();
  e.penalised = failed;
}

// The point's objective and constraints from its runs' outcomes (in run order).
void score_point(const TuneSpec& spec, const TuneStage& st, Point& p) {
  Evaluation& e = p.e;
  e.wall_seconds = 0;
  for (const auto& o : p.outcomes) e.wall_seconds += o->wall_seconds;
  std::map<std::string, std::optional<double>> values_of;  // "scenario:metric"
  try {
    // Per scenario: the mean of a metric over its seeds; a failed run fails the evaluation.
    std::map<std::string, std::vector<double>> samples;
    for (std::size_t i = 0; i < p.outcomes.size(); ++i) {
      const RunOutcome& o = *p.outcomes[i];
      const std::string run = o.name.substr(o.name.find('-') + 1);
      if (!o.ok)
        throw RuntimeError(
            fmt::format("run '{}' {}: {}", run, o.unstable ? "diverged" : "stopped", o.error));
      for (const auto& [metric, v] : o.values) {
        const std::string key = p.scenario_of_run[i] + ":" + metric;
        if (!v) {
          values_of[key] = std::nullopt;
          continue;
        }
        samples[key].push_back(*v);
      }
    }
    for (auto& [key, list] : samples) {
      if (values_of.count(key)) continue;  // undefined on one of the seeds
      double sum = 0;
      for (double v : list) sum += v;
      values_of[key] = sum / static_cast<double>(list.size());
    }
    for (const auto& [key, v] : values_of)
      if (v) e.metrics[key] = *v;
    score(spec, st, p.names, values_of, e);
  } catch (const std::exception& err) {
    fail(e, err.what(), false, spec.failed);
  }
}

// A failed SLURM task: which points' runs it left without an outcome, and its log.
std::string tasks_failed_text(const StudyTasksFailed& f) {
  std::string text = "SLURM tasks ended without the outcome of their runs:";
  for (const auto& t : f.failed)
    text += fmt::format("\n  run{} '{}': task {} of job {}: {}, exit code {}, log {}",
                        t.runs.size() > 1 ? "s" : "", fmt::join(t.runs, "', '"), t.task,
                        t.job_id, t.job_state, t.exit_code, t.log);
  return text +
         "\nthe evaluations that ended are journaled; after fixing the cause, `aidrive tune "
         "--resume` continues";
}

}  // namespace

StudyOptions study_options(const TuneOptions& opt) {
  StudyOptions so;
  so.jobs = opt.jobs;
  so.executor = opt.executor;
  so.slurm = opt.slurm;
  so.stop = opt.stop;
  so.progress = [&opt](const std::string& line) {  // the job arrays, on SLURM
    if (opt.message && line.rfind("slurm:", 0) == 0) opt.message(line);
  };
  return so;
}

std::vector<Evaluation> evaluate_batch(const TuneSpec& spec, int stage,
                                       const std::vector<std::vector<double>>& points,
                                       const Registry& registry, const TuneOptions& opt,
                                       const std::string& logs_dir,
                                       const std::function<void(std::size_t, const Evaluation&)>& done) {
  const TuneStage& st = spec.stages[static_cast<std::size_t>(stage)];
  Study study;
  study.name = spec.name;
  study.path = spec.path;
  study.logs_dir = logs_dir;
  study.report = logs_dir + "/RESULTS.md";
  study.csv = logs_dir + "/RESULTS.csv";
  study.figures_dir = logs_dir + "/figures";
  for (std::size_t i : stage_metrics(spec, st)) study.metrics.push_back(spec.metrics[i]);
  std::vector<Point> ps(points.size());
  std::vector<std::size_t> point_of_run;
  for (std::size_t i = 0; i < points.size(); ++i) {
    Point& p = ps[i];
    p.e.stage = stage;
    p.e.values = points[i];
    try {
      add_runs(spec, st, registry, opt, i, p, study);
      point_of_run.resize(study.runs.size(), i);
    } catch (const InputError& err) {
      fail(p.e, err.what(), true, spec.failed);
      p.done = true;
      done(i, p.e);
    }
  }
  auto finished = [&](std::size_t run, const RunOutcome& o) {
    Point& p = ps[point_of_run[run]];
    p.outcomes[run - p.first] = o;
    if (++p.ended < p.outcomes.size()) return;
    score_point(spec, st, p);
    p.done = true;
    done(point_of_run[run], p.e);
  };
  auto fail_rest = [&](const std::string& why, bool input_error) {
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (!ps[i].done) {
        fail(ps[i].e, why, input_error, spec.failed);
        ps[i].done = true;
        done(i, ps[i].e);
      }
  };
  std::error_code ec;
  if (!study.runs.empty()) {
    StudyOptions so = study_options(opt);
    so.figures = false;
    so.finished = finished;
    try {
      run_study(study, registry, so);
    } catch (const StudyTasksFailed& f) {  // its logs stay: the message names them
      throw RuntimeError(tasks_failed_text(f));
    } catch (const StudyInterrupted&) {
      fs::remove_all(logs_dir, ec);
      throw;
    } catch (const InputError& err) {  // e.g. a metric's signal is not logged
      fail_rest(err.what(), true);
    }  // other errors (sbatch failed, a file not written) end the tune
  }
  fs::remove_all(logs_dir, ec);
  fail_rest("no outcome", false);  // not reached: every run has one by now
  std::vector<Evaluation> out;
  for (auto& p : ps) out.push_back(std::move(p.e));
  return out;
}

}  // namespace aidrive
