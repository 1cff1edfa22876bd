// Step-response and signal metrics on logged time series: small pure
// functions, used by `aidrive study` and by tests on generated results.
#pragma once

#include <optional>
#include <span>

namespace aidrive::metrics {

using Series = std::span<const double>;

/// Mean of y over t in [t0, t1].
double mean(Series t, Series y, double t0, double t1);
/// Root mean square of (y - mean) over t in [t0, t1]: the size of an oscillation.
double rms_deviation(Series t, Series y, double t0, double t1);
/// Largest |y| over t in [t0, t1].
double peak_abs(Series t, Series y, double t0, double t1);

/// Time from t_step until y first crosses lo + 90 % of (target - lo), where lo
/// is y at t_step, minus the time it first crosses 10 %. Empty if never reached.
std::optional<double> rise_time(Series t, Series y, double t_step, double target);
/// Time from t_step after which |y - target| stays within band * |target - y(t_step)|
/// (default 2 %). Empty if it never settles within the log.
std::optional<double> settling_time(Series t, Series y, double t_step, double target,
                                    double band = 0.02);
/// Largest excursion beyond target after t_step, in % of the step size (0 if none).
double overshoot_percent(Series t, Series y, double t_step, double target);
/// Integral criteria of the error e = y - r over t in [t0, t1] (trapezoidal rule):
/// IAE = integral |e| dt, ISE = integral e^2 dt, ITAE = integral (t - t0) |e| dt.
/// `r` holds the reference per sample (the same length as t).
enum class Integral { iae, ise, itae };
double integral_error(Series t, Series y, Series r, double t0, double t1, Integral kind);
/// True when every value is finite and |y| never exceeds `bound`.
bool bounded(Series y, double bound);

}  // namespace aidrive::metrics
