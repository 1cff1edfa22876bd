// The stages of `aidrive tune`: for each, NLopt on the stage's parameters scaled to
// [0, 1] (log scale where asked): the start, a global phase (CRS2 or ESCH, seeded)
// and a local one (BOBYQA or Sbplx) from the best point so far, within the budget.
#include <fmt/format.h>

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "analysis/tune.hpp"
#include "engine/errors.hpp"

namespace aidrive {

namespace {

using Clock = std::chrono::steady_clock;

double to_value(const TuneParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (p.log) return std::exp(std::log(p.min) + u * (std::log(p.max) - std::log(p.min)));
  return p.min + u * (p.max - p.min);
}

double to_unit(const TuneParameter& p, double v) {
  if (p.log) return (std::log(v) - std::log(p.min)) / (std::log(p.max) - std::log(p.min));
  return (v - p.min) / (p.max - p.min);
}

// Thrown by the objective to end an NLopt run: its budget is spent, the user stopped,
// or the points of a batch are all known.
struct PhaseOver {};

// CRS2's initial population, NLopt's default 10 (n + 1), set explicitly so that the
// batch below and NLopt agree on it.
unsigned crs2_population(unsigned n) { return 10 * (n + 1); }

// How many of a phase's requests from the k-th (0-based) on NLopt makes without
// looking at the values of those before them, so that they can be simulated as one
// batch: CRS2 asks for its whole initial population (the start, then random points),
// ESCH (NLopt's esch.c) for its 40 parents, then 60 offspring per generation, each
// generation made from the values of the previous ones. After its population CRS2,
// like the local methods (BOBYQA, Sbplx), asks one point at a time from the values so far.
std::size_t independent_from(nlopt::algorithm alg, std::size_t k, unsigned n) {
  if (alg == nlopt::GN_CRS2_LM && k < crs2_population(n)) return crs2_population(n) - k;
  if (alg == nlopt::GN_ESCH) return k < 40 ? 40 - k : 60 - (k - 40) % 60;
  return 1;
}

// One stage. Evaluations are batch-synchronous: NLopt runs with an objective that
// answers what is known (journaled); at its first unknown request it collects that
// and the following requests that NLopt makes without looking at their values
// (independent_from; each answered with a placeholder), stops NLopt, simulates them
// as one batch, and runs NLopt again from the same seed. NLopt then asks the same
// points in the same order and gets every answer it asked for from the journal: the
// sequence of real requests, hence the result, is that of a one-at-a-time run and
// depends neither on --jobs nor on the executor.
class StageRun {
 public:
  StageRun(const TuneSpec& spec, int stage, const Registry& registry, const TuneOptions& opt,
           Journal& journal, std::vector<double> current, TuneResult& total)
      : spec_(spec),
        stage_(stage),
        st_(spec.stages[static_cast<std::size_t>(stage)]),
        registry_(registry),
        opt_(opt),
        journal_(journal),
        total_(total) {
    result_.start = current;
    result_.best = current;
    const double scale = std::max(opt.budget_scale, 0.0);
    max_evals_ = st_.budget.evaluations > 0
                     ? std::max(1, static_cast<int>(std::lround(st_.budget.evaluations * scale)))
                     : 0;
    seconds_ = st_.budget.seconds * scale;
  }

