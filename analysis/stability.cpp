#include "analysis/stability.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "analysis/plot.hpp"
#include "engine/errors.hpp"
#include "engine/solvers/solver.hpp"

namespace aidrive {

namespace {

// The state scale that perturbations and eigenvector weights use: its magnitude,
// or the floor for states near zero.
Vector state_scale(const Vector& x, double floor) {
  return x.cwiseAbs().cwiseMax(floor);
}

// The largest relative rate of change, max_j |rate_j| / max(|x_j|, 1), and its index.
std::pair<double, int> largest_drift(const Vector& rate, const Vector& x) {
  double best = 0.0;
  int at = -1;
  for (Eigen::Index j = 0; j < rate.size(); ++j) {
    const double r = std::abs(rate[j]) / std::max(std::abs(x[j]), 1.0);
    if (r > best || at < 0) best = r, at = static_cast<int>(j);
  }
  return {best, at};
}

// Growth, frequency and damping of an eigenvalue: lambda itself (period 0) or a
// multiplier mu read as the continuous lambda = ln(mu) / P.
StabilityMode mode_of(std::complex<double> ev, double period) {
  StabilityMode m;
  m.eigenvalue = ev;
  std::complex<double> lambda = ev;
  if (period > 0) {
    const double magnitude = std::max(std::abs(ev), 1e-300);  // a dead-beat mode: very fast
    lambda = {std::log(magnitude) / period, std::arg(ev) / period};
  }
  m.growth_rate = lambda.real();
  m.frequency_hz = std::abs(lambda.imag()) / (2 * std::numbers::pi);
  const double size = std::abs(lambda);
  m.damping_ratio = size > 0 ? -lambda.real() / size : std::numeric_limits<double>::quiet_NaN();
  return m;
}

// Eigenvalues of the linearisation `A` (in scaled coordinates) as modes, least
// stable first, each complex pair once, with the states carrying each.
std::vector<StabilityMode> modes_of(const Eigen::MatrixXd& A, double period,
                                    const std::vector<std::string>& names, int per_mode) {
  std::vector<StabilityMode> modes;
  if (A.rows() == 0) return modes;
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, true);
  if (es.info() != Eigen::Success) throw RuntimeError("the eigenvalue solver did not converge");
  for (Eigen::Index k = 0; k < A.rows(); ++k) {
    const std::complex<double> ev = es.eigenvalues()[k];
    if (ev.imag() < 0) continue;  // its conjugate stands for the pair
    StabilityMode m = mode_of(ev, period);
    const Eigen::VectorXd w = es.eigenvectors().col(k).cwiseAbs2();
    const double total = w.sum();
    std::vector<int> idx(static_cast<std::size_t>(w.size()));
    for (std::size_t j = 0; j < idx.size(); ++j) idx[j] = static_cast<int>(j);
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return w[a] > w[b]; });
    for (int j = 0; j < std::min<int>(per_mode, static_cast<int>(idx.size())); ++j)
      m.states.push_back({names[idx[j]], total > 0 ? w[idx[j]] / total : 0.0});
    modes.push_back(std::move(m));
  }
  std::stable_sort(modes.begin(), modes.end(), [](const StabilityMode& a, const StabilityMode& b) {
    return a.growth_rate > b.growth_rate;
  });
  return modes;
}

// Continuous diagrams: central differences of f at x0, in coordinates scaled per state.
void continuous_linearisation(Simulator& sim, const StabilityOptions& o, StabilityResult& r,
                              Eigen::MatrixXd& A, std::vector<std::string>& names) {
  const Vector x0 = sim.snapshot().xc;
  const Eigen::Index n = x0.size();
  const Vector scale = state_scale(x0, o.state_floor);
  Vector f0, fp, fm;
  sim.continuous_derivatives(x0, f0);
  A.resize(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double d = o.relative_step * scale[j];
    Vector x = x0;
    x[j] = x0[j] + d;
    sim.continuous_derivatives(x, fp);
    x[j] = x0[j] - d;
    sim.continuous_derivatives(x, fm);
    // Column j of D^-1 J D: (f(x + d e_j) - f(x - d e_j)) / (2 d) * s_j / s_i.
    A.col(j) = (fp - fm).cwiseQuotient(scale) * (scale[j] / (2 * d));
  }
  for (Eigen::Index j = 0; j < n; ++j) names.push_back(sim.continuous_state_name(static_cast<int>(j)));
  const auto [drift, at] = largest_drift(f0, x0);
  r.drift = drift;
  if (at >= 0) r.drift_state = names[at];
  r.states = static_cast<int>(n);
}

