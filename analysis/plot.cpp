#include "analysis/plot.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <iterator>
#include <map>
#include <set>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/csv_log.hpp"
#include "engine/errors.hpp"
#include "engine/signal_ref.hpp"

namespace aidrive {

namespace {

// A log's column names, and what each holds when the log has its column table
// (engine/csv_log.hpp, columns_path).
struct LogHeader {
  std::vector<std::string> cols;
  std::map<std::string, LogColumn> info;
  // The legend of a column: "plant.truth: yaw rate [rad/s]" when the port labels
  // its elements (the signal reference stays, so a reader finds it in the log),
  // "plant.truth[2] [rad/s]" with a unit only, else the column's name.
  std::string legend(const std::string& col) const {
    auto it = info.find(col);
    if (it == info.end()) return col;
    const LogColumn& c = it->second;
    const std::string unit = c.unit.empty() ? "" : " [" + c.unit + "]";
    if (c.label.empty()) return col + unit;
    const auto ref = parse_signal_ref(col);
    return (ref ? ref->port : col) + ": " + c.label + unit;
  }
  std::string unit(const std::string& col) const {
    auto it = info.find(col);
    return it == info.end() ? "" : it->second.unit;
  }
};

LogHeader read_log_header(const std::string& log_path);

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

LogHeader read_log_header(const std::string& log_path) {
  LogHeader h;
  h.cols = read_header(log_path);
  for (auto& c : read_log_columns(log_path)) h.info.emplace(c.name, std::move(c));
  return h;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

// One line of a panel: a column of a log file.
struct Series {
  std::string log_path;
  int column;  // 1-based gnuplot column
  std::string label;
  std::string unit = {};
};

struct Drawn {
  std::string title;
  std::vector<Series> lines;
  double ymin = std::numeric_limits<double>::quiet_NaN();
  double ymax = std::numeric_limits<double>::quiet_NaN();
  bool log_y = false;
  int x_column = 1;     // gnuplot column on the x axis: 1 = t
  std::string x_label;  // empty: "t [s]" under the last panel only
};

// A panel's y label: the unit its lines share ("[rad/s]"), else theirs in turn
// ("[m/s, rad/s]"); none when no line has a unit.
std::string y_label(const std::vector<Series>& lines) {
  std::vector<std::string> units;
  for (const auto& l : lines)
    if (!l.unit.empty() && std::find(units.begin(), units.end(), l.unit) == units.end())
      units.push_back(l.unit);
  return units.empty() ? "" : fmt::format("[{}]", fmt::join(units, ", "));
}

// Okabe and Ito's colour-blind-safe palette without its yellow (unreadable on
// white); after seven lines the colours repeat with dashes.
constexpr std::array<const char*, 7> kPalette = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                 "#56B4E9", "#E69F00", "#000000"};

// The columns of one log a figure needs, read in one pass; 1-based gnuplot
// column -> values (column 1 is t). Other columns are skipped unparsed.
std::map<int, std::vector<double>> read_columns(const std::string& log_path,
                                                const std::set<int>& wanted) {
  std::string text;
  {
    std::FILE* f = std::fopen(log_path.c_str(), "rb");
    if (!f) throw InputError(fmt::format("cannot open log '{}'", log_path));
    std::error_code ec;
    text.resize(std::filesystem::file_size(log_path, ec));
    text.resize(std::fread(text.data(), 1, text.size(), f));
    std::fclose(f);
  }
  const auto rows = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  std::map<int, std::vector<double>> out;
  for (int c : wanted) out[c].reserve(rows);
  const char* p = text.data();
  const char* const end = p + text.size();
  p = static_cast<const char*>(std::memchr(p, '\n', text.size()));  // skip the header
  const int last = wanted.empty() ? 0 : *wanted.rbegin();
  while (p && ++p < end) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', end - p));
    if (!eol) eol = end;
    if (eol == p) continue;
    int col = 1;
    for (const char* cell = p; cell <= eol && col <= last; ++col) {
      const char* comma = static_cast<const char*>(std::memchr(cell, ',', eol - cell));
      if (!comma) comma = eol;
      if (auto it = out.find(col); it != out.end()) {
        double v = std::numeric_limits<double>::quiet_NaN();
        std::from_chars(cell, comma, v);
        it->second.push_back(v);
      }
      cell = comma + 1;
    }
    for (auto& [c, v] : out)  // a short (cut) last row: pad, so every column has every row
      if (c >= col) v.push_back(std::numeric_limits<double>::quiet_NaN());
    p = eol;
  }
  return out;
}

// The data block of one line: "x y" rows, min/max-decimated along t.
std::string data_block(const std::string& name, const std::vector<double>& x,
                       const std::vector<double>& y, bool along_t, int max_columns) {
  std::string out = name + " << EOD\n";
  auto put = [&](std::size_t i) {
    if (!std::isnan(x[i]) && !std::isnan(y[i])) fmt::format_to(std::back_inserter(out), "{},{}\n", x[i], y[i]);
  };
  if (along_t && max_columns > 0) {
    for (std::size_t i : decimate_min_max(x, y, max_columns)) put(i);
  } else {
    // A path (x-y panel): every sample, thinned evenly to at most 20 points per column.
    const std::size_t cap = max_columns > 0 ? 20 * static_cast<std::size_t>(max_columns) : 0;
    const std::size_t stride = cap > 0 && x.size() > cap ? (x.size() + cap - 1) / cap : 1;
    for (std::size_t i = 0; i < x.size(); i += stride) put(i);
    if (!x.empty() && (x.size() - 1) % stride != 0) put(x.size() - 1);
  }
  return out + "EOD\n";
}

// Columns of `cols` that a signal names: "b.port" every element, "b.port[i]" one.
std::vector<int> columns_of(const std::vector<std::string>& cols, const std::string& sig) {
  const auto ref = parse_signal_ref(sig);
  std::vector<int> out;
  if (!ref) return out;
  const std::string one = fmt::format("{}[{}]", ref->port, ref->index);
  for (std::size_t c = 1; c < cols.size(); ++c)
    if (ref->index < 0 ? cols[c].rfind(ref->port + "[", 0) == 0 : cols[c] == one)
      out.push_back(static_cast<int>(c) + 1);
  return out;
}

// The terminal line: pixel sizes for PNG and SVG, inches (100 px each) for PDF.
std::string terminal_line(const std::string& path, int height_px) {
  const std::string term = terminal_for(path);
  if (term == "pdfcairo")
    return fmt::format("set terminal pdfcairo size 11in,{}in noenhanced font ',9'\n",
                       height_px / 100.0);
  return fmt::format("set terminal {} size 1100,{} noenhanced font ',10'\n", term, height_px);
}

bool is_executable(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0;
}

void draw(const std::vector<Drawn>& panels, const std::string& png_path, const std::string& title,
          int max_columns) {
  // Every line's data goes into the script as a data block, read from each log once.
  std::map<std::string, std::set<int>> wanted;
  for (const auto& panel : panels)
    for (const auto& line : panel.lines) {
      wanted[line.log_path].insert(line.column);
      wanted[line.log_path].insert(panel.x_column);
    }
  std::map<std::string, std::map<int, std::vector<double>>> data;
  for (const auto& [log, cols] : wanted) data[log] = read_columns(log, cols);
  std::string blocks;
  for (std::size_t k = 0; k < panels.size(); ++k)
    for (std::size_t i = 0; i < panels[k].lines.size(); ++i) {
      const Series& line = panels[k].lines[i];
      auto& cols = data[line.log_path];
      blocks += data_block(fmt::format("$p{}l{}", k, i), cols[panels[k].x_column],
                           cols[line.column], panels[k].x_column == 1, max_columns);
    }
  std::string script = fmt::format(
      "{}set output \"{}\"\nset datafile separator ','\nset grid\nset key outside right top\n"
      "set lmargin at screen 0.07\nset rmargin at screen 0.78\n"
      "set multiplot layout {},1{}\n",
      terminal_line(png_path, std::max(300, 260 * static_cast<int>(panels.size()))),
      escape(png_path), panels.size(),
      title.empty() ? "" : fmt::format(" title \"{}\"", escape(title)));
  script = blocks + script;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const auto& lines = panels[k].lines;
    script += fmt::format("set title \"{}\"\n", escape(panels[k].title));
    script += fmt::format("set yrange [{}:{}]\n",
                          std::isnan(panels[k].ymin) ? "*" : fmt::format("{}", panels[k].ymin),
                          std::isnan(panels[k].ymax) ? "*" : fmt::format("{}", panels[k].ymax));
    // Log axes label their decades briefly (1e-06), so that the labels fit the margin.
    script += panels[k].log_y ? "set logscale y\nset format y \"%.0e\"\n"
                              : "unset logscale y\nset format y \"% h\"\n";
    const std::string ylabel = y_label(lines);
    script += ylabel.empty() ? "unset ylabel\n"
                             : fmt::format("set ylabel \"{}\"\n", escape(ylabel));
    if (!panels[k].x_label.empty())
      script += fmt::format("set xlabel \"{}\"\n", escape(panels[k].x_label));
    else
      script += k + 1 == panels.size() ? "set xlabel \"t [s]\"\n" : "unset xlabel\n";
    script += "plot ";
    for (std::size_t i = 0; i < lines.size(); ++i)
      script += fmt::format(
          "{}$p{}l{} using 1:2 with lines lw 1.5 lc rgb \"{}\" dt {} title \"{}\"", i ? ", " : "",
          k, i, kPalette[i % kPalette.size()], 1 + i / kPalette.size(), escape(lines[i].label));
    script += "\n";
  }
  script += "unset multiplot\n";

