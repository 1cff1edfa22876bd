// The recorded side of a fit: a recording read from CSV (a header row of column
// names, one row per instant; an empty cell is "no sample of that column here", as
// in the replay's CSV, docs/hardware.md "Replay"), its columns as time series on the
// simulation's clock, and linear interpolation onto the simulation's log times.
#pragma once

#include <string>
#include <vector>

namespace aidrive {

/// One recorded column on the simulation's clock: the rows where it has a value.
struct Series {
  std::vector<double> t, v;  ///< t ascending (s, simulation time)
  /// Linear interpolation at t; NaN outside [t.front(), t.back()].
  double at(double time) const;
  /// Prepares smooth_at: the natural cubic spline through the rows (its second
  /// derivatives at the rows, one tridiagonal solve).
  void make_smooth();
  /// The natural cubic spline at t (twice continuously differentiable in t, so that a
  /// fitted time shift sees a smooth cost); NaN outside [t.front(), t.back()].
  /// Linear until make_smooth() was called.
  double smooth_at(double time) const;

 private:
  std::vector<double> curvature_;  ///< the spline's second derivative at each row
};

struct RecordedTable {
  std::string path;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  ///< NaN where a cell is empty
  /// The column `name`; throws InputError (at `where`) naming the columns there are.
  const std::vector<double>& column(const std::string& name, const std::string& where) const;
  /// Column `name` against column `time`, shifted so that t = time - first time - offset.
  Series series(const std::string& time, const std::string& name, double offset,
                const std::string& where) const;
};

/// Reads a recording; throws InputError naming the file, line and column of a bad cell.
RecordedTable read_recorded_table(const std::string& path);

}  // namespace aidrive