// The active (non-integer) elements of a layout.
std::vector<int> active_elements(const std::vector<StateElement>& layout) {
  std::vector<int> active;
  for (std::size_t i = 0; i < layout.size(); ++i)
    if (!layout[i].integer) active.push_back(static_cast<int>(i));
  return active;
}

Vector restrict_to(const Vector& full, const std::vector<int>& active) {
  Vector out(static_cast<Eigen::Index>(active.size()));
  for (std::size_t i = 0; i < active.size(); ++i) out[static_cast<Eigen::Index>(i)] = full[active[i]];
  return out;
}

// Discrete blocks: the monodromy matrix of the full state over the hyperperiod,
// the product of the Jacobians of the maps from each sample instant to the next
// (the state's layout changes between them: held outputs come and go). Short steps
// keep a perturbation small even on a strongly unstable loop, where one over the
// whole period would leave the linear range (or the divergence bound).
void sampled_linearisation(Simulator& sim, std::int64_t period_ticks, const StabilityOptions& o,
                           StabilityResult& r, Eigen::MatrixXd& A,
                           std::vector<std::string>& names) {
  const Snapshot start = sim.snapshot();
  const auto layout0 = sim.state_layout();
  const std::vector<int> active0 = active_elements(layout0);
  for (const auto& e : layout0)
    if (e.integer) r.held_fixed.push_back(e.name);
  for (int i : active0) names.push_back(layout0[i].name);
  const Vector x0 = restrict_to(sim.state_vector(), active0);
  const Eigen::Index n = x0.size();
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n);
  Snapshot here = start;
  std::vector<int> active = active0;
  for (std::int64_t done = 0; done < period_ticks;) {
    const std::int64_t step = std::min(std::max<std::int64_t>(sim.ticks_to_next_hit(), 1),
                                       period_ticks - done);
    const Vector s = sim.state_vector();
    sim.advance_ticks(step);  // the nominal step: where it lands and what is state there
    const Snapshot next = sim.snapshot();
    const std::vector<int> active_next = active_elements(sim.state_layout());
    Eigen::MatrixXd J(static_cast<Eigen::Index>(active_next.size()),
                      static_cast<Eigen::Index>(active.size()));
    for (std::size_t j = 0; j < active.size(); ++j) {
      const double d = o.relative_step * std::max(std::abs(s[active[j]]), o.state_floor);
      Vector p = s;
      auto run = [&](double value) {
        p[active[j]] = value;
        sim.restore(here);
        sim.set_state_vector(p);
        sim.advance_ticks(step);
        return restrict_to(sim.state_vector(), active_next);
      };
      const Vector up = run(s[active[j]] + d), down = run(s[active[j]] - d);
      J.col(static_cast<Eigen::Index>(j)) = (up - down) / (2 * d);
    }
    M = J * M;
    sim.restore(next);
    here = next;
    active = active_next;
    done += step;
  }
  if (M.rows() != n) throw RuntimeError("the state's layout changed over the hyperperiod");
  const Vector x1 = restrict_to(sim.state_vector(), active);
  const Vector scale = state_scale(x0, o.state_floor);
  A = scale.cwiseInverse().asDiagonal() * M * scale.asDiagonal();  // D^-1 M D
  const auto [drift, at] = largest_drift((x1 - x0) / r.period, x0);
  r.drift = drift;
  if (at >= 0) r.drift_state = names[at];
  r.states = static_cast<int>(n);
  sim.restore(start);
}

// The kept block of A (rows and columns `kept`).
Eigen::MatrixXd kept_block(const Eigen::MatrixXd& A, const std::vector<int>& kept) {
  const auto k = static_cast<Eigen::Index>(kept.size());
  Eigen::MatrixXd B(k, k);
  for (Eigen::Index i = 0; i < k; ++i)
    for (Eigen::Index j = 0; j < k; ++j) B(i, j) = A(kept[i], kept[j]);
  return B;
}