  StageResult run() {
    t0_ = Clock::now();
    const std::size_t n = st_.parameters.size();
    std::vector<double> u(n);
    for (std::size_t i = 0; i < n; ++i)
      u[i] = to_unit(spec_.parameters[st_.parameters[i]], result_.start[st_.parameters[i]]);
    phase_ = "start";
    alg_ = nlopt::LN_SBPLX;  // one point: a batch of one
    in_batches([&] {
      try {
        objective(u);
      } catch (const PhaseOver&) {
      }
    });
    if (result_.best_eval.input_error && stage_ == 0)
      throw InputError("the start evaluation failed: " + result_.best_eval.error);
    // Budget shares: global_share of what is left after the start.
    const int left = max_evals_ > 0 ? max_evals_ - result_.evaluations : 0;
    const int global_evals = spec_.local == "none"    ? left
                             : spec_.global == "none" ? 0
                                                      : static_cast<int>(left * spec_.global_share);
    const double global_seconds = spec_.local == "none"    ? seconds_
                                  : spec_.global == "none" ? 0
                                                           : seconds_ * spec_.global_share;
    if (spec_.global != "none" && !stopped())
      phase(spec_.global == "crs2" ? nlopt::GN_CRS2_LM : nlopt::GN_ESCH, "global", global_evals,
            global_seconds, u);
    if (spec_.local != "none" && !stopped()) {
      std::vector<double> best(n);
      for (std::size_t i = 0; i < n; ++i)
        best[i] = to_unit(spec_.parameters[st_.parameters[i]], result_.best[st_.parameters[i]]);
      // BOBYQA needs two dimensions in NLopt; one parameter is searched by Sbplx.
      const auto alg = spec_.local == "bobyqa" && n >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_SBPLX;
      phase(alg, "local", 0, 0, best);
    }
    result_.wall_seconds = std::chrono::duration<double>(Clock::now() - t0_).count();
    return result_;
  }

  bool stopped() const { return interrupted_ || (opt_.stop && opt_.stop->load()); }
  bool interrupted() const { return interrupted_; }

 private:
  // Runs `attempt` (one NLopt run) until it asks for nothing unknown: after each
  // attempt that collected a batch, the batch is simulated and the attempt repeated.
  template <class F>
  void in_batches(F attempt) {
    asked_.clear();
    while (true) {
      calls_ = 0;
      collecting_ = false;
      pending_.clear();
      pending_index_.clear();
      attempt();
      if (pending_.empty() || stopped()) return;
      simulate_batch();
      if (interrupted_) return;
    }
  }

  // One NLopt phase; `evals`/`seconds` 0 = up to the stage's budget.
  void phase(nlopt::algorithm alg, const char* name, int evals, double seconds,
             std::vector<double> x) {
    phase_ = name;
    alg_ = alg;
    phase_evals_ = evals > 0 ? result_.evaluations + evals : 0;
    phase_deadline_ = seconds > 0 ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                        std::chrono::duration<double>(seconds))
                                  : Clock::time_point::max();
    if (evals == 0 && seconds == 0 && std::string(name) == "global") return;
    for (double& v : x) v = std::clamp(v, 0.0, 1.0);
    in_batches([&] { optimise(alg, name, x); });
  }

  // One NLopt run from `x`, seeded afresh: every run of a phase asks the same points.
  void optimise(nlopt::algorithm alg, const char* name, std::vector<double> x) {
    const unsigned n = static_cast<unsigned>(x.size());
    nlopt::opt o(alg, n);
    nlopt::srand(spec_.seed + static_cast<unsigned long>(stage_));
    o.set_lower_bounds(std::vector<double>(n, 0.0));
    o.set_upper_bounds(std::vector<double>(n, 1.0));
    if (alg == nlopt::GN_CRS2_LM) o.set_population(crs2_population(n));
    o.set_min_objective(
        [](unsigned, const double* u, double*, void* self) {
          auto* run = static_cast<StageRun*>(self);
          try {
            return run->objective(std::vector<double>(u, u + run->st_.parameters.size()));
          } catch (const PhaseOver&) {
            throw nlopt::forced_stop();
          }
        },
        this);
    if (alg == nlopt::LN_BOBYQA || alg == nlopt::LN_SBPLX) {
      o.set_initial_step(0.1);
      o.set_xtol_abs(1e-4);  // of the unit interval: finer than any tuning needs
    }
    o.set_maxeval(1 << 30);  // the budget is ours (objective throws PhaseOver)
    double f = 0;
    try {
      o.optimize(x, f);
    } catch (const nlopt::forced_stop&) {
    } catch (const nlopt::roundoff_limited&) {
    } catch (const std::runtime_error& e) {
      if (opt_.message && !collecting_)
        opt_.message(fmt::format("{} phase ended: {}", name, e.what()));
    }
  }

