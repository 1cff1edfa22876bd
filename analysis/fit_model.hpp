// The simulated side of a fit: the diagram prepared once per recording (its input
// blocks replaced by `samples` blocks playing the recorded columns, its duration
// the recording's, its log the compared signals at the fit's rate, its sensor
// noise off), the parameters written as overrides, and the weighted residuals
// sqrt(w) (simulated - recorded) on the log times inside each signal's window,
// the recorded column interpolated linearly onto them.
#pragma once

#include <cstddef>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

#include "analysis/fit_data.hpp"
#include "analysis/fit_spec.hpp"
#include "engine/csv_log.hpp"
#include "engine/registry.hpp"

namespace aidrive {

/// One recording ready to simulate.
struct FitRun {
  const FitRecording* recording = nullptr;
  std::string diagram;              ///< the diagram's YAML with the input blocks replaced
  std::vector<Override> overrides;  ///< before the parameters'
  /// Per compared signal: the log rows inside its window and the recorded value there.
  struct Target {
    std::size_t row;
    double t, value;
  };
  std::vector<std::vector<Target>> targets;
  /// Per compared signal: the recorded column (smooth when the delay is fitted).
  std::vector<Series> recorded;
  /// The index of this recording's fitted delay among the parameters; -1: fixed.
  std::ptrdiff_t delay_parameter = -1;
  std::size_t residuals = 0;
};

class FitModel {
 public:
  /// Loads the diagram and the recordings and runs each recording once at the start
  /// values (which fixes the log rows compared). Throws InputError for anything wrong.
  FitModel(const FitSpec& spec, const Registry& registry);

  const FitSpec& spec() const { return spec_; }
  const std::vector<FitRun>& runs() const { return runs_; }
  /// The parameters: the fit file's, then each fitted delay ("<recording>.delay").
  std::size_t size() const { return names_.size(); }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<double>& start() const { return start_; }
  const std::vector<double>& scale() const { return scale_; }
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  /// The recorded value that target `i` of signal c of run r is compared with at p
  /// (the column at the target's time plus the fitted delay, if any).
  double recorded(std::size_t r, std::size_t c, std::size_t i, const std::vector<double>& p) const;
  /// The --set overrides that give the parameters the values p.
  std::vector<Override> parameter_overrides(const std::vector<double>& p) const;
  /// Run r at p: its log. Throws RuntimeError when the simulation fails.
  MemoryLog simulate(std::size_t r, const std::vector<double>& p) const;
  /// Run r's residuals at p into out[0, runs()[r].residuals); false when the run fails.
  /// Each call is a line of the journal (`kind`: point, jacobian or final).
  bool residuals(std::size_t r, const std::vector<double>& p, double* out,
                 const std::string& kind) const;
  /// Journal of every evaluation (CSV); none until opened.
  void open_journal(const std::string& path);

 private:
  void read_base_values(const std::string& resolved);
  void add_delay_parameters();
  FitRun prepare(const FitRecording& rec, const RecordedTable& table,
                 const std::vector<std::string>& noise);
  void choose_targets(FitRun& run, const RecordedTable& table);

  const FitSpec& spec_;
  const Registry& registry_;
  std::vector<FitRun> runs_;
  std::vector<std::string> names_;
  std::vector<double> start_, scale_, lower_, upper_;
  /// "block.param" of an indexed parameter -> the vector it is an element of.
  std::vector<std::pair<std::string, std::vector<double>>> vectors_;
  mutable std::mutex journal_mutex_;
  mutable std::ofstream journal_;
  mutable long evaluations_ = 0;
};

}  // namespace aidrive
