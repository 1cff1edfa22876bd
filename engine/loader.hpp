// Diagram files (YAML) -> a built Diagram plus its time, log and plot sections.
// The only part of the engine that knows YAML.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "engine/diagram.hpp"
#include "engine/errors.hpp"
#include "engine/registry.hpp"
#include "engine/simulator.hpp"

namespace aidrive {

/// `--set key=value`: key is "block.param", "time.duration", "log.rate" or
/// "params.name"; value is YAML (a scalar, or a flow list such as [0.2,0,0.4]).
struct Override {
  std::string key, value;
};
Override parse_override(const std::string& text);  ///< throws InputError

/// One figure panel: the signals drawn together.
struct PlotPanel {
  std::string title;
  std::vector<std::string> signals;
  std::string x;  ///< one element ("b.port[i]") drawn along the x axis; empty = time
  double ymin = std::numeric_limits<double>::quiet_NaN();  ///< `range: [lo, hi]`; NaN = automatic
  double ymax = std::numeric_limits<double>::quiet_NaN();
  bool log_y = false;  ///< `scale: log`: a logarithmic y axis
};

struct LoadedDiagram {
  std::string name;  ///< the file's `diagram:` name
  std::string path;  ///< file it came from ("<string>" otherwise)
  SimOptions time;
  LogSpec log;
  std::vector<PlotPanel> plot;
  std::unique_ptr<Diagram> diagram;
  /// The diagram after includes and overrides, as YAML that loads again to the
  /// same diagram (every section but a run record's `record:`).
  std::string resolved;
  /// Every noise seed: "block.param" -> its value (given, or the block's default).
  std::vector<std::pair<std::string, std::string>> seeds;
  /// Every noise level: "block.param" of each parameter whose name contains "noise"
  /// (given or left to the block's default), e.g. "plant.gyro_noise". Analyses that
  /// need a deterministic run set them to 0.
  std::vector<std::string> noise_params;
};

/// A YAML syntax error (yaml-cpp's message at 0-based line, column of `text`)
/// as an InputError at file:line:col; a tab in the indentation, which YAML
/// forbids, is named as such with its own line and column.
InputError yaml_syntax_error(const std::string& text, const std::string& file,
                             const std::string& msg, int line, int column);

LoadedDiagram load_diagram_file(const std::string& path, const Registry& registry,
                                const std::vector<Override>& overrides = {});
LoadedDiagram load_diagram_string(const std::string& yaml, const Registry& registry,
                                  const std::vector<Override>& overrides = {},
                                  const std::string& path = "<string>");

}  // namespace aidrive
