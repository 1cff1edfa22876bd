// Local stability of a diagram at an operating point (`aidrive stability`):
// the diagram runs deterministically (every noise level 0) to time T, its
// sources are frozen at their value at T, and the state is linearised there.
//   - no discrete block: eigenvalues lambda of the Jacobian df/dx of the whole
//     continuous state (central finite differences of the derivatives);
//   - discrete blocks: the monodromy matrix M = dPhi/dS of the full state S
//     (continuous, discrete and held outputs) over the hyperperiod P, the least
//     common period of all rates, by central differences of P-long runs; its
//     eigenvalues mu are Floquet multipliers, read as growth rate ln|mu| / P and
//     frequency arg(mu) / (2 pi P), so that both kinds of result read alike.
// Each mode names the states that carry it (eigenvector weights, each state
// scaled by its own magnitude). Knows no block type.
#pragma once

#include <complex>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/loader.hpp"

namespace aidrive {

struct StabilityOptions {
  /// Operating time T (s); NaN: the diagram's time.duration.
  double at = std::numeric_limits<double>::quiet_NaN();
  /// Perturbation of state j: relative_step * max(|x_j|, state_floor).
  double relative_step = 1e-6;
  double state_floor = 1e-3;
  /// Modes with |growth rate| below this (1/s) are neutral (integrators, positions):
  /// they neither make the verdict unstable nor count as decaying.
  double neutral_growth = 1e-3;
  /// Error-controlled solvers run the perturbed trajectories at least this tight.
  double rtol = 1e-10, atol = 1e-12;
  /// A state is structurally neutral when its column of the linearisation (scaled
  /// per state) is that of an integrator nothing reads: every other entry below this
  /// and its own entry within this of 0 (continuous) or 1 (multipliers).
  double neutral_column_tolerance = 1e-6;
  /// The same for the period map of a diagram integrated by an error-controlled
  /// solver, whose finite differences carry its step-size control's noise.
  double neutral_column_tolerance_adaptive = 1e-3;
  int states_per_mode = 4;  ///< the heaviest states listed per mode
};

struct StateWeight {
  std::string name;
  double weight = 0.0;  ///< share of the mode's (scaled) eigenvector, 0..1
};

struct StabilityMode {
  std::complex<double> eigenvalue;  ///< lambda (continuous) or mu (multiplier)
  double growth_rate = 0.0;         ///< 1/s: Re lambda, or ln|mu| / P
  double frequency_hz = 0.0;        ///< >= 0: |Im lambda| / 2 pi, or |arg mu| / (2 pi P)
  double damping_ratio = 1.0;       ///< -growth / |lambda| of the equivalent lambda
  std::vector<StateWeight> states;  ///< heaviest first
};

struct StabilityResult {
  std::string diagram;
  double at = 0.0;      ///< the operating time T (s)
  double period = 0.0;  ///< the hyperperiod P (s); 0: continuous eigenvalues
  int states = 0;       ///< states linearised
  std::vector<std::string> held_fixed;      ///< integer states (counts, flags), not linearised
  std::vector<std::string> frozen_sources;  ///< blocks held at their value at T
  std::vector<std::string> noise_off;       ///< "block.param" set to 0
  bool stable = true;         ///< no mode grows faster than options.neutral_growth
  double growth_rate = 0.0;   ///< the largest (1/s)
  /// The largest growth rate of the states left once the structurally neutral ones
  /// are removed (neutral_states; docs/stability.md): -inf when none is left.
  double growth_rate_without_neutral = 0.0;
  /// States that nothing else reads (the plant's pose, wheel angles) or that read
  /// nothing (the chassis' speeds on the box), removed one after another: each
  /// carries an eigenvalue exactly 0 (multiplier 1) that growth_rate_without_neutral
  /// leaves out.
  std::vector<std::string> neutral_states;
  int neutral_modes = 0;      ///< |growth| <= options.neutral_growth
  /// Drift of the operating point: the largest rate of change of a state at T,
  /// relative to its magnitude max(|x|, 1) (1/s), and that state. Continuous:
  /// from f(x); sampled: (Phi(S) - S) / P.
  double drift = 0.0;
  std::string drift_state;
  bool fixed_point = false;  ///< drift below 1e-6 / s
  std::vector<StabilityMode> modes;  ///< least stable first; a complex pair once
  double seconds = 0.0;              ///< wall time of the analysis
};

/// Loads `path` with `overrides` and every noise parameter at 0, and analyses it.
/// Throws InputError for bad input, RuntimeError when the run to T fails.
StabilityResult analyse_stability(const std::string& path, const Registry& registry,
                                  const std::vector<Override>& overrides,
                                  const StabilityOptions& options = {});

/// The same for an already loaded diagram (its noise as loaded).
StabilityResult analyse_stability(LoadedDiagram& loaded, const StabilityOptions& options = {});

/// Indices of the structurally neutral states of a linearisation `A` (scaled per
/// state; `period` > 0: a monodromy matrix, else a Jacobian), in the order removed:
/// repeatedly, a state whose own entry is the identity's (1 for multipliers, 0 for
/// eigenvalues) and whose column (nothing still kept reads it) or row (it reads
/// nothing still kept) is otherwise zero, each entry within `tolerance`. Each removal
/// splits the kept block block-triangularly, so the eigenvalues of what is left are
/// those of A without the removed states' exact 1s (0s).
std::vector<int> structurally_neutral_states(const Eigen::MatrixXd& A, double period,
                                             double tolerance);

/// The report `aidrive stability` prints: verdict, operating point, the first
/// `max_modes` modes.
std::string stability_text(const StabilityResult& r, int max_modes = 10);
/// The same as JSON: stable, growth_rate, period, at, fixed_point, drift, modes[...].
std::string stability_json(const StabilityResult& r);

/// A threshold search along one parameter: bisection on the sign of the largest
/// growth rate (beyond options.neutral_growth) between `lo` and `hi`, which must
/// give different verdicts, until the bracket is narrower than `tolerance`.
/// With `scan` >= 2, `scan` evenly spaced values from lo to hi are analysed first
/// and the bisection starts from the first pair of neighbours whose verdicts differ.
struct ThresholdSample {
  double value = 0.0;        ///< the parameter
  double growth_rate = 0.0;  ///< the largest growth rate there (1/s)
  bool scan = false;         ///< a point of the coarse scan (else the ends or a bisection)
};
struct ThresholdResult {
  std::string key;                ///< "top.kappa_v"
  double stable_at = 0.0;         ///< the bracket's stable end
  double unstable_at = 0.0;       ///< the bracket's unstable end
  std::vector<ThresholdSample> samples;  ///< every value analysed, in the order tried
};
ThresholdResult find_threshold(const std::string& path, const Registry& registry,
                               const std::vector<Override>& overrides, const std::string& key,
                               double lo, double hi, double tolerance,
                               const StabilityOptions& options = {}, int scan = 0);
std::string threshold_text(const ThresholdResult& t);
std::string threshold_json(const ThresholdResult& t);

/// The gnuplot script of the threshold figure: the largest growth rate against the
/// parameter at every value the search analysed (scan points joined by a line,
/// bisection points marked), the zero line and the bracket; it writes `figure_path`.
std::string threshold_figure_script(const ThresholdResult& t, const std::string& figure_path);
/// Draws that figure (.png, .svg or .pdf). Throws like plot_log.
void plot_threshold(const ThresholdResult& t, const std::string& figure_path);

/// The spectrum as a figure (gnuplot; .png, .svg or .pdf): eigenvalues lambda in the
/// complex plane (1/s), or multipliers mu with the unit circle. Throws like plot_log.
void plot_stability_spectrum(const StabilityResult& r, const std::string& figure_path);

}  // namespace aidrive