  // The parameters' values at unit point u. A point met before (the start, the local
  // phase's first point: the best one) keeps its exact values, which the unit scale's
  // round trip would change in the last digit.
  std::vector<double> values_at(const std::vector<double>& u) {
    if (const auto it = values_of_.find(u); it != values_of_.end()) return it->second;
    std::vector<double> values = result_.start;  // the parameters outside the stage
    if (phase_ != "start")
      for (std::size_t i = 0; i < u.size(); ++i)
        values[st_.parameters[i]] = to_value(spec_.parameters[st_.parameters[i]], u[i]);
    values_of_.emplace(u, values);
    return values;
  }

  // The penalised objective at unit coordinates u of the stage's parameters, as NLopt
  // asks for it: known, or collected into the batch (a placeholder answer).
  double objective(const std::vector<double>& u) {
    const std::size_t k = calls_++;
    if (collecting_) return collect(u, k);
    if (k < asked_.size()) {  // asked and answered in an earlier run of this phase
      if (asked_[k].first != u)
        throw RuntimeError("NLopt did not repeat its requests with the same seed");
      return asked_[k].second;
    }
    if (opt_.stop && opt_.stop->load()) {
      interrupted_ = true;
      throw PhaseOver{};
    }
    const bool budget_spent =
        (max_evals_ > 0 && result_.evaluations >= max_evals_) ||
        (seconds_ > 0 && std::chrono::duration<double>(Clock::now() - t0_).count() >= seconds_);
    if (budget_spent || (phase_evals_ > 0 && result_.evaluations >= phase_evals_) ||
        Clock::now() >= phase_deadline_)
      throw PhaseOver{};
    const std::vector<double> values = values_at(u);
    if (auto known = journal_.find(stage_, values)) {
      record(values, *known);
      asked_.emplace_back(u, known->penalised);
      return known->penalised;
    }
    // The first unknown point: it and those NLopt asks next without their values.
    collecting_ = true;
    batch_first_ = k;
    std::size_t size = independent_from(alg_, k, static_cast<unsigned>(u.size()));
    if (max_evals_ > 0) size = std::min<std::size_t>(size, max_evals_ - result_.evaluations);
    if (phase_evals_ > 0) size = std::min<std::size_t>(size, phase_evals_ - result_.evaluations);
    batch_end_ = k + std::max<std::size_t>(size, 1);
    return collect(u, k);
  }

  // A request of the batch; past its end NLopt is stopped (CRS2 keeps asking for its
  // population after a forced stop: those requests are ignored).
  double collect(const std::vector<double>& u, std::size_t k) {
    if (k >= batch_end_) throw PhaseOver{};
    const std::vector<double> values = values_at(u);
    const bool known = journal_.find(stage_, values).has_value() ||
                       std::find(pending_.begin(), pending_.end(), values) != pending_.end();
    if (!known) {
      pending_.push_back(values);
      pending_index_.push_back(result_.evaluations + static_cast<int>(k - batch_first_));
    }
    if (k + 1 >= batch_end_) throw PhaseOver{};
    return 0;  // a placeholder: NLopt's next requests do not depend on it
  }

  // The collected points, simulated as one batch; each journaled as it ends.
  void simulate_batch() {
    ++result_.batches;
    batch_size_ = pending_.size();
    batch_done_ = 0;
    auto done = [&](std::size_t i, const Evaluation& ended) {
      Evaluation e = ended;
      e.phase = phase_;
      e.index = pending_index_[i];
      journal_.write(e);
      ++result_.simulated;
      ++total_.simulated;
      ++batch_done_;
      progress();
    };
    try {
      evaluate_batch(spec_, stage_, pending_, registry_, opt_,
                     spec_.out_dir + "/evaluation-" + std::to_string(stage_), done);
    } catch (const StudyInterrupted&) {
      interrupted_ = true;
    }
    batch_size_ = 0;
  }

