#include "engine/csv_log.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "engine/errors.hpp"

namespace aidrive {

CsvLog::CsvLog(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw RuntimeError(fmt::format("cannot open log file '{}' for writing", path));
  line_.reserve(1 << 14);
}

CsvLog::~CsvLog() {
  if (file_) std::fclose(file_);
}

std::string columns_path(const std::string& log_path) {
  const std::string ext = ".csv";
  const bool csv = log_path.size() > ext.size() &&
                   log_path.compare(log_path.size() - ext.size(), ext.size(), ext) == 0;
  return (csv ? log_path.substr(0, log_path.size() - ext.size()) : log_path) + ".columns.csv";
}

void CsvLog::describe(const std::vector<LogColumn>& columns) {
  const std::string path = columns_path(path_);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw RuntimeError(fmt::format("cannot open '{}' for writing", path));
  std::string text = "column,label,unit,doc\n";
  for (const auto& c : columns)
    text += fmt::format("{},{},{},{}\n", csv_field(c.name), csv_field(c.label),
                        csv_field(c.unit), csv_field(c.doc));
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !written)
    throw RuntimeError(fmt::format("cannot write '{}'", path));
}

void CsvLog::header(const std::vector<std::string>& columns) {
  std::fputc('t', file_);
  for (const auto& c : columns) {
    std::fputc(',', file_);
    std::fputs(c.c_str(), file_);
  }
  std::fputc('\n', file_);
}

namespace {
// fmt's default double format is the shortest text that reads back to the
// same double, so the log loses nothing. Compiled ({} parsed once, at compile
// time) into a stack buffer: formatting through a string's back_inserter
// parsed the format and grew fmt's buffer per number, a quarter of a run
// that logs 51 signals at 500 Hz.
void append_number(std::string& line, double v) {
  char text[32];  // the longest shortest double, -2.2250738585072014e-308, is 24
  line.append(text, fmt::format_to(text, FMT_COMPILE("{}"), v));
}
}  // namespace

void CsvLog::row(double t, const std::vector<double>& values) {
  line_.clear();  // keeps its capacity: no allocation after the first rows
  append_number(line_, t);
  for (double v : values) {
    line_ += ',';
    append_number(line_, v);
  }
  line_ += '\n';
  std::fwrite(line_.data(), 1, line_.size(), file_);
}

void CsvLog::flush() {
  if (file_) std::fflush(file_);
}

void MemoryLog::row(double t, const std::vector<double>& values) {
  if (data_.size() != values.size()) data_.resize(values.size());
  t_.push_back(t);
  for (std::size_t i = 0; i < values.size(); ++i) data_[i].push_back(values[i]);
}

const std::vector<double>& MemoryLog::column(const std::string& name) const {
  if (name == "t") return t_;
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) {
      static const std::vector<double> empty;
      return i < data_.size() ? data_[i] : empty;
    }
  throw std::out_of_range("no log column '" + name + "'");
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

std::vector<std::vector<std::string>> csv_rows(std::string_view text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row(1);
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    any = true;
    if (quoted && c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
      row.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (!quoted && c == ',') {
      row.emplace_back();
    } else if (!quoted && (c == '\n' || c == '\r')) {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      rows.push_back(std::move(row));
      row.assign(1, {});
      any = false;
    } else {
      row.back() += c;
    }
  }
  if (any) rows.push_back(std::move(row));
  return rows;
}

std::vector<LogColumn> read_log_columns(const std::string& log_path) {
  const std::string path = columns_path(log_path);
  std::ifstream in(path);
  if (!in) return {};
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto rows = csv_rows(text);
  if (rows.empty() || rows[0] != std::vector<std::string>{"column", "label", "unit", "doc"})
    throw InputError(
        fmt::format("'{}' is not an aidrive column table (header column,label,unit,doc)", path));
  std::vector<LogColumn> out;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    if (rows[r].size() != 4)
      throw InputError(fmt::format("{}:{}: expected 4 fields, got {}", path, r + 1, rows[r].size()));
    out.push_back({rows[r][0], rows[r][1], rows[r][2], rows[r][3]});
  }
  return out;
}

MemoryLog read_csv_log(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("cannot open log '{}'", path));
  std::string line;
  if (!std::getline(in, line) || line.rfind("t", 0) != 0)
    throw InputError(fmt::format("'{}' is not an aidrive log (no 't' header)", path));
  std::vector<std::string> cols;
  {
    std::stringstream ss(line);
    std::string c;
    std::getline(ss, c, ',');
    while (std::getline(ss, c, ',')) cols.push_back(c);
  }
  MemoryLog log;
  log.header(cols);
  std::vector<double> values(cols.size());
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::size_t pos = 0;
    double t = 0;
    for (std::size_t i = 0; i <= cols.size(); ++i) {
      std::size_t end = line.find(',', pos);
      std::string cell = line.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
      // strtod, not stod: a subnormal value (which the writer does write, e.g. a state
      // decaying to 1e-310) reads back exactly; stod rejects it as out of range.
      errno = 0;
      char* end_of_number = nullptr;
      const double v = std::strtod(cell.c_str(), &end_of_number);
      if (end_of_number == cell.c_str() || (errno == ERANGE && std::isinf(v)))
        throw InputError(fmt::format("{}:{}: bad number '{}'", path, lineno, cell));
      if (i == 0)
        t = v;
      else
        values[i - 1] = v;
      if (end == std::string::npos) {
        if (i != cols.size())
          throw InputError(fmt::format("{}:{}: row has {} values, header has {}", path, lineno,
                                       i + 1, cols.size() + 1));
        break;
      }
      pos = end + 1;
    }
    log.row(t, values);
  }
  return log;
}

}  // namespace aidrive