  run_gnuplot(script, png_path);
}

template <class Panel>
std::string default_title(const Panel& panel) {
  return panel.title.empty() ? fmt::format("{}", fmt::join(panel.signals, ", ")) : panel.title;
}

}  // namespace

std::vector<std::size_t> decimate_min_max(const std::vector<double>& t,
                                          const std::vector<double>& y, int columns) {
  const std::size_t n = std::min(t.size(), y.size());
  std::vector<std::size_t> keep;
  if (columns <= 0 || n <= 2 * static_cast<std::size_t>(columns) + 2) {
    for (std::size_t i = 0; i < n; ++i) keep.push_back(i);
    return keep;
  }
  const double t0 = t.front(), span = t[n - 1] - t0;
  keep.push_back(0);
  std::size_t i = 1;
  for (int c = 0; c < columns && i < n - 1; ++c) {
    // Samples of column c: t < t0 + (c + 1) span / columns (the last column takes the rest).
    const double t_hi = t0 + span * (c + 1) / columns;
    std::size_t lo = n, hi = n;
    for (; i < n - 1 && (t[i] < t_hi || c + 1 == columns); ++i) {
      if (std::isnan(y[i])) continue;
      if (lo == n || y[i] < y[lo]) lo = i;
      if (hi == n || y[i] > y[hi]) hi = i;
    }
    if (lo == n) continue;
    keep.push_back(std::min(lo, hi));
    if (hi != lo) keep.push_back(std::max(lo, hi));
  }
  keep.push_back(n - 1);
  return keep;
}

