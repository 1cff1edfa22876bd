#include "analysis/fit_model.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "engine/errors.hpp"
#include "engine/loader.hpp"
#include "engine/simulator.hpp"

namespace aidrive {

namespace {

// "plant.mu_kinetic[1]" -> ("plant.mu_kinetic", 1); "plant.mass" -> ("plant.mass", -1).
std::pair<std::string, int> split_index(const std::string& name) {
  const auto open = name.find('[');
  if (open == std::string::npos || name.back() != ']') return {name, -1};
  return {name.substr(0, open), std::stoi(name.substr(open + 1, name.size() - open - 2))};
}

// The node a parameter name refers to in a diagram tree (null when absent).
YAML::Node node_of(const YAML::Node& root, const std::string& key) {
  const auto dot = key.find('.');
  const std::string head = key.substr(0, dot), tail = key.substr(dot + 1);
  if (head == "params") return root["params"] ? root["params"][tail] : YAML::Node();
  return root["blocks"] && root["blocks"][head] ? root["blocks"][head][tail] : YAML::Node();
}

std::string number_text(double x) { return fmt::format("{:.17g}", x); }

std::string list_text(const std::vector<double>& v) {
  std::vector<std::string> items;
  for (double x : v) items.push_back(number_text(x));
  return fmt::format("[{}]", fmt::join(items, ", "));
}

// The `samples` block that plays `input`'s columns: the rows where all of them have a value.
YAML::Node samples_block(const FitInput& input, const FitRecording& rec,
                         const RecordedTable& table) {
  std::vector<Series> cols;
  for (const auto& c : input.columns) cols.push_back(table.series(rec.time, c, rec.offset, input.where));
  std::vector<std::string> times, rows;
  for (std::size_t k = 0; k < cols[0].t.size(); ++k) {
    const double t = cols[0].t[k];
    std::vector<double> row{cols[0].v[k]};
    for (std::size_t j = 1; j < cols.size(); ++j) {
      const auto it = std::lower_bound(cols[j].t.begin(), cols[j].t.end(), t);
      if (it == cols[j].t.end() || *it != t) break;
      row.push_back(cols[j].v[static_cast<std::size_t>(it - cols[j].t.begin())]);
    }
    if (row.size() != cols.size()) continue;
    times.push_back(number_text(t));
    rows.push_back(list_text(row));
  }
  if (times.empty())
    throw InputError(fmt::format("recording '{}': no row has every column of input '{}'",
                                 rec.file, input.block),
                     input.where);
  return YAML::Load(fmt::format("{{type: samples, hold: {}, times: [{}], values: [{}]}}",
                                input.hold ? "true" : "false", fmt::join(times, ", "),
                                fmt::join(rows, ", ")));
}

}  // namespace

FitModel::FitModel(const FitSpec& spec, const Registry& registry)
    : spec_(spec), registry_(registry) {
  // The diagram as written, with the fit's overrides: errors point at its own lines.
  const LoadedDiagram base = load_diagram_file(spec.diagram, registry, spec.overrides);
  read_base_values(base.resolved);
  add_delay_parameters();
  for (const auto& rec : spec.recordings) {
    const RecordedTable table = read_recorded_table(rec.file);
    runs_.push_back(prepare(rec, table, base.noise_params));
    choose_targets(runs_.back(), table);
  }
}

void FitModel::read_base_values(const std::string& resolved) {
  const YAML::Node root = YAML::Load(resolved);
  for (const auto& p : spec_.parameters) {
    const auto [key, index] = split_index(p.name);
    const YAML::Node n = node_of(root, key);
    double value = p.start;
    if (index >= 0) {
      if (!n || !n.IsSequence() || index >= static_cast<int>(n.size()))
        throw InputError(fmt::format("parameter '{}': the diagram has no list '{}' with an "
                                     "element {}",
                                     p.name, key, index),
                         p.where);
      auto it = std::find_if(vectors_.begin(), vectors_.end(),
                             [&k = key](const auto& v) { return v.first == k; });
      if (it == vectors_.end()) {
        vectors_.emplace_back(key, n.as<std::vector<double>>());
        it = vectors_.end() - 1;
      }
      if (std::isnan(value)) value = it->second[static_cast<std::size_t>(index)];
    } else if (std::isnan(value)) {
      if (!n || !n.IsScalar())
        throw InputError(fmt::format("parameter '{}': the diagram gives it no number; give a "
                                     "start",
                                     p.name),
                         p.where);
      value = n.as<double>();
    }
    if (value < p.lower || value > p.upper)
      throw InputError(fmt::format("parameter '{}': start {} is outside its bounds [{}, {}]",
                                   p.name, value, p.lower, p.upper),
                       p.where);
    names_.push_back(p.name);
    start_.push_back(value);
    scale_.push_back(!std::isnan(p.scale) ? p.scale : value != 0 ? std::abs(value) : 1.0);
    lower_.push_back(p.lower);
    upper_.push_back(p.upper);
  }
}

void FitModel::add_delay_parameters() {
  for (const auto& rec : spec_.recordings) {
    if (!rec.fit_delay) continue;
    names_.push_back(rec.name + ".delay");
    start_.push_back(rec.delay);
    // A delay's typical size is its range, not its start (often 0).
    scale_.push_back(!std::isnan(rec.delay_scale) ? rec.delay_scale
                                                  : (rec.delay_upper - rec.delay_lower) / 10.0);
    lower_.push_back(rec.delay_lower);
    upper_.push_back(rec.delay_upper);
  }
}

FitRun FitModel::prepare(const FitRecording& rec, const RecordedTable& table,
                         const std::vector<std::string>& noise) {
  FitRun run;
  run.recording = &rec;
  if (rec.fit_delay)
    run.delay_parameter = std::find(names_.begin(), names_.end(), rec.name + ".delay") - names_.begin();
  YAML::Node root = YAML::LoadFile(spec_.diagram);
  for (const auto& in : spec_.inputs) {
    if (!root["blocks"][in.block])
      throw InputError(fmt::format("input: the diagram has no block '{}'", in.block), in.where);
    root["blocks"][in.block] = samples_block(in, rec, table);
  }
  run.diagram = YAML::Dump(root);
  run.overrides = spec_.overrides;
  run.overrides.insert(run.overrides.end(), rec.overrides.begin(), rec.overrides.end());
  const Series clock = table.series(rec.time, rec.time, rec.offset, rec.where);
  const double duration = std::isnan(rec.duration) ? clock.t.back() : rec.duration;
  if (!(duration > 0))
    throw InputError(fmt::format("recording '{}' ends before the simulation starts (offset {} s)",
                                 rec.file, rec.offset),
                     rec.where);
  run.overrides.push_back({"time.duration", number_text(duration)});
  std::vector<std::string> signals;
  for (const auto& c : spec_.compare) signals.push_back("\"" + c.signal + "\"");  // [i] in flow
  run.overrides.push_back({"log.signals", fmt::format("[{}]", fmt::join(signals, ", "))});
  if (!std::isnan(spec_.rate)) run.overrides.push_back({"log.rate", number_text(spec_.rate)});
  if (!spec_.keep_noise)
    for (const auto& n : noise) run.overrides.push_back({n, "0"});
  return run;
}

void FitModel::choose_targets(FitRun& r, const RecordedTable& table) {
  MemoryLog log;
  try {
    log = simulate(runs_.size() - 1, start_);
  } catch (const RuntimeError& e) {
    throw InputError(fmt::format("recording '{}': the diagram fails at the start values: {}",
                                 r.recording->name, e.what()),
                     r.recording->where);
  }
  for (const auto& c : spec_.compare) {
    if (std::find(log.columns().begin(), log.columns().end(), c.signal) == log.columns().end())
      throw InputError(fmt::format("signal '{}' is not a column of the log (name one element, "
                                   "block.port[i])",
                                   c.signal),
                       c.where);
    // A fixed delay shifts the column once; a fitted one is added at every evaluation,
    // on the natural cubic spline through the column (smooth in the delay), at the rows
    // that have a recorded sample for every delay within its bounds.
    const FitRecording& rec = *r.recording;
    Series s = table.series(rec.time, c.column, rec.offset + (rec.fit_delay ? 0.0 : rec.delay),
                            c.where);
    const double lo = rec.fit_delay ? rec.delay_lower : 0.0, hi = rec.fit_delay ? rec.delay_upper : 0.0;
    if (rec.fit_delay) s.make_smooth();
    r.targets.emplace_back();
    for (std::size_t i = 0; i < log.rows(); ++i) {
      const double t = log.t()[i];
      if (t < c.from || t > c.to || t + lo < s.t.front() || t + hi > s.t.back()) continue;
      const double v = rec.fit_delay ? s.smooth_at(t + rec.delay) : s.at(t);
      if (std::isfinite(v)) r.targets.back().push_back({i, t, v});
    }
    r.recorded.push_back(std::move(s));
    r.residuals += r.targets.back().size();
    if (r.targets.back().empty())
      throw InputError(fmt::format("recording '{}': no sample of '{}' inside the window",
                                   r.recording->name, c.column),
                       c.where);
  }
}

double FitModel::recorded(std::size_t r, std::size_t c, std::size_t i,
                          const std::vector<double>& p) const {
  const FitRun& run = runs_[r];
  const auto& target = run.targets[c][i];
  if (run.delay_parameter < 0) return target.value;
  return run.recorded[c].smooth_at(target.t + p[static_cast<std::size_t>(run.delay_parameter)]);
}

std::vector<Override> FitModel::parameter_overrides(const std::vector<double>& p) const {
  std::vector<Override> out;
  auto vectors = vectors_;
  for (std::size_t j = 0; j < spec_.parameters.size(); ++j) {  // the delays are no overrides
    const auto [key, index] = split_index(spec_.parameters[j].name);
    if (index < 0) {
      out.push_back({key, number_text(p[j])});
      continue;
    }
    for (auto& [k, v] : vectors)
      if (k == key) v[static_cast<std::size_t>(index)] = p[j];
  }
  for (const auto& [k, v] : vectors) out.push_back({k, list_text(v)});
  return out;
}

MemoryLog FitModel::simulate(std::size_t r, const std::vector<double>& p) const {
  const FitRun& run = runs_[r];
  auto overrides = run.overrides;
  for (auto& o : parameter_overrides(p)) overrides.push_back(std::move(o));
  LoadedDiagram d = load_diagram_string(run.diagram, registry_, overrides, spec_.diagram);
  MemoryLog log;
  Simulator sim(*d.diagram, d.time);
  sim.set_log(&log, d.log);
  sim.run();
  return log;
}

bool FitModel::residuals(std::size_t r, const std::vector<double>& p, double* out,
                         const std::string& kind) const {
  const FitRun& run = runs_[r];
  bool ok = true;
  double sse = 0;
  try {
    const MemoryLog log = simulate(r, p);
    std::size_t k = 0;
    for (std::size_t c = 0; c < spec_.compare.size() && ok; ++c) {
      const auto& col = log.column(spec_.compare[c].signal);
      const double w = std::sqrt(spec_.compare[c].weight);
      for (std::size_t i = 0; i < run.targets[c].size(); ++i) {
        const auto& target = run.targets[c][i];
        ok = ok && target.row < col.size() && std::abs(log.t()[target.row] - target.t) < 1e-9;
        if (!ok) break;
        out[k] = w * (col[target.row] - recorded(r, c, i, p));
        sse += out[k] * out[k];
        ++k;
      }
    }
    ok = ok && std::isfinite(sse);
  } catch (const std::exception&) {  // diverged, or a trial value a block rejects
    ok = false;
  }
  std::lock_guard lock(journal_mutex_);
  if (journal_.is_open()) {
    journal_ << ++evaluations_ << "," << kind << "," << csv_field(run.recording->name);
    for (double x : p) journal_ << "," << number_text(x);
    journal_ << "," << (ok ? number_text(sse) : "") << "," << (ok ? 1 : 0) << "\n";
  }
  return ok;
}

void FitModel::open_journal(const std::string& path) {
  journal_.open(path);
  if (!journal_) throw RuntimeError(fmt::format("cannot write the journal '{}'", path));
  journal_ << "evaluation,kind,recording";
  for (const auto& name : names_) journal_ << "," << csv_field(name);
  journal_ << ",sse,ok\n";
}

}  // namespace aidrive
