// Figures from logs, drawn by gnuplot (one panel per signal group), as PNG,
// SVG or PDF by the figure file's extension.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/loader.hpp"

namespace aidrive {

/// gnuplot is not installed (or AIDRIVE_GNUPLOT names no program): a run skips
/// its figure with a warning instead of failing.
class PlotterMissing : public RuntimeError {
 public:
  using RuntimeError::RuntimeError;
};

/// The gnuplot terminal that writes `figure_path`: pngcairo (.png), svg (.svg)
/// or pdfcairo (.pdf). Throws InputError for any other extension.
std::string terminal_for(const std::string& figure_path);

/// The gnuplot program: $AIDRIVE_GNUPLOT if set, else `gnuplot` on the PATH.
/// Throws PlotterMissing when there is none.
std::string gnuplot_program();

/// Runs `script` (a complete gnuplot script that sets its terminal and output)
/// through gnuplot_program() and checks that it wrote `figure_path`. Throws
/// PlotterMissing without gnuplot, RuntimeError when gnuplot fails.
void run_gnuplot(const std::string& script, const std::string& figure_path);

/// Draws `panels` from the CSV log at `log_path` into `png_path` (a .png, .svg
/// or .pdf file). A panel's signal "b.port" draws every element b.port[i];
/// "b.port[i]" draws one. Throws InputError for unknown signals or an unknown
/// extension, PlotterMissing without gnuplot, RuntimeError when gnuplot fails.
/// Long logs are decimated for drawing: of each of `max_columns` slices of
/// time, only the minimum and maximum samples are drawn, so no spike is lost
/// (0 draws every sample; the default is about one slice per pixel column).
void plot_log(const std::string& log_path, const std::vector<PlotPanel>& panels,
              const std::string& png_path, const std::string& title = {},
              int max_columns = 1000);

/// The samples of (t, y) that a min/max decimation to `columns` slices of time
/// keeps, in order: the first and last sample and each slice's minimum and
/// maximum (every sample when there are few). NaNs are never a slice's extreme.
std::vector<std::size_t> decimate_min_max(const std::vector<double>& t,
                                          const std::vector<double>& y, int columns);

/// A panel of a comparison figure; ymin/ymax fix its y range (NaN = automatic),
/// so that one diverging run does not flatten the others.
struct ComparePanel {
  std::string title;
  std::vector<std::string> signals;
  double ymin = std::numeric_limits<double>::quiet_NaN();
  double ymax = std::numeric_limits<double>::quiet_NaN();
  bool log_y = false;  ///< logarithmic y axis
};

/// Draws the same panels for several runs into one figure: every signal of a
/// panel is drawn once per run, labelled with the run's name. `runs` holds
/// (name, CSV log path) pairs. Throws like plot_log.
void plot_compare(const std::vector<std::pair<std::string, std::string>>& runs,
                  const std::vector<ComparePanel>& panels, const std::string& png_path,
                  const std::string& title = {}, int max_columns = 1000);

}  // namespace aidrive
