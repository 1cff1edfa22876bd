#include "analysis/fit_report.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "analysis/plot.hpp"
#include "engine/csv_log.hpp"
#include "engine/errors.hpp"

namespace aidrive {

namespace fs = std::filesystem;

namespace {

// A recorded column's name as a log column's port: letters, digits and single '_'.
std::string port_name(const std::string& column) {
  std::string out;
  for (char c : column) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c));
    if (ok || (!out.empty() && out.back() != '_')) out += ok ? c : '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? "column" : out;
}

// One recording at the fitted values: its scores, its CSV and figure.
void report_run(const FitModel& model, std::size_t r, const std::vector<double>& p, bool figures,
                FitResult& result) {
  const auto& spec = model.spec();
  const FitRun& run = model.runs()[r];
  const std::string dir = result.out + "/" + run.recording->name;
  fs::create_directories(dir);
  MemoryLog log;
  try {
    log = model.simulate(r, p);
  } catch (const RuntimeError& e) {
    result.warnings.push_back(fmt::format("recording '{}' fails at the fitted values: {}",
                                          run.recording->name, e.what()));
    return;
  }
  std::vector<std::string> columns;
  std::vector<PlotPanel> panels;
  PlotPanel residual_panel{"residual: simulated - recorded", {}, {}};
  std::map<std::string, int> used;
  for (std::size_t c = 0; c < spec.compare.size(); ++c) {
    std::string port = port_name(spec.compare[c].column);
    if (used[port]++) port += fmt::format("_{}", c);
    port += "[0]";  // a log column is an element of a port
    columns.push_back("simulated." + port);
    columns.push_back("recorded." + port);
    columns.push_back("residual." + port);
    panels.push_back({fmt::format("{} against recorded {}", spec.compare[c].signal,
                                  spec.compare[c].column),
                      {"simulated." + port, "recorded." + port},
                      {}});
    residual_panel.signals.push_back("residual." + port);
  }
  panels.push_back(residual_panel);
  // Rows: the log times any signal compares at; a signal without a sample there is empty.
  std::map<std::size_t, std::vector<double>> rows;
  const double nan = std::nan("");
  for (std::size_t c = 0; c < spec.compare.size(); ++c) {
    const auto& sim = log.column(spec.compare[c].signal);
    FitScore score{run.recording->name, spec.compare[c].signal, spec.compare[c].column,
                   run.recording->validation, 0, 0, 0};
    std::vector<double> s, y;
    for (std::size_t i = 0; i < run.targets[c].size(); ++i) {
      const auto& t = run.targets[c][i];
      if (t.row >= sim.size()) continue;
      const double value = model.recorded(r, c, i, p);  // at the fitted delay
      auto& row = rows.try_emplace(t.row, 3 * spec.compare.size(), nan).first->second;
      row[3 * c] = sim[t.row];
      row[3 * c + 1] = value;
      row[3 * c + 2] = sim[t.row] - value;
      s.push_back(sim[t.row]);
      y.push_back(value);
    }
    score.samples = s.size();
    score.r2 = r_squared(s, y);
    double ss = 0;
    for (std::size_t i = 0; i < s.size(); ++i) ss += (s[i] - y[i]) * (s[i] - y[i]);
    score.rms = s.empty() ? nan : std::sqrt(ss / static_cast<double>(s.size()));
    result.scores.push_back(score);
  }
  {
    CsvLog csv(dir + "/fit.csv");
    csv.header(columns);
    for (const auto& [row, values] : rows) csv.row(log.t()[row], values);
  }
  if (!figures) return;
  try {
    plot_log(dir + "/fit.csv", panels, dir + "/fit.png",
             fmt::format("fit '{}': recording {}{}", spec.name, run.recording->name,
                         run.recording->validation ? " (held out)" : ""));
  } catch (const PlotterMissing& e) {
    result.warnings.push_back(std::string("figures skipped: ") + e.what());
  }
}