// Removes the structurally neutral states and takes the largest growth rate of the rest.
// The tolerance is the finite differences' noise floor: about 1e-10 (the analysis'
// rtol) over perturbations of 1e-6, in coordinates scaled per state, under an
// error-controlled solver (its step sizes react to any perturbation); fixed-step
// solvers and the Jacobian of continuous diagrams are exact to rounding.
void without_neutral(const Eigen::MatrixXd& A, const std::vector<std::string>& names,
                     const StabilityOptions& o, bool error_controlled, StabilityResult& r) {
  const double tolerance = r.period > 0 && error_controlled ? o.neutral_column_tolerance_adaptive
                                                            : o.neutral_column_tolerance;
  const std::vector<int> neutral = structurally_neutral_states(A, r.period, tolerance);
  std::vector<bool> removed(static_cast<std::size_t>(A.rows()), false);
  for (int j : neutral) removed[j] = true, r.neutral_states.push_back(names[j]);
  std::vector<int> kept;
  for (int j = 0; j < A.rows(); ++j)
    if (!removed[j]) kept.push_back(j);
  const std::vector<StabilityMode> rest = modes_of(kept_block(A, kept), r.period, names, 0);
  r.growth_rate_without_neutral = rest.empty() ? -std::numeric_limits<double>::infinity()
                                               : rest.front().growth_rate;
}

}  // namespace

std::vector<int> structurally_neutral_states(const Eigen::MatrixXd& A, double period,
                                             double tolerance) {
  const double identity = period > 0 ? 1.0 : 0.0;
  std::vector<bool> kept(static_cast<std::size_t>(A.rows()), true);
  std::vector<int> removed;
  // |A_jj - identity| within the tolerance, and either every |A_ij| (nothing still
  // kept reads state j: its column) or every |A_ji| (state j reads nothing still kept:
  // its row, as the chassis' speeds held at 0 on the box) within it.
  auto neutral = [&](Eigen::Index j) {
    if (std::abs(A(j, j) - identity) > tolerance) return false;
    bool column = true, row = true;
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
      if (i == j || !kept[static_cast<std::size_t>(i)]) continue;
      column = column && std::abs(A(i, j)) <= tolerance;
      row = row && std::abs(A(j, i)) <= tolerance;
    }
    return column || row;
  };
  for (bool again = true; again;) {  // removing one may free another (the heading after x, y)
    again = false;
    for (Eigen::Index j = 0; j < A.rows(); ++j)
      if (kept[static_cast<std::size_t>(j)] && neutral(j)) {
        kept[static_cast<std::size_t>(j)] = false;
        removed.push_back(static_cast<int>(j));
        again = true;
      }
  }
  return removed;
}

