// A fit file (YAML, strict: an unknown key is an error at its file:line:col), read by
// `aidrive fit FILE`: a diagram, the recordings to compare it with, which recorded
// columns drive which of its blocks, which of its signals are compared with which
// recorded columns, and the parameters to estimate (docs/fitting.md).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "engine/loader.hpp"

namespace aidrive {

/// A block of the diagram replaced by recorded columns (a `samples` block).
struct FitInput {
  std::string block;
  std::vector<std::string> columns;  ///< one per element of the block's output
  bool hold = false;                 ///< zero-order hold instead of linear interpolation
  std::string where;
};

/// A diagram signal compared with a recorded column on the simulation's log times.
struct FitSignal {
  std::string signal;  ///< "block.port[i]"
  std::string column;  ///< recorded column
  double weight = 1.0;
  double from = -std::numeric_limits<double>::infinity();  ///< window, simulation time (s)
  double to = std::numeric_limits<double>::infinity();
  std::string where;
};

/// A parameter to estimate: "block.param", "block.param[i]" or "params.name".
struct FitParameter {
  std::string name;
  double start = std::numeric_limits<double>::quiet_NaN();  ///< NaN: the diagram's value
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double scale = std::numeric_limits<double>::quiet_NaN();  ///< NaN: |start| (1 if 0)
  std::string where;
};

struct FitRecording {
  std::string name, file;     ///< file: CSV with a header row
  std::string time = "t";     ///< the time column (s)
  double offset = 0.0;        ///< s after the first row at which the simulation's t = 0 lies
  /// The compared columns' lag behind the inputs (s): a compared row at t_rec is
  /// compared with the simulation at t_rec - t_first - offset - delay.
  double delay = 0.0;
  bool fit_delay = false;     ///< estimate `delay` (start) within [delay_lower, delay_upper]
  double delay_lower = 0.0, delay_upper = 0.0;
  double delay_scale = std::numeric_limits<double>::quiet_NaN();  ///< NaN: the bounds' width / 10
  double duration = std::numeric_limits<double>::quiet_NaN();  ///< NaN: to the last row
  bool validation = false;    ///< held out: not fitted, only predicted
  std::vector<Override> overrides;
  std::string where;
};

struct FitSpec {
  std::string name, path, diagram, out;
  std::vector<Override> overrides;  ///< applied to every recording's run, before its own
  double rate = std::numeric_limits<double>::quiet_NaN();  ///< log rate (Hz); NaN: the diagram's
  std::vector<FitRecording> recordings;
  std::vector<FitInput> inputs;
  std::vector<FitSignal> compare;
  std::vector<FitParameter> parameters;
  int max_iterations = 30;
  double step = 1e-3;       ///< finite-difference step, relative, on the scaled parameters
  bool central = false;     ///< central instead of forward differences
  bool keep_noise = false;  ///< false: every sensor noise of the diagram set to 0
};

/// Reads a fit file; paths inside are relative to the fit file's folder.
FitSpec load_fit(const std::string& path);

}  // namespace aidrive
