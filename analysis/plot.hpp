// Figures from logs, drawn by gnuplot (PNG, one panel per signal group).
#pragma once

#include <string>
#include <vector>

#include "engine/loader.hpp"

namespace aidrive {

/// Draws `panels` from the CSV log at `log_path` into `png_path`. A panel's
/// signal "b.port" draws every element b.port[i]; "b.port[i]" draws one.
/// Throws InputError for unknown signals, RuntimeError when gnuplot fails.
void plot_log(const std::string& log_path, const std::vector<PlotPanel>& panels,
              const std::string& png_path, const std::string& title = {});

}  // namespace aidrive