StabilityResult analyse_stability(LoadedDiagram& loaded, const StabilityOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  StabilityResult r;
  r.diagram = loaded.name;
  r.at = std::isnan(o.at) ? loaded.time.duration : o.at;
  if (!(r.at >= 0) || !std::isfinite(r.at))
    throw InputError(fmt::format("--at {}: the operating time must be a time >= 0 s", r.at));
  SimOptions opt = loaded.time;
  opt.wall_clock = false;
  opt.duration = r.at + 1e4;  // room for the perturbed periods (the time base's limit only)
  if (!find_solver(opt.solver).fixed_step) {
    opt.rtol = std::min(opt.rtol, o.rtol);
    opt.atol = std::min(opt.atol, o.atol);
  }
  for (const auto& slot : loaded.diagram->slots)
    if (slot.block->needs_wall_clock())
      throw InputError(fmt::format(
          "block '{}' ({}) runs against the wall clock (hardware I/O): a stability analysis "
          "needs a simulated diagram",
          slot.name, slot.type));
  Simulator sim(*loaded.diagram, opt);
  Eigen::MatrixXd A;
  std::vector<std::string> names;
  try {
    sim.begin();
    if (r.at > 0) sim.advance(r.at);
    r.at = sim.time();
    sim.freeze_sources();
    r.frozen_sources = sim.frozen_sources();
    const std::int64_t period_ticks = sim.hyperperiod_ticks();
    r.period = period_ticks > 0 ? sim.hyperperiod() : 0.0;
    if (period_ticks > 0)
      sampled_linearisation(sim, period_ticks, o, r, A, names);
    else
      continuous_linearisation(sim, o, r, A, names);
  } catch (const DivergenceError& e) {
    sim.end(false);
    throw RuntimeError(fmt::format(
        "{}\n(the diagram diverged on its way to the operating point at t = {} s or in a "
        "perturbed period: analyse an earlier time with --at)",
        e.what(), r.at));
  } catch (...) {
    sim.end(false);
    throw;
  }
  sim.end(true);
  r.fixed_point = r.drift < 1e-6;
  r.modes = modes_of(A, r.period, names, o.states_per_mode);
  r.growth_rate = r.modes.empty() ? -std::numeric_limits<double>::infinity()
                                  : r.modes.front().growth_rate;
  without_neutral(A, names, o, !find_solver(opt.solver).fixed_step, r);
  r.stable = !(r.growth_rate > o.neutral_growth);
  for (const auto& m : r.modes) r.neutral_modes += std::abs(m.growth_rate) <= o.neutral_growth;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

StabilityResult analyse_stability(const std::string& path, const Registry& registry,
                                  const std::vector<Override>& overrides,
                                  const StabilityOptions& options) {
  std::vector<std::string> noise = load_diagram_file(path, registry, overrides).noise_params;
  std::vector<Override> all = overrides;
  for (const auto& p : noise) all.push_back({p, "0"});
  LoadedDiagram loaded = load_diagram_file(path, registry, all);
  StabilityResult r = analyse_stability(loaded, options);
  r.noise_off = noise;
  return r;
}

namespace {

std::string time_text(double growth, double neutral) {
  if (std::abs(growth) <= neutral) return "neutral";
  return fmt::format("{} {:.4g}", growth > 0 ? "e-fold" : "decay", 1.0 / std::abs(growth));
}

std::string list_text(const std::vector<std::string>& v, std::size_t max = 8) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < max; ++i) s += (i ? ", " : "") + v[i];
  if (v.size() > max) s += fmt::format(" and {} more", v.size() - max);
  return s;
}

std::string json_number(double x) {
  return std::isfinite(x) ? fmt::format("{:.10g}", x) : "null";
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\u{:04x}", c);
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string json_list(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_string(v[i]);
  return s + "]";
}

}  // namespace