  // Counts a real request (in NLopt's order) and keeps the best.
  void record(const std::vector<double>& values, const Evaluation& e) {
    ++result_.evaluations;
    if (result_.best_eval.values.empty() || e.penalised < result_.best_eval.penalised) {
      result_.best_eval = e;
      result_.best = values;
    }
    result_.best_so_far.push_back(result_.best_eval.penalised);
    progress();
  }

  void progress() const {
    if (!opt_.progress) return;
    const double wall = std::chrono::duration<double>(Clock::now() - t0_).count();
    const double rate = result_.evaluations / std::max(wall, 1e-9);
    std::string eta;
    if (result_.evaluations == 0)
      eta = "";  // no rate yet (the start's batch)
    else if (max_evals_ > 0)
      eta = fmt::format(", ETA {:.0f} s", (max_evals_ - result_.evaluations) / std::max(rate, 1e-9));
    else if (seconds_ > 0)
      eta = fmt::format(", ETA {:.0f} s", std::max(0.0, seconds_ - wall));
    opt_.progress(fmt::format(
        "stage {}/{} '{}' {}: {} evaluations{} ({} simulated), best {:.6g}{}, {:.2f} evals/s{}{}",
        stage_ + 1, spec_.stages.size(), st_.name, phase_, result_.evaluations,
        max_evals_ > 0 ? fmt::format(" of {}", max_evals_) : "", result_.simulated,
        result_.best_eval.penalised,
        result_.best_eval.status == "ok" ? "" : " (" + result_.best_eval.status + ")", rate, eta,
        batch_size_ > 1 ? fmt::format("; batch {}/{}", batch_done_, batch_size_) : ""));
  }

  const TuneSpec& spec_;
  int stage_;
  const TuneStage& st_;
  const Registry& registry_;
  const TuneOptions& opt_;
  Journal& journal_;
  TuneResult& total_;
  StageResult result_;
  int max_evals_ = 0, phase_evals_ = 0;
  double seconds_ = 0;
  Clock::time_point t0_, phase_deadline_ = Clock::time_point::max();
  std::string phase_;
  nlopt::algorithm alg_ = nlopt::LN_SBPLX;
  bool interrupted_ = false;
  std::map<std::vector<double>, std::vector<double>> values_of_;  ///< unit point -> values
  std::vector<std::pair<std::vector<double>, double>> asked_;     ///< this phase's answered requests
  std::size_t calls_ = 0;                 ///< requests in the current NLopt run
  bool collecting_ = false;               ///< past the first unknown request
  std::size_t batch_first_ = 0, batch_end_ = 0;  ///< its requests [first, end)
  std::vector<std::vector<double>> pending_;     ///< the batch's unknown points
  std::vector<int> pending_index_;               ///< their evaluation index in the stage
  std::size_t batch_size_ = 0, batch_done_ = 0;  ///< while a batch is simulated
};

}  // namespace

TuneResult run_tune(const TuneSpec& spec, const Registry& registry, const TuneOptions& opt) {
  TuneResult total;
  for (const auto& p : spec.parameters) total.start.push_back(p.start);
  std::vector<double> current = total.start;
  Journal journal(spec, opt.resume);
  if (opt.resume && opt.message)
    opt.message(fmt::format("resuming: {} journaled evaluations to replay", journal.replayable()));
  for (std::size_t k = 0; k < spec.stages.size(); ++k) {
    StageRun run(spec, static_cast<int>(k), registry, opt, journal, current, total);
    total.stages.push_back(run.run());
    current = total.stages.back().best;
    if (run.stopped()) {
      total.interrupted = true;
      break;
    }
  }
  total.best = current;
  if (!total.stages.empty()) {
    const Evaluation& last = total.stages.back().best_eval;
    total.feasible = last.status == "ok";
    double worst = 0;
    for (const auto& [label, v] : last.violations)
      if (v > worst) worst = v, total.binding = label;
    if (last.status == "failed") total.binding = last.error;
  }
  return total;
}

}  // namespace aidrive
