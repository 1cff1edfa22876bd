#include "analysis/plot.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/errors.hpp"

namespace aidrive {

namespace {

std::vector<std::string> read_header(const std::string& log_path) {
  std::ifstream in(log_path);
  if (!in) throw InputError(fmt::format("cannot open log '{}'", log_path));
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> cols;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) cols.push_back(cell);
  if (cols.empty() || cols[0] != "t")
    throw InputError(
        fmt::format("'{}' is not an aidrive log (first column must be 't')", log_path));
  return cols;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

void plot_log(const std::string& log_path, const std::vector<PlotPanel>& panels,
              const std::string& png_path, const std::string& title) {
  if (panels.empty()) throw InputError("nothing to plot: give at least one signal");
  auto cols = read_header(log_path);
  std::string script = fmt::format(
      "set terminal pngcairo size 1100,{} noenhanced font ',10'\n"
      "set output \"{}\"\nset datafile separator ','\nset grid\nset key outside right top\n"
      "set lmargin at screen 0.07\nset rmargin at screen 0.78\n"
      "set multiplot layout {},1{}\n",
      std::max(300, 260 * static_cast<int>(panels.size())), png_path, panels.size(),
      title.empty() ? "" : fmt::format(" title \"{}\"", title));
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const auto& panel = panels[k];
    std::vector<std::pair<int, std::string>> lines;
    for (const auto& sig : panel.signals) {
      bool whole = sig.find('[') == std::string::npos;
      std::size_t before = lines.size();
      for (std::size_t c = 1; c < cols.size(); ++c)
        if (whole ? cols[c].rfind(sig + "[", 0) == 0 : cols[c] == sig)
          lines.push_back({static_cast<int>(c) + 1, cols[c]});
      if (lines.size() == before)
        throw InputError(fmt::format("signal '{}' is not in log '{}'", sig, log_path));
    }
    std::string panel_title =
        panel.title.empty() ? fmt::format("{}", fmt::join(panel.signals, ", ")) : panel.title;
    script += fmt::format("set title \"{}\"\n", escape(panel_title));
    script += k + 1 == panels.size() ? "set xlabel \"t [s]\"\n" : "unset xlabel\n";
    script += "plot ";
    for (std::size_t i = 0; i < lines.size(); ++i)
      script += fmt::format("{}\"{}\" every ::1 using 1:{} with lines lw 1.5 title \"{}\"",
                            i ? ", " : "", log_path, lines[i].first, lines[i].second);
    script += "\n";
  }
  script += "unset multiplot\n";

  std::FILE* gp = popen("gnuplot 2>&1", "w");
  if (!gp) throw RuntimeError("cannot start gnuplot (install gnuplot-nox)");
  std::fwrite(script.data(), 1, script.size(), gp);
  int rc = pclose(gp);
  if (rc != 0)
    throw RuntimeError(
        fmt::format("gnuplot failed (exit status {}) drawing '{}'; is gnuplot-nox "
                    "installed?",
                    rc, png_path));
  if (!std::filesystem::exists(png_path))
    throw RuntimeError(fmt::format("gnuplot wrote no figure to '{}'", png_path));
}

}  // namespace aidrive