std::string stability_text(const StabilityResult& r, int max_modes) {
  const double neutral = StabilityOptions{}.neutral_growth;
  std::string s;
  const std::string method =
      r.period > 0 ? fmt::format("Floquet multipliers of the {} states over the hyperperiod {} s",
                                 r.states, r.period)
                   : fmt::format("eigenvalues of the Jacobian of the {} continuous states",
                                 r.states);
  if (r.modes.empty()) {
    s += fmt::format("{}: no state to linearise at t = {} s\n", r.diagram, r.at);
    return s;
  }
  const StabilityMode& top = r.modes.front();
  const std::string pace = std::abs(top.growth_rate) <= neutral
                               ? ""
                               : fmt::format(" ({} s)", time_text(top.growth_rate, neutral));
  s += fmt::format("{}: {} at t = {} s: the least stable mode {} at {:.4g} 1/s{}{}\n",
                   r.diagram, r.stable ? "STABLE" : "UNSTABLE", r.at,
                   top.growth_rate > neutral ? "grows" : (top.growth_rate < -neutral ? "decays" : "is neutral"),
                   top.growth_rate, pace,
                   r.neutral_modes > 0
                       ? fmt::format("; {} neutral mode(s), |growth| <= {} 1/s", r.neutral_modes,
                                     neutral)
                       : "");
  s += fmt::format("method: {} (computed in {:.2f} s)\n", method, r.seconds);
  s += r.neutral_states.empty()
           ? "structurally neutral states: none\n"
           : fmt::format("without the {} structurally neutral state(s) (nothing else reads them, or "
                         "they read nothing: {}): the largest growth rate is {:.6g} 1/s\n",
                         r.neutral_states.size(), list_text(r.neutral_states, 12),
                         r.growth_rate_without_neutral);
  if (r.fixed_point)
    s += fmt::format("operating point: a fixed point{} (largest relative drift {:.2g} 1/s)\n",
                     r.period > 0 ? " of the period map (a periodic orbit)" : "", r.drift);
  else
    s += fmt::format(
        "operating point: drifting, fastest {} at {:.3g} 1/s relative to its size: a local, "
        "frozen-time linearisation\n",
        r.drift_state, r.drift);
  s += fmt::format("sources frozen at their value at t = {} s: {}\n", r.at,
                   r.frozen_sources.empty() ? "none" : list_text(r.frozen_sources));
  if (!r.noise_off.empty()) s += fmt::format("noise off: {}\n", list_text(r.noise_off));
  if (!r.held_fixed.empty())
    s += fmt::format("held fixed (counts, flags): {}\n", list_text(r.held_fixed));
  s += fmt::format("{:>3}  {:>12}  {:>16}  {:>10}  {:>8}  {:>22}  {}\n", "#", "growth [1/s]",
                   "time [s]", "freq [Hz]", "damping", r.period > 0 ? "multiplier" : "eigenvalue",
                   "states (weight)");
  const int n = std::min<int>(max_modes, static_cast<int>(r.modes.size()));
  for (int i = 0; i < n; ++i) {
    const auto& m = r.modes[i];
    std::string states;
    for (const auto& w : m.states)
      if (w.weight >= 0.01) states += fmt::format("{}{} {:.2f}", states.empty() ? "" : ", ", w.name, w.weight);
    const std::string ev = m.eigenvalue.imag() == 0
                               ? fmt::format("{:.6g}", m.eigenvalue.real())
                               : fmt::format("{:.5g}{:+.5g}i", m.eigenvalue.real(),
                                             m.eigenvalue.imag());
    s += fmt::format("{:>3}  {:>12.5g}  {:>16}  {:>10.4g}  {:>8}  {:>22}  {}\n", i + 1,
                     m.growth_rate, time_text(m.growth_rate, neutral), m.frequency_hz,
                     std::isfinite(m.damping_ratio) ? fmt::format("{:.3f}", m.damping_ratio) : "-",
                     ev, states);
  }
  if (n < static_cast<int>(r.modes.size()))
    s += fmt::format("({} more modes, all decaying faster; --modes N lists more)\n",
                     r.modes.size() - n);
  return s;
}

std::string stability_json(const StabilityResult& r) {
  std::string s = "{\n";
  s += fmt::format("  \"diagram\": {},\n  \"stable\": {},\n  \"growth_rate\": {},\n", json_string(r.diagram),
                   r.stable ? "true" : "false", json_number(r.growth_rate));
  s += fmt::format("  \"period\": {},\n  \"at\": {},\n  \"states\": {},\n", json_number(r.period),
                   json_number(r.at), r.states);
  s += fmt::format("  \"fixed_point\": {},\n  \"drift\": {},\n  \"drift_state\": {},\n",
                   r.fixed_point ? "true" : "false", json_number(r.drift), json_string(r.drift_state));
  s += fmt::format("  \"neutral_modes\": {},\n  \"frozen_sources\": {},\n  \"noise_off\": {},\n",
                   r.neutral_modes, json_list(r.frozen_sources), json_list(r.noise_off));
  s += fmt::format("  \"growth_rate_without_neutral\": {},\n  \"neutral_states\": {},\n",
                   json_number(r.growth_rate_without_neutral), json_list(r.neutral_states));
  s += fmt::format("  \"held_fixed\": {},\n  \"modes\": [", json_list(r.held_fixed));
  for (std::size_t i = 0; i < r.modes.size(); ++i) {
    const auto& m = r.modes[i];
    s += fmt::format(
        "{}\n    {{\"growth_rate\": {}, \"frequency_hz\": {}, \"damping_ratio\": {}, "
        "\"eigenvalue\": [{}, {}], \"states\": [",
        i ? "," : "", json_number(m.growth_rate), json_number(m.frequency_hz),
        json_number(m.damping_ratio), json_number(m.eigenvalue.real()),
        json_number(m.eigenvalue.imag()));
    for (std::size_t j = 0; j < m.states.size(); ++j)
      s += fmt::format("{}{{\"name\": {}, \"weight\": {}}}", j ? ", " : "",
                       json_string(m.states[j].name), json_number(m.states[j].weight));
    s += "]}";
  }
  s += "\n  ]\n}\n";
  return s;
}

