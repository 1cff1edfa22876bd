#include "analysis/fit_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

#include "engine/errors.hpp"

namespace aidrive {

namespace {

std::string trim(std::string s) {
  const auto first = s.find_first_not_of(" \t\r\"");
  const auto last = s.find_last_not_of(" \t\r\"");
  return first == std::string::npos ? "" : s.substr(first, last - first + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == ',') {
      out.push_back(trim(line.substr(start, i - start)));
      start = i + 1;
    }
  return out;
}

}  // namespace

double Series::at(double time) const {
  if (t.empty() || time < t.front() || time > t.back()) return std::numeric_limits<double>::quiet_NaN();
  const auto it = std::upper_bound(t.begin(), t.end(), time);
  if (it == t.end()) return v.back();
  const std::size_t k = static_cast<std::size_t>(it - t.begin());  // t[k-1] <= time < t[k]
  const double a = (time - t[k - 1]) / (t[k] - t[k - 1]);
  return (1.0 - a) * v[k - 1] + a * v[k];
}

void Series::make_smooth() {
  // Natural cubic spline (second derivative 0 at both ends): for the interior rows
  // h_{k-1} m_{k-1} + 2 (h_{k-1} + h_k) m_k + h_k m_{k+1} = 6 (d_k - d_{k-1}),
  // d_k = (v_{k+1} - v_k) / h_k, solved by the Thomas algorithm.
  const std::size_t n = t.size();
  curvature_.assign(n, 0.0);
  if (n < 3) return;
  std::vector<double> diag(n, 1.0), upper(n, 0.0), rhs(n, 0.0);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double h0 = t[k] - t[k - 1], h1 = t[k + 1] - t[k];
    const double lower = h0 / (diag[k - 1]);  // elimination factor of row k
    diag[k] = 2.0 * (h0 + h1) - lower * upper[k - 1];
    upper[k] = h1;
    rhs[k] = 6.0 * ((v[k + 1] - v[k]) / h1 - (v[k] - v[k - 1]) / h0) - lower * rhs[k - 1];
  }
  for (std::size_t k = n - 2; k >= 1; --k) curvature_[k] = (rhs[k] - upper[k] * curvature_[k + 1]) / diag[k];
}

double Series::smooth_at(double time) const {
  if (curvature_.empty() || t.size() < 2) return at(time);
  if (t.empty() || time < t.front() || time > t.back()) return std::numeric_limits<double>::quiet_NaN();
  auto it = std::upper_bound(t.begin(), t.end(), time);
  if (it == t.end()) --it;
  const std::size_t k = static_cast<std::size_t>(it - t.begin());  // t[k-1] <= time <= t[k]
  const double h = t[k] - t[k - 1], a = (t[k] - time) / h, b = 1.0 - a;
  return a * v[k - 1] + b * v[k] +
         ((a * a * a - a) * curvature_[k - 1] + (b * b * b - b) * curvature_[k]) * h * h / 6.0;
}

const std::vector<double>& RecordedTable::column(const std::string& name,
                                                 const std::string& where) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end())
    throw InputError(fmt::format("recording '{}' has no column '{}'; its columns: {}", path, name,
                                 fmt::join(names, ", ")),
                     where);
  return columns[static_cast<std::size_t>(it - names.begin())];
}

Series RecordedTable::series(const std::string& time, const std::string& name, double offset,
                             const std::string& where) const {
  const auto& t = column(time, where);
  const auto& v = column(name, where);
  double t0 = std::numeric_limits<double>::quiet_NaN();
  for (double x : t)
    if (std::isfinite(x)) {
      t0 = x;
      break;
    }
  Series s;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(v[i])) continue;
    const double ts = t[i] - t0 - offset;
    if (!s.t.empty() && !(ts > s.t.back()))
      throw InputError(fmt::format("recording '{}': time column '{}' is not strictly ascending "
                                   "(row {})",
                                   path, time, i + 2),
                       where);
    s.t.push_back(ts);
    s.v.push_back(v[i]);
  }
  if (s.t.empty())
    throw InputError(fmt::format("recording '{}': column '{}' has no value", path, name), where);
  return s;
}

RecordedTable read_recorded_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("cannot read recording '{}'", path));
  RecordedTable table;
  table.path = path;
  std::string line;
  if (!std::getline(in, line)) throw InputError("the recording is empty", path);
  table.names = split(line);
  table.columns.resize(table.names.size());
  for (int row = 2; std::getline(in, line); ++row) {
    if (trim(line).empty()) continue;
    const auto cells = split(line);
    if (cells.size() != table.names.size())
      throw InputError(fmt::format("expected {} cells, got {}", table.names.size(), cells.size()),
                       fmt::format("{}:{}", path, row));
    std::size_t col = 1;
    for (std::size_t j = 0; j < cells.size(); ++j) {
      double x = std::numeric_limits<double>::quiet_NaN();
      if (!cells[j].empty()) {
        char* end = nullptr;
        x = std::strtod(cells[j].c_str(), &end);
        if (end == cells[j].c_str() || *end != '\0')
          throw InputError(fmt::format("column '{}': '{}' is not a number", table.names[j],
                                       cells[j]),
                           fmt::format("{}:{}:{}", path, row, col));
      }
      table.columns[j].push_back(x);
      col += cells[j].size() + 1;
    }
  }
  return table;
}

}  // namespace aidrive
