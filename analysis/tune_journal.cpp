// The journal of `aidrive tune`: one CSV line per evaluation, flushed as it is
// written, so that an interrupted tune loses nothing and --resume replays it.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "analysis/tune.hpp"
#include "engine/csv_log.hpp"
#include "engine/errors.hpp"

namespace aidrive {

namespace fs = std::filesystem;

namespace {

std::string number_text(double v) { return std::isnan(v) ? "" : fmt::format("{:.17g}", v); }

// Every constraint label of every stage, in order, once.
std::vector<std::string> constraint_labels(const TuneSpec& spec) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const auto& st : spec.stages)
    for (const auto& c : st.constraints) {
      std::vector<std::string> scen = c.scenarios;
      if (scen.empty())
        for (std::size_t i : st.scenarios) scen.push_back(spec.scenarios[i].name);
      for (const auto& s : scen)
        for (bool upper : {false, true})
          if ((upper ? c.max : c.min) && seen.insert(constraint_label(c, s, upper)).second)
            out.push_back(constraint_label(c, s, upper));
    }
  return out;
}

std::vector<std::string> header(const TuneSpec& spec) {
  std::vector<std::string> h = {"stage", "index",     "phase",       "status",
                                "objective", "penalised", "wall_seconds"};
  for (const auto& p : spec.parameters) h.push_back("p:" + p.path);
  for (const auto& s : spec.scenarios)
    for (const auto& m : spec.metrics) h.push_back("m:" + s.name + ":" + m.name);
  for (const auto& l : constraint_labels(spec)) h.push_back("c:" + l);
  for (const auto& l : constraint_labels(spec)) h.push_back("v:" + l);
  h.push_back("error");
  return h;
}

// One CSV line into fields (RFC 4180 quotes); false when the line is cut (an open quote).
bool split_csv(const std::string& line, std::vector<std::string>& fields) {
  fields.assign(1, "");
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return !quoted;
}

double parse_number(const std::string& s) {
  return s.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(s);
}

std::string key_of(int stage, const std::vector<double>& values) {
  std::string k = std::to_string(stage);
  for (double v : values) k += "|" + number_text(v);
  return k;
}

}  // namespace

std::string journal_path(const TuneSpec& spec) { return spec.out_dir + "/journal.csv"; }

Journal::Journal(const TuneSpec& spec, bool resume)
    : columns_(header(spec)), path_(journal_path(spec)) {
  fs::create_directories(spec.out_dir);
  std::string expected;
  for (const auto& c : columns_) expected += (expected.empty() ? "" : ",") + csv_field(c);
  if (resume && fs::exists(path_)) {
    std::ifstream in(path_);
    std::string line;
    std::getline(in, line);
    if (line != expected)
      throw InputError(fmt::format("--resume: journal '{}' was written for other parameters, "
                                   "scenarios, metrics or constraints than the tune file's; "
                                   "remove it to start afresh",
                                   path_));
    std::vector<std::string> f;
    std::vector<std::string> good;  // the complete lines, to rewrite without a cut one
    while (std::getline(in, line)) {
      if (!split_csv(line, f) || f.size() != columns_.size()) break;  // cut by a kill
      good.push_back(line);
      Evaluation e;
      e.stage = std::stoi(f[0]);
      e.index = std::stoi(f[1]);
      e.phase = f[2];
      e.status = f[3];
      e.objective = parse_number(f[4]);
      e.penalised = parse_number(f[5]);
      e.wall_seconds = parse_number(f[6]);
      for (std::size_t c = 7; c < columns_.size() - 1; ++c) {
        if (f[c].empty()) continue;
        const std::string& name = columns_[c];
        const double v = parse_number(f[c]);
        if (name.rfind("p:", 0) == 0) e.values.push_back(v);
        if (name.rfind("m:", 0) == 0) e.metrics[name.substr(2)] = v;
        if (name.rfind("c:", 0) == 0) e.constraints[name.substr(2)] = v;
        if (name.rfind("v:", 0) == 0) e.violations[name.substr(2)] = v;
      }
      e.error = f.back();
      e.replayed = true;
      if (e.values.size() == spec.parameters.size()) known_[key_of(e.stage, e.values)] = e;
    }
    std::ofstream out(path_, std::ios::trunc);
    out << expected << "\n";
    for (const auto& l : good) out << l << "\n";
    return;
  }
  std::ofstream out(path_, std::ios::trunc);
  out << expected << "\n";
  if (!out) throw RuntimeError(fmt::format("cannot write the journal '{}'", path_));
}

std::optional<Evaluation> Journal::find(int stage, const std::vector<double>& values) const {
  const auto it = known_.find(key_of(stage, values));
  if (it == known_.end()) return std::nullopt;
  return it->second;
}

void Journal::write(const Evaluation& e) {
  std::ostringstream line;
  line << e.stage << "," << e.index << "," << e.phase << "," << e.status << ","
       << number_text(e.objective) << "," << number_text(e.penalised) << ","
       << number_text(e.wall_seconds);
  for (std::size_t c = 7; c < columns_.size() - 1; ++c) {
    const std::string& name = columns_[c];
    const std::string key = name.substr(2);
    line << ",";
    if (name.rfind("p:", 0) == 0) {
      line << number_text(e.values[c - 7]);
    } else {
      const auto& map = name[0] == 'm' ? e.metrics : name[0] == 'c' ? e.constraints : e.violations;
      if (const auto it = map.find(key); it != map.end()) line << number_text(it->second);
    }
  }
  std::string error = e.error;
  for (char& ch : error)
    if (ch == '\n' || ch == '\r') ch = ' ';
  line << "," << csv_field(error) << "\n";
  // One write per line, flushed: a kill leaves at most a cut last line, which
  // --resume drops.
  std::ofstream out(path_, std::ios::app);
  out << line.str() << std::flush;
  if (!out) throw RuntimeError(fmt::format("cannot write the journal '{}'", path_));
  Evaluation copy = e;
  copy.replayed = true;
  known_[key_of(e.stage, e.values)] = std::move(copy);
}

}  // namespace aidrive