// overlay.yaml: per block, the fitted values over the block's own include.
void write_overlay(const FitModel& model, const std::vector<double>& p, const FitResult& result) {
  const auto& spec = model.spec();
  const YAML::Node diagram = YAML::LoadFile(spec.diagram);
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> blocks;
  for (const auto& o : model.parameter_overrides(p)) {
    const auto dot = o.key.find('.');
    blocks[o.key.substr(0, dot)].emplace_back(o.key.substr(dot + 1), o.value);
  }
  for (const auto& [block, values] : blocks) {
    const std::string file =
        result.out + (blocks.size() == 1 ? "/overlay.yaml" : "/overlay-" + block + ".yaml");
    std::ofstream f(file);
    f << "# Fitted by `aidrive fit " << spec.path << "` (see fit.yaml beside this file for the\n"
      << "# uncertainties). Use it as the block's include"
      << (block == "params" ? " (here: the diagram's params)" : "") << ".\n";
    const YAML::Node b = diagram["blocks"] ? diagram["blocks"][block] : YAML::Node();
    if (b && b["include"]) {
      // Relative to the diagram where it resolves there (the overlay lives elsewhere), else
      // as written (found in the repository's diagrams/ from anywhere).
      std::string inc = b["include"].Scalar();
      const fs::path beside = fs::path(spec.diagram).parent_path() / inc;
      if (fs::exists(beside)) inc = fs::absolute(beside).lexically_normal().string();
      f << "include: " << inc << "\n";
    }
    for (const auto& [key, value] : values) f << key << ": " << value << "\n";
    if (!f) throw RuntimeError(fmt::format("cannot write '{}'", file));
  }
}

void write_report(const FitModel& model, const std::vector<double>& p, const FitResult& r) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "fit" << YAML::Value << model.spec().name;
  e << YAML::Key << "file" << YAML::Value << model.spec().path;
  e << YAML::Key << "termination" << YAML::Value << r.termination;
  e << YAML::Key << "iterations" << YAML::Value << r.iterations;
  e << YAML::Key << "cost_start" << YAML::Value << r.cost_start;
  e << YAML::Key << "cost" << YAML::Value << r.cost;
  e << YAML::Key << "residuals" << YAML::Value << r.residuals;
  e << YAML::Key << "residual_sigma" << YAML::Value << r.residual_sigma;
  e << YAML::Key << "parameters" << YAML::Value << YAML::BeginSeq;
  for (const auto& est : r.estimates) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << est.name
      << YAML::Key << "value" << YAML::Value << est.value << YAML::Key << "sigma" << YAML::Value
      << est.sigma << YAML::Key << "start" << YAML::Value << est.start << YAML::Key
      << "identified" << YAML::Value << est.identified << YAML::Key << "at_bound" << YAML::Value
      << est.at_bound;
    if (!est.note.empty()) e << YAML::Key << "note" << YAML::Value << est.note;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "signals" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : r.scores)
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "recording" << YAML::Value << s.recording
      << YAML::Key << "signal" << YAML::Value << s.signal << YAML::Key << "column" << YAML::Value
      << s.column << YAML::Key << "held_out" << YAML::Value << s.validation << YAML::Key
      << "samples" << YAML::Value << s.samples << YAML::Key << "r2" << YAML::Value << s.r2
      << YAML::Key << "rms" << YAML::Value << s.rms << YAML::EndMap;
  e << YAML::EndSeq;
  e << YAML::Key << "set" << YAML::Value << YAML::BeginSeq;
  for (const auto& o : model.parameter_overrides(p)) e << (o.key + "=" + o.value);
  e << YAML::EndSeq;
  e << YAML::Key << "singular_values" << YAML::Value << YAML::Flow << r.singular_values;
  e << YAML::Key << "warnings" << YAML::Value << YAML::BeginSeq;
  for (const auto& w : r.warnings) e << w;
  e << YAML::EndSeq << YAML::EndMap;
  std::ofstream f(r.out + "/fit.yaml");
  f << "# aidrive fit: estimates with standard uncertainties (docs/fitting.md)\n"
    << e.c_str() << "\n";
  if (!f) throw RuntimeError(fmt::format("cannot write '{}/fit.yaml'", r.out));
}

}  // namespace

double r_squared(const std::vector<double>& s, const std::vector<double>& y) {
  if (y.empty()) return std::nan("");
  double mean = 0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  double res = 0, tot = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    res += (s[i] - y[i]) * (s[i] - y[i]);
    tot += (y[i] - mean) * (y[i] - mean);
  }
  return tot > 0 ? 1.0 - res / tot : std::nan("");
}

void write_fit_outputs(const FitModel& model, const std::vector<double>& p, bool figures,
                       FitResult& result) {
  for (std::size_t r = 0; r < model.runs().size(); ++r) report_run(model, r, p, figures, result);
  write_overlay(model, p, result);
  write_report(model, p, result);
}

}  // namespace aidrive
