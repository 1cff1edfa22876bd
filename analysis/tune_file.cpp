// The tune file: parameters, scenarios, metrics, objective, constraints, stages and
// budgets, every key checked (docs/tuning-auto.md).
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "analysis/tune.hpp"
#include "analysis/yaml_fields.hpp"
#include "engine/errors.hpp"

namespace aidrive {

namespace fs = std::filesystem;
using namespace yaml_fields;

namespace {

// "block.param" or "block.param[i]" or "params.name".
TuneParameter parameter_path(const std::string& path, const std::string& where) {
  TuneParameter p;
  p.path = path;
  p.where = where;
  const auto dot = path.find('.');
  std::string rest = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (dot == std::string::npos || dot == 0 || rest.empty())
    throw InputError(fmt::format("parameter '{}': expected block.param, block.param[i] or "
                                 "params.name",
                                 path),
                     where);
  p.block = path.substr(0, dot);
  if (const auto br = rest.find('['); br != std::string::npos) {
    char* end = nullptr;
    const long i = std::strtol(rest.c_str() + br + 1, &end, 10);
    if (br == 0 || i < 0 || !end || std::string(end) != "]" || end == rest.c_str() + br + 1)
      throw InputError(fmt::format("parameter '{}': the element must be [i], i >= 0", path),
                       where);
    p.element = static_cast<int>(i);
    rest = rest.substr(0, br);
  }
  if (rest.find('.') != std::string::npos)
    throw InputError(fmt::format("parameter '{}': expected block.param", path), where);
  p.name = rest;
  return p;
}

TuneParameter parameter(const YAML::Node& n, const std::string& file) {
  check_keys(n, file, "parameter", {"path", "min", "max", "scale", "start"});
  TuneParameter p = parameter_path(text(n["path"], file, "parameter path"), at(n, file));
  if (!n["min"] || !n["max"]) throw InputError("a parameter needs min and max", at(n, file));
  p.min = number(n["min"], file, "parameter min");
  p.max = number(n["max"], file, "parameter max");
  if (!(p.min < p.max))
    throw InputError(fmt::format("parameter '{}': min must be below max", p.path), at(n, file));
  if (YAML::Node s = n["scale"]) {
    const std::string scale = text(s, file, "parameter scale");
    if (scale != "log" && scale != "linear")
      throw InputError(fmt::format("parameter scale '{}': expected log or linear", scale),
                       at(s, file));
    p.log = scale == "log";
    if (p.log && p.min <= 0)
      throw InputError(fmt::format("parameter '{}': a log scale needs min > 0", p.path),
                       at(s, file));
  }
  if (YAML::Node s = n["start"]) {
    p.start = number(s, file, "parameter start");
    p.start_given = true;
    if (p.start < p.min || p.start > p.max)
      throw InputError(fmt::format("parameter '{}': start {} is outside [{}, {}]", p.path,
                                   p.start, p.min, p.max),
                       at(s, file));
  }
  return p;
}

TuneScenario scenario(const YAML::Node& n, const std::string& file,
                      const std::string& default_diagram, const std::vector<Override>& defaults) {
  check_keys(n, file, "scenario", {"name", "diagram", "set", "weight", "noise", "seeds"});
  TuneScenario s;
  s.where = at(n, file);
  s.name = text(n["name"], file, "scenario name");
  if (s.name.find_first_of(":@,") != std::string::npos)
    throw InputError(fmt::format("scenario name '{}' must not hold ':', '@' or ','", s.name),
                     s.where);
  s.diagram = n["diagram"] ? text(n["diagram"], file, "scenario diagram") : default_diagram;
  if (s.diagram.empty())
    throw InputError(fmt::format("scenario '{}' has no diagram", s.name), s.where);
  s.overrides = defaults;
  for (auto& o : overrides(n["set"], file)) s.overrides.push_back(o);
  if (n["weight"]) s.weight = number(n["weight"], file, "scenario weight");
  if (n["noise"]) s.noise = flag(n["noise"], file, "scenario noise");
  if (YAML::Node seeds = n["seeds"]) {
    if (!seeds.IsSequence() || seeds.size() == 0)
      throw InputError("'seeds' must be a non-empty list of integers", at(seeds, file));
    for (const auto& v : seeds) {
      const double d = number(v, file, "seed");
      if (d != std::floor(d) || d < 0)
        throw InputError("a seed must be a non-negative integer", at(v, file));
      s.seeds.push_back(static_cast<long>(d));
    }
  }
  return s;
}

// `scenario: name` or `scenarios: [a, b]`, each one of the file's scenarios.
std::vector<std::string> scenario_names(const YAML::Node& n, const std::string& file,
                                        const std::vector<TuneScenario>& known) {
  std::vector<std::string> out;
  for (const char* key : {"scenario", "scenarios"}) {
    const YAML::Node list = n[key];
    if (!list) continue;
    std::vector<YAML::Node> items;
    if (list.IsSequence())
      for (const auto& item : list) items.push_back(item);
    else
      items.push_back(list);
    for (const auto& item : items) {
      const std::string name = text(item, file, "scenario name");
      if (std::none_of(known.begin(), known.end(), [&](const auto& s) { return s.name == name; }))
        throw InputError(fmt::format("there is no scenario '{}'", name), at(item, file));
      out.push_back(name);
    }
  }
  return out;
}

void check_metric(const std::string& name, const std::vector<MetricSpec>& metrics,
                  const std::string& where) {
  if (std::none_of(metrics.begin(), metrics.end(), [&](const auto& m) { return m.name == name; }))
    throw InputError(fmt::format("there is no metric '{}' in 'metrics'", name), where);
}

std::vector<ObjectiveTerm> objective(const YAML::Node& n, const std::string& file,
                                     const TuneSpec& spec) {
  if (!n.IsSequence() || n.size() == 0)
    throw InputError("'objective' must be a non-empty list of {metric, weight, scenarios}",
                     at(n, file));
  std::vector<ObjectiveTerm> out;
  for (const auto& t : n) {
    check_keys(t, file, "objective term", {"metric", "weight", "scenario", "scenarios"});
    ObjectiveTerm term;
    term.where = at(t, file);
    term.metric = text(t["metric"], file, "objective metric");
    check_metric(term.metric, spec.metrics, term.where);
    if (t["weight"]) term.weight = number(t["weight"], file, "objective weight");
    term.scenarios = scenario_names(t, file, spec.scenarios);
    out.push_back(std::move(term));
  }
  return out;
}

std::vector<TuneConstraint> constraints(const YAML::Node& n, const std::string& file,
                                        const TuneSpec& spec) {
  if (!n.IsSequence()) throw InputError("'constraints' must be a list", at(n, file));
  std::vector<TuneConstraint> out;
  for (const auto& c : n) {
    check_keys(c, file, "constraint", {"metric", "min", "max", "scale", "scenario", "scenarios"});
    TuneConstraint k;
    k.where = at(c, file);
    k.metric = text(c["metric"], file, "constraint metric");
    check_metric(k.metric, spec.metrics, k.where);
    if (c["min"]) k.min = number(c["min"], file, "constraint min");
    if (c["max"]) k.max = number(c["max"], file, "constraint max");
    if (!k.min && !k.max) throw InputError("a constraint needs min or max", k.where);
    if (c["scale"]) k.scale = number(c["scale"], file, "constraint scale");
    if (k.scale < 0) throw InputError("a constraint's scale must be positive", k.where);
    k.scenarios = scenario_names(c, file, spec.scenarios);
    out.push_back(std::move(k));
  }
  return out;
}

TuneBudget budget(const YAML::Node& n, const std::string& file) {
  check_keys(n, file, "budget", {"evaluations", "seconds"});
  TuneBudget b;
  if (n["evaluations"]) {
    const double e = number(n["evaluations"], file, "budget evaluations");
    if (e < 1 || e != std::floor(e))
      throw InputError("budget evaluations must be a positive integer", at(n["evaluations"], file));
    b.evaluations = static_cast<int>(e);
  }
  if (n["seconds"]) b.seconds = number(n["seconds"], file, "budget seconds");
  if (b.evaluations == 0 && !(b.seconds > 0))
    throw InputError("a budget needs evaluations or seconds", at(n, file));
  return b;
}

std::size_t parameter_index(const TuneSpec& spec, const std::string& path,
                            const std::string& where) {
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    if (spec.parameters[i].path == path) return i;
  throw InputError(fmt::format("there is no parameter '{}' in 'parameters'", path), where);
}

TuneStage stage(const YAML::Node& n, const std::string& file, const TuneSpec& spec,
                const TuneStage& defaults) {
  check_keys(n, file, "stage",
             {"name", "parameters", "scenarios", "objective", "constraints", "budget"});
  TuneStage st = defaults;
  st.where = at(n, file);
  st.name = text(n["name"], file, "stage name");
  const YAML::Node ps = n["parameters"];
  if (!ps || !ps.IsSequence() || ps.size() == 0)
    throw InputError("a stage needs a non-empty list 'parameters' (paths)", st.where);
  st.parameters.clear();
  for (const auto& p : ps)
    st.parameters.push_back(parameter_index(spec, text(p, file, "stage parameter"), at(p, file)));
  if (n["scenarios"]) {
    st.scenarios.clear();
    for (const auto& name : scenario_names(n, file, spec.scenarios))
      for (std::size_t i = 0; i < spec.scenarios.size(); ++i)
        if (spec.scenarios[i].name == name) st.scenarios.push_back(i);
  }
  if (n["objective"]) st.objective = objective(n["objective"], file, spec);
  if (n["constraints"]) st.constraints = constraints(n["constraints"], file, spec);
  if (n["budget"]) st.budget = budget(n["budget"], file);
  return st;
}

// Every objective term and constraint of a stage names only the stage's scenarios.
void check_stage_scenarios(const TuneStage& st, const TuneSpec& spec) {
  auto in_stage = [&](const std::string& name) {
    return std::any_of(st.scenarios.begin(), st.scenarios.end(),
                       [&](std::size_t i) { return spec.scenarios[i].name == name; });
  };
  for (const auto& t : st.objective)
    for (const auto& s : t.scenarios)
      if (!in_stage(s))
        throw InputError(
            fmt::format("stage '{}': objective term names scenario '{}', which the stage does "
                        "not run",
                        st.name, s),
            t.where);
  for (const auto& c : st.constraints)
    for (const auto& s : c.scenarios)
      if (!in_stage(s))
        throw InputError(
            fmt::format("stage '{}': constraint names scenario '{}', which the stage does not "
                        "run",
                        st.name, s),
            c.where);
}

void optimiser(const YAML::Node& n, const std::string& file, TuneSpec& spec) {
  check_keys(n, file, "optimiser", {"global", "local", "global_share"});
  if (n["global"]) spec.global = text(n["global"], file, "optimiser global");
  if (n["local"]) spec.local = text(n["local"], file, "optimiser local");
  if (n["global_share"]) spec.global_share = number(n["global_share"], file, "global_share");
  if (spec.global != "crs2" && spec.global != "esch" && spec.global != "none")
    throw InputError(fmt::format("optimiser global '{}': expected crs2, esch or none", spec.global),
                     at(n["global"], file));
  if (spec.local != "bobyqa" && spec.local != "sbplx" && spec.local != "none")
    throw InputError(fmt::format("optimiser local '{}': expected bobyqa, sbplx or none", spec.local),
                     at(n["local"], file));
  if (spec.global == "none" && spec.local == "none")
    throw InputError("optimiser: global and local cannot both be none", at(n, file));
  if (!(spec.global_share >= 0 && spec.global_share <= 1))
    throw InputError("optimiser global_share must be within [0, 1]", at(n["global_share"], file));
}

YAML::Node read_yaml(const std::string& path) {
  std::ifstream in(path);
  if (!in || fs::is_directory(path))
    throw InputError(fmt::format("tune file '{}' does not exist", path));
  const std::string source((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return YAML::Load(source);
  } catch (const YAML::ParserException& e) {
    throw yaml_syntax_error(source, path, e.msg, e.mark.line, e.mark.column);
  }
}

// `experiments: {study: FILE, runs: [...]}`: the study must load and name every run.
void experiments(const YAML::Node& n, const std::string& file, TuneSpec& spec) {
  check_keys(n, file, "experiments", {"study", "runs"});
  spec.experiments = text(n["study"], file, "experiments study");
  Study study;
  try {
    study = load_study(spec.experiments);
  } catch (const InputError& e) {
    throw InputError(fmt::format("experiments: {}", e.what()), at(n["study"], file));
  }
  const YAML::Node runs = n["runs"];
  if (!runs) return;
  if (!runs.IsSequence() || runs.size() == 0)
    throw InputError("experiments: 'runs' must be a non-empty list of the study's run names",
                     at(runs, file));
  for (const auto& r : runs) {
    const std::string name = text(r, file, "experiments run");
    const bool known = std::any_of(study.runs.begin(), study.runs.end(),
                                   [&](const RunSpec& s) { return s.name == name; });
    if (!known)
      throw InputError(fmt::format("experiments: study '{}' has no run '{}'", spec.experiments,
                                   name),
                       at(r, file));
    spec.experiment_runs.push_back(name);
  }
}

}  // namespace

TuneSpec load_tune(const std::string& path) {
  const YAML::Node root = read_yaml(path);
  if (!root.IsMap()) throw InputError("a tune file must be a mapping", path);
  check_keys(root, path, "tune",
             {"tune", "title", "out", "report", "figures", "intro", "seed", "optimiser", "penalty", "defaults", "parameters",
              "scenarios", "metrics", "objective", "constraints", "budget", "stages", "compare",
              "experiments"});
  TuneSpec spec;
  spec.path = path;
  spec.name = root["tune"] ? text(root["tune"], path, "tune") : fs::path(path).stem().string();
  spec.title = root["title"] ? text(root["title"], path, "title") : spec.name;
  spec.out_dir = root["out"] ? text(root["out"], path, "out") : "runs/tune/" + spec.name;
  spec.report = root["report"] ? text(root["report"], path, "report") : spec.out_dir + "/REPORT.md";
  spec.figures_dir =
      root["figures"] ? text(root["figures"], path, "figures") : spec.out_dir + "/figures";
  if (root["intro"]) spec.intro = text(root["intro"], path, "intro");
  if (YAML::Node s = root["seed"]) spec.seed = static_cast<unsigned>(number(s, path, "seed"));
  if (YAML::Node o = root["optimiser"]) optimiser(o, path, spec);
  if (YAML::Node p = root["penalty"]) {
    check_keys(p, path, "penalty", {"weight", "failed"});
    if (p["weight"]) spec.penalty = number(p["weight"], path, "penalty weight");
    if (p["failed"]) spec.failed = number(p["failed"], path, "penalty failed");
  }
  const YAML::Node ps = root["parameters"];
  if (!ps || !ps.IsSequence() || ps.size() == 0)
    throw InputError("'parameters' must be a non-empty list", at(ps ? ps : root, path));
  for (const auto& p : ps) {
    spec.parameters.push_back(parameter(p, path));
    for (std::size_t i = 0; i + 1 < spec.parameters.size(); ++i)
      if (spec.parameters[i].path == spec.parameters.back().path)
        throw InputError(fmt::format("duplicate parameter '{}'", spec.parameters[i].path),
                         at(p, path));
  }
  std::vector<Override> defaults;
  std::string default_diagram;
  if (YAML::Node d = root["defaults"]) {
    check_keys(d, path, "defaults", {"diagram", "set"});
    defaults = overrides(d["set"], path);
    if (d["diagram"]) default_diagram = text(d["diagram"], path, "defaults.diagram");
  }
  const YAML::Node ss = root["scenarios"];
  if (!ss || !ss.IsSequence() || ss.size() == 0)
    throw InputError("'scenarios' must be a non-empty list", at(ss ? ss : root, path));
  std::set<std::string> names;
  for (const auto& s : ss) {
    spec.scenarios.push_back(scenario(s, path, default_diagram, defaults));
    if (!names.insert(spec.scenarios.back().name).second)
      throw InputError(fmt::format("duplicate scenario '{}'", spec.scenarios.back().name),
                       spec.scenarios.back().where);
  }
  const YAML::Node ms = root["metrics"];
  if (!ms || !ms.IsSequence() || ms.size() == 0)
    throw InputError("'metrics' must be a non-empty list", at(ms ? ms : root, path));
  for (const auto& m : ms) spec.metrics.push_back(parse_metric(m, path));
  if (YAML::Node c = root["compare"]) spec.compare = panels(c, path);
  if (YAML::Node e = root["experiments"]) experiments(e, path, spec);
  TuneStage defaults_stage;
  defaults_stage.name = spec.name;
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) defaults_stage.parameters.push_back(i);
  for (std::size_t i = 0; i < spec.scenarios.size(); ++i) defaults_stage.scenarios.push_back(i);
  if (YAML::Node o = root["objective"]) defaults_stage.objective = objective(o, path, spec);
  if (YAML::Node c = root["constraints"]) defaults_stage.constraints = constraints(c, path, spec);
  if (YAML::Node b = root["budget"]) defaults_stage.budget = budget(b, path);
  if (YAML::Node st = root["stages"]) {
    if (!st.IsSequence() || st.size() == 0)
      throw InputError("'stages' must be a non-empty list", at(st, path));
    for (const auto& s : st) spec.stages.push_back(stage(s, path, spec, defaults_stage));
  } else {
    spec.stages.push_back(defaults_stage);
  }
  for (const auto& st : spec.stages) {
    if (st.objective.empty())
      throw InputError(fmt::format("stage '{}' has no objective (give 'objective')", st.name),
                       st.where.empty() ? path : st.where);
    if (st.budget.evaluations == 0 && st.budget.seconds <= 0)
      throw InputError(fmt::format("stage '{}' has no budget (give 'budget')", st.name),
                       st.where.empty() ? path : st.where);
    check_stage_scenarios(st, spec);
  }
  return spec;
}

}  // namespace aidrive