ThresholdResult find_threshold(const std::string& path, const Registry& registry,
                               const std::vector<Override>& overrides, const std::string& key,
                               double lo, double hi, double tolerance,
                               const StabilityOptions& options, int scan) {
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi) || !(tolerance > 0))
    throw InputError(fmt::format(
        "--threshold {}={}:{}: give a range LO:HI with LO < HI (and a positive tolerance)", key,
        lo, hi));
  if (scan == 1 || scan < 0)
    throw InputError(fmt::format("--scan {}: give at least 2 points (or 0 for none)", scan));
  ThresholdResult t;
  t.key = key;
  auto unstable_at = [&](double value, bool in_scan) {
    std::vector<Override> o = overrides;
    o.push_back({key, fmt::format("{:.17g}", value)});
    const double g = analyse_stability(path, registry, o, options).growth_rate;
    t.samples.push_back({value, g, in_scan});
    return g > options.neutral_growth;
  };
  // The starting bracket: the two ends, or the first change of verdict along the scan.
  double a = lo, b = hi;
  bool a_unstable = false, b_unstable = false;
  if (scan >= 2) {
    std::vector<bool> verdict;
    for (int i = 0; i < scan; ++i)
      verdict.push_back(unstable_at(lo + (hi - lo) * i / (scan - 1), true));
    a_unstable = b_unstable = verdict.front();
    for (int i = 1; i < scan; ++i)
      if (verdict[i] != verdict[i - 1]) {
        a = lo + (hi - lo) * (i - 1) / (scan - 1), b = lo + (hi - lo) * i / (scan - 1);
        a_unstable = verdict[i - 1], b_unstable = verdict[i];
        break;
      }
  } else {
    a_unstable = unstable_at(lo, false);
    b_unstable = unstable_at(hi, false);
  }
  if (a_unstable == b_unstable)
    throw InputError(fmt::format(
        "--threshold {}: the diagram is {} at both ends ({} and {}){}; give a range that "
        "brackets the change",
        key, a_unstable ? "unstable" : "stable", lo, hi,
        scan >= 2 ? fmt::format(" and at all {} scan points", scan) : ""));
  double stable = a_unstable ? b : a, unstable = a_unstable ? a : b;
  while (std::abs(unstable - stable) > tolerance) {
    const double mid = 0.5 * (stable + unstable);
    (unstable_at(mid, false) ? unstable : stable) = mid;
  }
  t.stable_at = stable;
  t.unstable_at = unstable;
  return t;
}

namespace {

std::vector<ThresholdSample> by_value(std::vector<ThresholdSample> v) {
  std::sort(v.begin(), v.end(), [](const ThresholdSample& a, const ThresholdSample& b) {
    return a.value < b.value;
  });
  return v;
}

}  // namespace

std::string threshold_text(const ThresholdResult& t) {
  std::string s = fmt::format("threshold of {}: stable at {:.6g}, unstable at {:.6g}\n", t.key,
                              t.stable_at, t.unstable_at);
  s += fmt::format("{:>14}  {:>14}\n", t.key, "growth [1/s]");
  for (const auto& p : by_value(t.samples))
    s += fmt::format("{:>14.6g}  {:>14.6g}{}\n", p.value, p.growth_rate, p.scan ? "  (scan)" : "");
  return s;
}

std::string threshold_json(const ThresholdResult& t) {
  std::string s = fmt::format("{{\n  \"key\": {},\n  \"stable_at\": {},\n  \"unstable_at\": {},\n  \"samples\": [",
                              json_string(t.key), json_number(t.stable_at), json_number(t.unstable_at));
  for (std::size_t i = 0; i < t.samples.size(); ++i)
    s += fmt::format("{}{{\"value\": {}, \"growth_rate\": {}, \"scan\": {}}}", i ? ", " : "",
                     json_number(t.samples[i].value), json_number(t.samples[i].growth_rate),
                     t.samples[i].scan ? "true" : "false");
  return s + "]\n}\n";
}