std::string terminal_for(const std::string& figure_path) {
  std::string ext = std::filesystem::path(figure_path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png") return "pngcairo";
  if (ext == ".svg") return "svg";
  if (ext == ".pdf") return "pdfcairo";
  throw InputError(fmt::format("figure '{}': unknown format '{}'; use .png, .svg or .pdf",
                               figure_path, ext.empty() ? "(no extension)" : ext));
}

std::string gnuplot_program() {
  const char* env = std::getenv("AIDRIVE_GNUPLOT");
  const std::string name = env && *env ? env : "gnuplot";
  if (name.find('/') != std::string::npos) {
    if (is_executable(name)) return name;
    throw PlotterMissing(fmt::format("AIDRIVE_GNUPLOT='{}' is not an executable program", name));
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && is_executable(std::filesystem::path(dir) / name))
      return (std::filesystem::path(dir) / name).string();
  throw PlotterMissing(fmt::format(
      "'{}' is not on the PATH (install gnuplot-nox, or set AIDRIVE_GNUPLOT to the program)",
      name));
}

void run_gnuplot(const std::string& script, const std::string& figure_path) {
  const std::string program = gnuplot_program();
  // gnuplot reads a script file many times faster than the same script on its stdin.
  std::string script_path =
      (std::filesystem::temp_directory_path() / "aidrive-plot-XXXXXX.gp").string();
  const int fd = mkstemps(script_path.data(), 3);
  if (fd < 0) throw RuntimeError("cannot create a temporary file for the gnuplot script");
  const bool written = write(fd, script.data(), script.size()) ==
                       static_cast<ssize_t>(script.size());
  close(fd);
  const int rc = written ? std::system(fmt::format("'{}' '{}' 2>&1", program, script_path).c_str())
                         : -1;
  std::filesystem::remove(script_path);
  if (rc != 0)
    throw RuntimeError(
        fmt::format("gnuplot failed (exit status {}) drawing '{}'; is gnuplot-nox "
                    "installed?",
                    rc, figure_path));
  if (!std::filesystem::exists(figure_path))
    throw RuntimeError(fmt::format("gnuplot wrote no figure to '{}'", figure_path));
}

void plot_log(const std::string& log_path, const std::vector<PlotPanel>& panels,
              const std::string& png_path, const std::string& title, int max_columns) {
  if (panels.empty()) throw InputError("nothing to plot: give at least one signal");
  terminal_for(png_path);  // an unknown format is bad input, before any work
  const LogHeader header = read_log_header(log_path);
  const auto& cols = header.cols;
  std::vector<Drawn> drawn;
  for (const auto& panel : panels) {
    std::vector<Series> lines;
    for (const auto& sig : panel.signals) {
      auto found = columns_of(cols, sig);
      if (found.empty())
        throw InputError(fmt::format("signal '{}' is not in log '{}'", sig, log_path));
      for (int c : found)
        lines.push_back({log_path, c, header.legend(cols[c - 1]), header.unit(cols[c - 1])});
    }
    Drawn d;
    d.title = default_title(panel);
    d.lines = std::move(lines);
    d.ymin = panel.ymin;
    d.ymax = panel.ymax;
    d.log_y = panel.log_y;
    if (!panel.x.empty()) {  // x-y panel
      auto x = columns_of(cols, panel.x);
      if (x.size() != 1)
        throw InputError(
            fmt::format("plot x '{}' is not one column of log '{}'", panel.x, log_path));
      d.x_column = x[0];
      d.x_label = header.legend(cols[x[0] - 1]);
    }
    drawn.push_back(std::move(d));
  }
  draw(drawn, png_path, title, max_columns);
}

void plot_compare(const std::vector<std::pair<std::string, std::string>>& runs,
                  const std::vector<ComparePanel>& panels, const std::string& png_path,
                  const std::string& title, int max_columns) {
  if (panels.empty()) throw InputError("nothing to plot: give at least one signal");
  if (runs.empty()) throw InputError("nothing to compare: no run has a log");
  terminal_for(png_path);
  std::vector<LogHeader> headers;
  for (const auto& run : runs) headers.push_back(read_log_header(run.second));
  std::vector<Drawn> drawn;
  for (const auto& panel : panels) {
    std::vector<Series> lines;
    for (const auto& sig : panel.signals)
      for (std::size_t r = 0; r < runs.size(); ++r) {
        auto found = columns_of(headers[r].cols, sig);
        if (found.empty())
          throw InputError(fmt::format("signal '{}' is not in log '{}'", sig, runs[r].second));
        for (int c : found) {
          // One signal of one element per panel: label by run; otherwise run and column.
          const bool single = panel.signals.size() == 1 && found.size() == 1;
          const std::string& col = headers[r].cols[c - 1];
          lines.push_back({runs[r].second, c,
                           single ? runs[r].first
                                  : fmt::format("{}: {}", runs[r].first, headers[r].legend(col)),
                           headers[r].unit(col)});
        }
      }
    Drawn d;
    d.title = default_title(panel);
    d.lines = std::move(lines);
    d.ymin = panel.ymin;
    d.ymax = panel.ymax;
    d.log_y = panel.log_y;
    drawn.push_back(std::move(d));
  }
  draw(drawn, png_path, title, max_columns);
}

}  // namespace aidrive
