// Log sinks: CSV files (round-trip exact numbers, flushed on every stop) and
// an in-memory table for tests and metrics.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "engine/simulator.hpp"

namespace aidrive {

class CsvLog : public LogSink {
 public:
  explicit CsvLog(const std::string& path);  ///< throws RuntimeError if it cannot open
  ~CsvLog() override;
  void header(const std::vector<std::string>& columns) override;
  void row(double t, const std::vector<double>& values) override;
  void flush() override;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::string line_;
};

/// Keeps every row in memory.
class MemoryLog : public LogSink {
 public:
  void header(const std::vector<std::string>& columns) override { columns_ = columns; }
  void row(double t, const std::vector<double>& values) override;
  void flush() override {}

  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<double>& t() const { return t_; }
  /// Column by name ("block.port[i]"); throws std::out_of_range if absent.
  const std::vector<double>& column(const std::string& name) const;
  std::size_t rows() const { return t_.size(); }

 private:
  std::vector<std::string> columns_;
  std::vector<double> t_;
  std::vector<std::vector<double>> data_;
};

/// Reads a CSV written by CsvLog (for plotting and metrics).
MemoryLog read_csv_log(const std::string& path);  ///< throws InputError

}  // namespace aidrive