std::string threshold_figure_script(const ThresholdResult& t, const std::string& figure_path) {
  std::string scan = "$scan << EOD\n", bisection = "$bisection << EOD\n";
  for (const auto& p : by_value(t.samples))
    if (std::isfinite(p.growth_rate))  // no mode at all: nothing to draw
      (p.scan ? scan : bisection) += fmt::format("{:.10g} {:.10g}\n", p.value, p.growth_rate);
  std::string script = scan + "EOD\n" + bisection + "EOD\n";
  script += fmt::format("set terminal {} size 900,600 noenhanced\nset output \"{}\"\n",
                        terminal_for(figure_path), figure_path);
  script += fmt::format(
      "set title \"largest growth rate against {}: stable at {:.6g}, unstable at {:.6g}\"\n",
      t.key, t.stable_at, t.unstable_at);
  script += fmt::format("set xlabel \"{}\"\nset ylabel \"growth rate [1/s]\"\nset grid\n", t.key);
  script += "set key left top\n";
  script += fmt::format(
      "set arrow from {0:.10g}, graph 0 to {0:.10g}, graph 1 nohead lc rgb \"#2060c0\" dt 2\n"
      "set arrow from {1:.10g}, graph 0 to {1:.10g}, graph 1 nohead lc rgb \"#c00000\" dt 2\n",
      t.stable_at, t.unstable_at);
  const bool has_scan = scan.size() > std::string("$scan << EOD\n").size();
  script += "plot 0 with lines lc rgb \"#888888\" title \"growth 0\"";
  if (has_scan)
    script += ", $scan using 1:2 with linespoints pt 7 lc rgb \"#404040\" title \"scan\"";
  script += ", $bisection using 1:2 with points pt 2 ps 1.5 lc rgb \"#c00000\" title \"bisection\"\n";
  return script;
}

void plot_threshold(const ThresholdResult& t, const std::string& figure_path) {
  run_gnuplot(threshold_figure_script(t, figure_path), figure_path);
}

void plot_stability_spectrum(const StabilityResult& r, const std::string& figure_path) {
  const std::string terminal = terminal_for(figure_path);
  const bool sampled = r.period > 0;
  std::string script = fmt::format("set terminal {} size 800,700 noenhanced\nset output \"{}\"\n", terminal,
                                   figure_path);
  script += fmt::format(
      "set title \"{}: {} at t = {} s ({})\"\nset grid\n", r.diagram,
      sampled ? fmt::format("Floquet multipliers over {} s", r.period) : "eigenvalues", r.at,
      r.stable ? "stable" : "unstable");
  // Equal axes (circles look round) unless the spread is extreme (a multiplier of
  // thousands next to the unit circle; gnuplot warns and draws a sliver).
  double re = sampled ? 1.0 : 0.0, im = sampled ? 1.0 : 0.0;
  for (const auto& m : r.modes)
    re = std::max(re, std::abs(m.eigenvalue.real())), im = std::max(im, std::abs(m.eigenvalue.imag()));
  if (im > 0 && re / im < 20 && im / re < 20) script += "set size ratio -1\n";
  script += sampled ? "set xlabel \"Re mu\"\nset ylabel \"Im mu\"\n"
                    : "set xlabel \"Re lambda [1/s]\"\nset ylabel \"Im lambda [1/s]\"\n";
  script += "$modes << EOD\n";
  for (const auto& m : r.modes) {  // each pair once in the result: draw both halves
    script += fmt::format("{:.10g} {:.10g}\n", m.eigenvalue.real(), m.eigenvalue.imag());
    if (m.eigenvalue.imag() != 0)
      script += fmt::format("{:.10g} {:.10g}\n", m.eigenvalue.real(), -m.eigenvalue.imag());
  }
  script += "EOD\n";
  if (sampled) {
    script += "set parametric\nset trange [0:2*pi]\nset samples 400\n";
    script += "plot cos(t), sin(t) with lines lc rgb \"#888888\" title \"unit circle\", "
              "$modes using 1:2 with points pt 2 ps 1.5 lc rgb \"#c00000\" title \"mu\"\n";
  } else {
    script += "set arrow from 0, graph 0 to 0, graph 1 nohead lc rgb \"#888888\"\n";
    script += "plot $modes using 1:2 with points pt 2 ps 1.5 lc rgb \"#c00000\" title \"lambda\"\n";
  }
  run_gnuplot(script, figure_path);
}

}  // namespace aidrive
