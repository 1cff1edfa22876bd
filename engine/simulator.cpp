#include "engine/simulator.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <numeric>
#include <thread>

#include "engine/diagram_jacobian.hpp"
#include "engine/divergence.hpp"
#include "engine/errors.hpp"
#include "engine/hit_trigger.hpp"
#include "engine/rational.hpp"
#include "engine/signal_ref.hpp"
#include "engine/solvers/solver.hpp"

namespace aidrive {

namespace {
// Every element finite and within [-bound, bound] (engine/divergence.hpp).
template <class V>
bool within(const V& v, double bound) {
  return within_bound(v.data(), v.size(), bound);
}
}  // namespace

struct Simulator::Impl final : OdeSystem {
  Diagram& d;
  SimOptions opt;

  // Per slot run-time data (sized once, never reallocated during a run).
  struct Run {
    std::vector<Vector> y;         // outputs
    std::vector<const Vector*> u;  // inputs: pointers into sources' outputs
    Vector xd, xd_next;            // discrete state
    int schedule = -1;             // index into the time base, -1 = continuous
    bool feeds_ode = false;        // discrete outputs reach a continuous state
    std::vector<Vector> held;      // last outputs seen by the ODE (feeds_ode only)
  };
  std::vector<Run> run;
  // What an instant visits, fixed when the diagram is prepared: every slot in
  // execution order with its schedule (-1: continuous, every instant), the
  // discrete slots (their updates), and the slots with state (the divergence
  // check after the updates).
  struct Visit {
    int slot, schedule;
    bool frozen = false;  // output_pass: a frozen source (the `frozen` flag below)
  };
  std::vector<Visit> output_pass, update_pass;
  std::vector<int> stateful;
  std::vector<double> bounds;         // per slot: its divergence bound (its own, or time.bound)
  std::vector<int> continuous_order;  // order restricted to continuous slots
  std::vector<std::vector<int>> consumers;  // slots that read an output of each slot
  std::unique_ptr<TimeBase> timebase;
  int log_schedule = -1;
  // Per schedule (the log's last): its first hit at or after the instant being
  // processed, and whether it hits there (mark_hits). Kept up to date as the ticks
  // advance, so a step costs no integer division; recomputed after a jump.
  std::vector<std::int64_t> due;
  std::vector<char> hit;
  double min_period = 0.0;
  HitTrigger trigger;  // wall clock: blocks release the next hit early
  // Sources held at their value (Simulator::freeze_sources): skipped in every
  // output pass, their events ignored.
  std::vector<char> frozen;
  // Stepping (Simulator::begin/advance): the instant the run stands before.
  std::int64_t step_tick = 0;
  bool step_reinit = false;
  // The state was replaced (restore, set_state_vector): the solver restarts.
  bool step_restart = false;

  // Continuous state.
  Vector xc;
  // The last major step: the start of the interval being integrated (a hit or an
  // event), or the hit being processed. Blocks decide their discontinuous modes
  // from it (Context::mode_time), so modes hold through the solver's stages.
  double t_major = 0.0;
  const SolverInfo& solver_info;
  std::unique_ptr<Solver> solver;  // none without continuous state
  std::unique_ptr<DiagramJacobian> diagram_jacobian;  // sized in prepare()
  std::string bad_derivative;

  // Logging.
  LogSink* sink = nullptr;
  struct Column {
    int slot, port, index;
  };
  std::vector<Column> columns;
  std::vector<double> row;

  RunStats stats;

  static constexpr double max_ticks = 4e18;  // below 2^63, with room for the next hit

  Impl(Diagram& diagram, SimOptions o)
      : d(diagram), opt(o), solver_info(find_solver(opt.solver)) {
    prepare();
  }

  void prepare() {
    const int n = static_cast<int>(d.slots.size());
    run.resize(n);
    bounds.resize(n);
    for (int s = 0; s < n; ++s) bounds[s] = d.slots[s].bound > 0 ? d.slots[s].bound : opt.bound;
    int schedules = 0;
    for (int s = 0; s < n; ++s) {
      auto& slot = d.slots[s];
      auto& r = run[s];
      for (int size : slot.out_sizes) r.y.push_back(Vector::Zero(size));
      r.xd = Vector::Zero(slot.xd_size);
      r.xd_next = Vector::Zero(slot.xd_size);
      // The discrete blocks' schedules, in slot order; the log's is the last
      // (build_timebase makes the time base once the log rate is known).
      if (slot.block->sample_time().is_discrete()) r.schedule = schedules++;
    }
    for (int s = 0; s < n; ++s)
      for (const auto& [src, port] : d.slots[s].sources) run[s].u.push_back(&run[src].y[port]);
    for (int s : d.order)
      if (run[s].schedule < 0) continuous_order.push_back(s);
    for (int s : d.order) output_pass.push_back({s, run[s].schedule});
    for (int s = 0; s < n; ++s) {
      if (run[s].schedule >= 0) update_pass.push_back({s, run[s].schedule});
      if (d.slots[s].xc_size > 0 || d.slots[s].xd_size > 0) stateful.push_back(s);
    }
    log_schedule = schedules;
    frozen.assign(n, 0);
    mark_ode_inputs();
    xc = Vector::Zero(d.xc_total);
    std::vector<DiagramJacobian::SlotRun> io;
    for (auto& r : run) io.push_back({&r.y, &r.u, &r.xd, r.schedule < 0});
    diagram_jacobian = std::make_unique<DiagramJacobian>(d, continuous_order, std::move(io));
  }

  void build_timebase(double log_rate) {
    std::vector<double> rates, offsets;
    std::vector<std::string> names;
    for (std::size_t s = 0; s < run.size(); ++s)
      if (run[s].schedule >= 0) {
        const SampleTime& st = d.slots[s].block->sample_time();
        rates.push_back(st.rate);
        offsets.push_back(st.offset);
        names.push_back("block '" + d.slots[s].name + "'");
      }
    rates.push_back(log_rate);
    offsets.push_back(0.0);
    names.push_back("log");
    timebase = std::make_unique<TimeBase>(rates, offsets, names);
    due.assign(rates.size(), -1);  // unknown: mark_hits computes it
    hit.assign(rates.size(), 0);
    // The run's last tick must fit the integer time base (floor_ticks would overflow).
    const double per_second = static_cast<double>(timebase->ticks_per_second());
    if (!(opt.duration * per_second < max_ticks))
      throw InputError(fmt::format(
          "time.duration = {} s is too long for the exact time base of these rates (a tick "
          "of 1/{} s): at most {:.4g} s",
          opt.duration, timebase->ticks_per_second(), max_ticks / per_second));
    min_period = 1.0 / log_rate;
    for (std::size_t i = 0; i + 1 < rates.size(); ++i)
      min_period = std::min(min_period, 1.0 / rates[i]);
  }

  // A discrete output matters to the solver if it reaches, through continuous
  // blocks, a block with continuous state.
  // The slots with continuous state that slot s's outputs reach along wires
  // through continuous blocks (a discrete block holds its output: it ends a path).
  std::vector<int> continuous_states_reached(int s) const {
    const int n = static_cast<int>(d.slots.size());
    std::vector<int> reached, stack = consumers[s], seen(n, 0);
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      if (seen[c] || run[c].schedule >= 0) continue;
      seen[c] = 1;
      if (d.slots[c].xc_size > 0) reached.push_back(c);
      stack.insert(stack.end(), consumers[c].begin(), consumers[c].end());
    }
    return reached;
  }

  void mark_ode_inputs() {
    const int n = static_cast<int>(d.slots.size());
    consumers.assign(n, {});
    for (int s = 0; s < n; ++s)
      for (const auto& src : d.slots[s].sources) consumers[src.first].push_back(s);
    for (int s = 0; s < n; ++s) {
      if (run[s].schedule < 0) continue;
      run[s].feeds_ode = !continuous_states_reached(s).empty();
      if (run[s].feeds_ode) run[s].held = run[s].y;
    }
  }

  // The block structure of the Jacobian: slot a's states reach slot b's
  // derivatives within an interval if a wire path through continuous blocks
  // leads from a to b (discrete outputs are held, so they cut it). Groups are
  // the strongly connected components of that graph, sources first, so the
  // Jacobian is block lower triangular in their order (Tarjan's algorithm).
  BlockTriangular jacobian_blocks() const {
    const int n = static_cast<int>(d.slots.size());
    std::vector<std::vector<int>> reach(n);
    for (int s = 0; s < n; ++s)
      if (d.slots[s].xc_size > 0) reach[s] = continuous_states_reached(s);
    std::vector<int> index(n, -1), low(n, 0), on_stack(n, 0), stack;
    std::vector<std::vector<int>> groups;  // sinks first, as Tarjan finds them
    int counter = 0;
    std::function<void(int)> visit = [&](int v) {
      index[v] = low[v] = counter++;
      stack.push_back(v);
      on_stack[v] = 1;
      for (int w : reach[v]) {
        if (index[w] < 0) {
          visit(w);
          low[v] = std::min(low[v], low[w]);
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
      }
      if (low[v] == index[v]) {
        groups.emplace_back();
        int w = -1;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          groups.back().push_back(w);
        } while (w != v);
      }
    };
    for (int s = 0; s < n; ++s)
      if (d.slots[s].xc_size > 0 && index[s] < 0) visit(s);
    BlockTriangular st;
    for (auto g = groups.rbegin(); g != groups.rend(); ++g) {
      long size = 0;
      for (int slot : *g)
        for (int i = 0; i < d.slots[slot].xc_size; ++i, ++size)
          st.order.push_back(d.slots[slot].xc_offset + i);
      st.sizes.push_back(size);
    }
    return st;
  }

  Context context(int s, double t, const double* x) const {
    const auto& slot = d.slots[s];
    return Context{t, std::span<const Vector* const>(run[s].u.data(), run[s].u.size()),
                   ConstVecMap(x ? x + slot.xc_offset : nullptr, slot.xc_size),
                   ConstVecMap(run[s].xd.data(), slot.xd_size), t_major};
  }

  [[noreturn]] void block_failed(int s, double t, const char* what, const std::exception& e) {
    throw RuntimeError(fmt::format("block '{}' ({}) failed in {} at t = {} s: {}", d.slots[s].name,
                                   d.slots[s].type, what, t, e.what()));
  }

  void call_output(int s, double t, const double* x) {
    try {
      d.slots[s].block->output(context(s, t, x), run[s].y);
    } catch (const RuntimeError&) {
      throw;
    } catch (const std::exception& e) {
      block_failed(s, t, "output", e);
    }
  }

  // "block 'p' (type): output 'out'[0] = 1.2e+06 exceeds the divergence bound 1e+06 at t = ..."
  template <class V>
  [[noreturn]] void diverged(int s, const std::string& what, const V& v, double t) const {
    const auto& slot = d.slots[s];
    const Eigen::Index i = first_outside_bound(v.data(), v.size(), bounds[s]);
    const double x = v[i];
    const std::string problem =
        std::isfinite(x) ? fmt::format("= {:.6g} exceeds the divergence bound {:g}", x, bounds[s])
                         : fmt::format("is not finite ({})", x);
    throw DivergenceError(fmt::format(
        "block '{}' ({}): {}[{}] {} at t = {} s; the simulation diverged (if such values are "
        "expected, raise time.bound or the block's bound)",
        slot.name, slot.type, what, i, problem, t));
  }

  void check_outputs(int s, double t) const {
    const double bound = bounds[s];
    for (const Vector& y : run[s].y)
      if (!within(y, bound)) {
        const std::size_t p = static_cast<std::size_t>(&y - run[s].y.data());
        diverged(s, fmt::format("output '{}'", d.slots[s].block->outputs()[p].name), y, t);
      }
  }

  void check_states(double t) const {
    for (int s : stateful) {
      const auto& slot = d.slots[s];
      const auto x = xc.segment(slot.xc_offset, slot.xc_size);
      if (slot.xc_size > 0 && !within(x, bounds[s])) diverged(s, "continuous state", x, t);
      if (slot.xd_size > 0 && !within(run[s].xd, bounds[s]))
        diverged(s, "discrete state", run[s].xd, t);
    }
  }

  // ---- continuous part (the OdeSystem the solver integrates): outputs of
  // continuous blocks, then derivatives.
  int size() const override { return d.xc_total; }
  const std::string& failure() const override { return bad_derivative; }
  void clear_failure() override { bad_derivative.clear(); }
  BlockTriangular jacobian_structure() const override { return jacobian_blocks(); }
  bool difference_jacobian() const override { return opt.difference_jacobian; }

  int jacobian(double t, const double* x, double* J) override {
    const int flag = diagram_jacobian->evaluate(t, t_major, x, J);
    if (flag != 0) bad_derivative = diagram_jacobian->failure();
    return flag;
  }

  std::string describe_state(int i) const override {
    for (const auto& slot : d.slots)
      if (i >= slot.xc_offset && i < slot.xc_offset + slot.xc_size) {
        const std::string name = slot.block->continuous_state_name(i - slot.xc_offset);
        return fmt::format("block '{}' ({}), state {}{}", slot.name, slot.type, i - slot.xc_offset,
                           name.empty() ? "" : " (" + name + ")");
      }
    return fmt::format("state {}", i);
  }

  int rhs(double t, const double* x, double* dx) override {
    for (int s : continuous_order)
      if (!frozen[s]) call_output(s, t, x);
    for (std::size_t s = 0; s < run.size(); ++s) {
      const auto& slot = d.slots[s];
      if (slot.xc_size == 0) continue;
      VecMap out(dx + slot.xc_offset, slot.xc_size);
      try {
        slot.block->derivatives(context(static_cast<int>(s), t, x), out);
      } catch (const RuntimeError&) {
        throw;
      } catch (const std::exception& e) {
        block_failed(static_cast<int>(s), t, "derivatives", e);
      }
      if (!out.allFinite()) {
        bad_derivative = fmt::format("block '{}' ({}) returned non-finite derivatives at t = {} s",
                                     slot.name, slot.type, t);
        return 1;  // recoverable: the solver retries with a smaller step
      }
    }
    ++stats.rhs_evals;
    return 0;
  }

  // `span` is t1 - t0 computed exactly from ticks where the caller knows it.
  // No event lies inside (t0, t1): the caller stops at every one, so t0 is a
  // major step and every stage up to t1 sees the modes decided there.
  void integrate(double t0, double t1, bool reinit, double span) {
    if (!solver || t1 <= t0) return;
    t_major = t0;
    if (step_restart) {
      solver->restart(t0);
      step_restart = false;
    } else if (reinit) {
      solver->reset(t0);
    }
    solver->integrate(t0, t1, span);
  }

  void init_solver() {
    if (d.xc_total == 0) return;
    solver = solver_info.make();
    solver->init(*this, xc, opt, stats);
  }

  // Which schedules hit at `tick`. `due[i]` stays valid while ticks only advance:
  // a known hit less than a period ahead is the first at or after `tick`; a
  // known hit passed by at most a period moves on by one period (the common
  // step: no division); anything else (unknown, passed further, or more than a
  // period ahead after a jump back, before an offset's first hit) is recomputed.
  void mark_hits(std::int64_t tick) {
    const auto& sched = timebase->schedules();
    for (std::size_t i = 0; i < sched.size(); ++i) {
      if (due[i] >= 0 && due[i] < tick && tick - due[i] <= sched[i].period)
        due[i] += sched[i].period;
      if (due[i] < tick || due[i] - tick >= sched[i].period)
        due[i] = tick > 0 ? sched[i].next_after(tick - 1) : sched[i].offset;
      hit[i] = due[i] == tick;
    }
  }

  // The first hit after `tick` (the instant mark_hits saw last) of the schedules
  // [0, count): of the discrete blocks (log_schedule) or with the log's (all).
  std::int64_t next_hit_after(std::int64_t tick, std::size_t count) const {
    const auto& sched = timebase->schedules();
    std::int64_t next = std::numeric_limits<std::int64_t>::max();
    for (std::size_t i = 0; i < count; ++i)
      next = std::min(next, due[i] > tick ? due[i] : due[i] + sched[i].period);
    return next;
  }

  // ---- one instant on the time grid: outputs, log (if `logging` and the log's
  // schedule hits), discrete updates.
  bool process_tick(std::int64_t tick, bool logging) {
    const double t = timebase->seconds(tick);
    t_major = t;
    mark_hits(tick);
    const bool log_now = logging && hit[log_schedule];
    for (const Visit& v : output_pass) {
      if ((v.schedule >= 0 && !hit[v.schedule]) || v.frozen) continue;
      call_output(v.slot, t, xc.data());
      check_outputs(v.slot, t);
      if (v.schedule >= 0) ++stats.sample_hits;
    }
    if (log_now && sink) {
      for (std::size_t i = 0; i < columns.size(); ++i)
        row[i] = run[columns[i].slot].y[columns[i].port][columns[i].index];
      sink->row(t, row);
    }
    bool ode_input_changed = false;
    for (const Visit& v : update_pass) {
      if (!hit[v.schedule]) continue;
      const int s = v.slot;
      auto& r = run[s];
      {  // every discrete block gets its update, with or without state
        VecMap next(r.xd_next.data(), r.xd_next.size());
        next = r.xd;  // sized once: no size check, no allocation
        try {
          d.slots[s].block->update(context(s, t, xc.data()), next);
        } catch (const RuntimeError&) {
          throw;
        } catch (const std::exception& e) {
          block_failed(s, t, "update", e);
        }
        r.xd.swap(r.xd_next);
      }
      if (r.feeds_ode)
        for (std::size_t p = 0; p < r.y.size(); ++p)
          if (r.y[p] != r.held[p]) {
            r.held[p] = r.y[p];
            ode_input_changed = true;
          }
    }
    check_states(t);
    return ode_input_changed;
  }

  static bool stop_flag_set(const std::atomic<bool>* flag) {
    return flag && flag->load(std::memory_order_relaxed);
  }

  double next_event(double t) const {
    double ev = std::numeric_limits<double>::infinity();
    for (int s : continuous_order) {
      if (frozen[s]) continue;
      double e = d.slots[s].block->next_event(t);
      if (e > t) ev = std::min(ev, e);  // an event at or before t is already past
    }
    return ev;
  }

  // ---- stepping (Simulator::begin/advance_ticks): the hit at step_tick is pending.
  void begin_stepping() {
    stats = RunStats{};
    for (std::size_t s = 0; s < run.size(); ++s) {
      auto& slot = d.slots[s];
      slot.block->initial_state(VecMap(xc.data() + slot.xc_offset, slot.xc_size),
                                VecMap(run[s].xd.data(), slot.xd_size));
      slot.block->set_stop_flag(nullptr);
      slot.block->start();
    }
    init_solver();
    step_tick = 0;
    step_reinit = false;
    step_restart = false;
  }

  // The first hit of any discrete block after `tick` (the log's schedule is not
  // stepped through).
  // Valid after process_tick(tick).
  std::int64_t next_block_hit(std::int64_t tick) const {
    return next_hit_after(tick, static_cast<std::size_t>(log_schedule));
  }

  void advance_ticks(std::int64_t ticks) {
    const std::int64_t end = step_tick + std::max<std::int64_t>(ticks, 1);
    while (step_tick < end) {
      if (process_tick(step_tick, false)) step_reinit = true;
      const std::int64_t next = std::min(next_block_hit(step_tick), end);
      const double t1 = timebase->seconds(next);
      double t = timebase->seconds(step_tick);
      bool whole = true;
      while (t < t1) {
        const double ev = next_event(t);
        const double stop = std::min(ev, t1);
        integrate(t, stop, step_reinit,
                  whole && stop == t1 ? timebase->seconds(next - step_tick) : stop - t);
        step_reinit = ev <= t1;
        whole = false;
        t = stop;
      }
      step_tick = next;
      stats.t_end = t1;
    }
    check_states(timebase->seconds(step_tick));
  }

  bool hits_now(int s) const {
    return run[s].schedule >= 0 && timebase->schedules()[run[s].schedule].hits(step_tick);
  }

  std::string state_name(int s, bool continuous, int i) const {
    const Block& b = *d.slots[s].block;
    std::string name = continuous ? b.continuous_state_name(i) : b.discrete_state_name(i);
    if (name.empty()) name = fmt::format("{}[{}]", continuous ? "xc" : "xd", i);
    return d.slots[s].name + "." + name;
  }

  // `named`: with each element's name (the stepping loops of an analysis skip them).
  std::vector<StateElement> layout(bool named = true) const {
    std::vector<StateElement> out;
    using K = StateElement::Kind;
    for (std::size_t s = 0; s < run.size(); ++s)
      for (int i = 0; i < d.slots[s].xc_size; ++i)
        out.push_back({K::continuous, static_cast<int>(s), -1, i,
                       named ? state_name(static_cast<int>(s), true, i) : std::string(), false});
    for (std::size_t s = 0; s < run.size(); ++s)
      for (int i = 0; i < d.slots[s].xd_size; ++i)
        out.push_back({K::discrete, static_cast<int>(s), -1, i,
                       named ? state_name(static_cast<int>(s), false, i) : std::string(),
                       d.slots[s].block->discrete_state_is_integer(i)});
    for (std::size_t s = 0; s < run.size(); ++s) {
      if (run[s].schedule < 0 || hits_now(static_cast<int>(s))) continue;
      for (std::size_t p = 0; p < run[s].y.size(); ++p)
        for (int i = 0; i < run[s].y[p].size(); ++i)
          out.push_back({K::held, static_cast<int>(s), static_cast<int>(p), i,
                         named ? fmt::format("{}.{}[{}] (held)", d.slots[s].name,
                                             d.slots[s].block->outputs()[p].name, i)
                               : std::string(),
                         false});
    }
    return out;
  }

  double& element(const StateElement& e) {
    const int s = e.slot;
    switch (e.kind) {
      case StateElement::Kind::continuous: return xc[d.slots[s].xc_offset + e.index];
      case StateElement::Kind::discrete: return run[s].xd[e.index];
      case StateElement::Kind::held: break;
    }
    return run[s].y[e.port][e.index];
  }
};

Simulator::Simulator(Diagram& diagram, SimOptions options)
    : impl_(std::make_unique<Impl>(diagram, options)) {
  if (!(options.bound > 0))
    throw InputError(fmt::format("time.bound must be positive, got {}", options.bound));
  if (!(options.duration > 0) || !std::isfinite(options.duration))
    throw InputError(
        fmt::format("time.duration must be positive and finite, got {}", options.duration));
  const bool fixed_step = impl_->solver_info.fixed_step;
  if (fixed_step && !(options.step > 0))
    throw InputError(fmt::format("time.step must be positive, got {}", options.step));
  if (fixed_step && !(options.duration / options.step < Impl::max_ticks))
    throw InputError(fmt::format("time.step = {} s is too small for time.duration = {} s",
                                 options.step, options.duration));
  impl_->build_timebase(100.0);  // the default log rate until set_log
}

Simulator::~Simulator() = default;

void Simulator::set_log(LogSink* sink, const LogSpec& spec) {
  auto& I = *impl_;
  if (!(spec.rate > 0) || !std::isfinite(spec.rate))
    throw InputError(fmt::format("log.rate must be positive and finite, got {}", spec.rate));
  I.build_timebase(spec.rate);
  I.sink = sink;
  I.columns.clear();
  std::vector<std::string> names;
  std::vector<LogColumn> described;
  auto add_port = [&](PortRef r, const std::string& name, int index) {
    int size = I.d.slots[r.slot].out_sizes[r.port];
    const PortInfo& info = I.d.output_info(r);
    for (int i = 0; i < size; ++i) {
      if (index >= 0 && i != index) continue;
      I.columns.push_back({r.slot, r.port, i});
      names.push_back(fmt::format("{}[{}]", name, i));
      described.push_back({names.back(), info.label_of(i), info.unit_of(i), info.doc});
    }
  };
  if (spec.signals.empty()) {
    for (std::size_t s = 0; s < I.d.slots.size(); ++s)
      for (std::size_t p = 0; p < I.d.slots[s].out_sizes.size(); ++p) {
        PortRef r{static_cast<int>(s), static_cast<int>(p)};
        add_port(r, I.d.output_name(r), -1);
      }
  }
  for (const auto& sig : spec.signals) {
    const auto parsed = parse_signal_ref(sig);
    if (!parsed)
      throw InputError(
          fmt::format("log signal '{}': expected 'block.port' or 'block.port[i]'", sig));
    const std::string& ref = parsed->port;
    const int index = parsed->index;
    PortRef r = I.d.find_output(ref);
    if (r.slot < 0) throw InputError(fmt::format("log signal '{}': no such output", sig));
    int size = I.d.slots[r.slot].out_sizes[r.port];
    if (index >= size)
      throw InputError(
          fmt::format("log signal '{}': element {} is out of range (size {})", sig, index, size));
    add_port(r, ref, index);
  }
  I.row.assign(I.columns.size(), 0.0);
  if (sink) {
    sink->describe(described);
    sink->header(names);
  }
}

const RunStats& Simulator::stats() const {
  return impl_->stats;
}

RunStats Simulator::run() {
  auto& I = *impl_;
  I.stats = RunStats{};
  const auto& sched = I.timebase->schedules();
  const double duration = I.opt.duration;
  const std::int64_t end_tick = I.timebase->floor_ticks(duration);
  bool wall = I.opt.wall_clock;
  for (const auto& slot : I.d.slots) wall = wall || slot.block->needs_wall_clock();
  I.stats.wall_clock = wall;
  auto wall_start = std::chrono::steady_clock::now();
  for (auto& slot : I.d.slots) slot.block->set_hit_trigger(&I.trigger);

  auto stop_all = [&](bool normal) {
    for (auto& slot : I.d.slots) slot.block->set_hit_trigger(nullptr);
    if (I.solver) I.solver->collect_counters();
    for (auto& slot : I.d.slots) {
      try {
        slot.block->finish(normal);
      } catch (...) {
      }
    }
    if (I.sink) I.sink->flush();
  };
  auto collect_reports = [&] {
    for (const auto& slot : I.d.slots)
      for (auto& line : slot.block->report()) I.stats.reports.push_back(slot.name + ": " + line);
  };

  try {
    // Initial state and start-up.
    for (std::size_t s = 0; s < I.run.size(); ++s) {
      auto& slot = I.d.slots[s];
      VecMap xc(I.xc.data() + slot.xc_offset, slot.xc_size);
      VecMap xd(I.run[s].xd.data(), slot.xd_size);
      slot.block->initial_state(xc, xd);
      slot.block->set_stop_flag(stop_);
      slot.block->start();
      // A stop requested while a block waited in start(): no hit at all.
      if (I.stop_flag_set(stop_)) {
        I.stats.interrupted = true;
        stop_all(false);
        collect_reports();
        return I.stats;
      }
    }
    I.init_solver();
    // Wall time starts after start(): a hardware block may wait there for its link.
    wall_start = std::chrono::steady_clock::now();

    std::int64_t tick = 0;
    double t = 0.0;
    bool reinit = false;
    I.process_tick(0, true);
    for (;;) {
      if (I.stop_flag_set(stop_)) {
        I.stats.interrupted = true;
        break;
      }
      const std::int64_t next = I.next_hit_after(tick, sched.size());
      const bool last = next > end_tick;
      const double t_next = last ? duration : I.timebase->seconds(next);
      // Integrate to the next instant, stopping at events of continuous blocks
      // (without continuous state there is nothing to integrate, and no event
      // needs a stop: outputs are only read at the instants).
      if (!I.solver) t = t_next;
      while (t < t_next) {
        double ev = I.next_event(t);
        double stop = std::min(ev, t_next);
        const bool whole = stop == t_next && t == I.timebase->seconds(tick) && !last;
        I.integrate(t, stop, reinit, whole ? I.timebase->seconds(next - tick) : stop - t);
        reinit = ev <= t_next;  // an output jumps at `stop`
        t = stop;
      }
      if (last) {
        I.check_states(t);
        break;
      }
      if (wall) {
        auto due = wall_start + std::chrono::duration<double>(t_next);
        auto now = std::chrono::steady_clock::now();
        if (now < due) {
          // A block's notify releases this hit early, but never more than the
          // trigger lead before its wall time (default: one gap, i.e. not before
          // the wall time of the previous grid instant), and never late.
          const double lead =
              I.opt.trigger_lead > 0 ? I.opt.trigger_lead : t_next - I.timebase->seconds(tick);
          std::this_thread::sleep_until(due - std::chrono::duration<double>(lead));
          const auto due_at = std::chrono::ceil<std::chrono::steady_clock::duration>(due);
          if (I.trigger.wait_until(due_at)) ++I.stats.triggered_hits;
        } else {
          double late = std::chrono::duration<double>(now - due).count();
          I.stats.max_lateness = std::max(I.stats.max_lateness, late);
          if (late > 0.5 * I.min_period) ++I.stats.overruns;
        }
      }
      if (wall) I.trigger.consume();  // only a paced run waits on the trigger
      tick = next;
      t = t_next;
      if (I.process_tick(tick, true)) reinit = true;
      I.stats.t_end = t;
    }
    I.stats.t_end = t;
    I.stats.completed = !I.stats.interrupted;
  } catch (const RuntimeError& e) {
    stop_all(false);
    // Block reports (message counts, overruns) matter most when a run failed.
    std::string what = e.what();
    for (const auto& slot : I.d.slots)
      for (auto& line : slot.block->report()) what += "\n  " + slot.name + ": " + line;
    if (dynamic_cast<const DivergenceError*>(&e)) throw DivergenceError(what);
    throw RuntimeError(what);
  } catch (...) {
    stop_all(false);
    throw;
  }
  stop_all(I.stats.completed);
  collect_reports();
  return I.stats;
}

Eigen::MatrixXd Simulator::jacobian(bool difference) {
  auto& I = *impl_;
  const int n = I.d.xc_total;
  const double t = I.stats.t_end;
  I.t_major = t;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  if (!difference) {
    if (n > 0 && I.jacobian(t, I.xc.data(), J.data()) != 0) throw RuntimeError(I.bad_derivative);
    return J;
  }
  Vector x = I.xc, plus(n), minus(n);
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    x[j] = I.xc[j] + h;
    const int up = I.rhs(t, x.data(), plus.data());
    x[j] = I.xc[j] - h;
    const int down = I.rhs(t, x.data(), minus.data());
    x[j] = I.xc[j];
    if (up != 0 || down != 0) throw RuntimeError(I.bad_derivative);
    J.col(j) = (plus - minus) / (2 * h);
  }
  if (n > 0) I.rhs(t, I.xc.data(), plus.data());  // the outputs back at the state
  return J;
}

const Vector& Simulator::output(const std::string& ref) const {
  PortRef r = impl_->d.find_output(ref);
  if (r.slot < 0) throw InputError(fmt::format("no output '{}'", ref));
  return impl_->run[r.slot].y[r.port];
}

void Simulator::begin() {
  impl_->begin_stepping();
}

void Simulator::advance_ticks(std::int64_t ticks) {
  impl_->advance_ticks(ticks);
}

void Simulator::advance(double duration) {
  const double ticks = duration * static_cast<double>(impl_->timebase->ticks_per_second());
  const double nearest = std::round(ticks);
  // A duration that is a whole number of ticks up to rounding is that number.
  advance_ticks(static_cast<std::int64_t>(
      std::abs(ticks - nearest) <= 1e-9 * std::max(1.0, nearest) ? nearest : std::floor(ticks)));
}

void Simulator::end(bool normal) {
  auto& I = *impl_;
  if (I.solver) I.solver->collect_counters();
  for (auto& slot : I.d.slots) {
    try {
      slot.block->finish(normal);
    } catch (...) {
    }
  }
}

double Simulator::time() const {
  return impl_->timebase->seconds(impl_->step_tick);
}

std::int64_t Simulator::tick() const {
  return impl_->step_tick;
}

Snapshot Simulator::snapshot() const {
  const auto& I = *impl_;
  Snapshot s;
  s.tick = I.step_tick;
  s.t = time();
  s.xc = I.xc;
  for (const auto& r : I.run) {
    s.xd.push_back(r.xd);
    s.held.push_back(r.schedule >= 0 ? r.y : std::vector<Vector>{});
    s.seen.push_back(r.held);
  }
  return s;
}

void Simulator::restore(const Snapshot& s) {
  auto& I = *impl_;
  if (s.xc.size() != I.xc.size() || s.xd.size() != I.run.size())
    throw RuntimeError("restore: the snapshot is of another diagram");
  I.step_tick = s.tick;
  I.xc = s.xc;
  for (std::size_t i = 0; i < I.run.size(); ++i) {
    I.run[i].xd = s.xd[i];
    if (I.run[i].schedule >= 0) I.run[i].y = s.held[i];
    I.run[i].held = s.seen[i];
  }
  I.step_reinit = true;  // the solver's history belongs to another trajectory
  I.step_restart = true;
}

void Simulator::freeze_sources() {
  auto& I = *impl_;
  const double t = time();
  I.t_major = t;
  for (std::size_t s = 0; s < I.run.size(); ++s) {
    const auto& slot = I.d.slots[s];
    if (!slot.sources.empty() || slot.xc_size > 0 || slot.xd_size > 0 || I.frozen[s]) continue;
    I.call_output(static_cast<int>(s), t, I.xc.data());
    I.frozen[s] = 1;
    for (auto& v : I.output_pass)
      if (v.slot == static_cast<int>(s)) v.frozen = true;
  }
  I.step_reinit = true;
}

std::vector<std::string> Simulator::frozen_sources() const {
  std::vector<std::string> names;
  for (std::size_t s = 0; s < impl_->run.size(); ++s)
    if (impl_->frozen[s]) names.push_back(impl_->d.slots[s].name);
  return names;
}

std::int64_t Simulator::ticks_to_next_hit() const {
  const std::int64_t next = impl_->next_block_hit(impl_->step_tick);
  return next == std::numeric_limits<std::int64_t>::max() ? 0 : next - impl_->step_tick;
}

std::int64_t Simulator::hyperperiod_ticks() const {
  const auto& I = *impl_;
  std::int64_t p = 0;
  const auto& sched = I.timebase->schedules();
  for (int i = 0; i < I.log_schedule; ++i) p = p == 0 ? sched[i].period : std::lcm(p, sched[i].period);
  return p;
}

double Simulator::hyperperiod() const {
  return impl_->timebase->seconds(hyperperiod_ticks());
}

std::vector<StateElement> Simulator::state_layout() const {
  return impl_->layout();
}

Vector Simulator::state_vector() const {
  const auto elements = impl_->layout(false);
  Vector x(static_cast<Eigen::Index>(elements.size()));
  for (std::size_t i = 0; i < elements.size(); ++i) x[i] = impl_->element(elements[i]);
  return x;
}

void Simulator::set_state_vector(const Vector& x) {
  auto& I = *impl_;
  const auto elements = I.layout(false);
  if (x.size() != static_cast<Eigen::Index>(elements.size()))
    throw RuntimeError(fmt::format("set_state_vector: {} values for {} states", x.size(),
                                   elements.size()));
  for (std::size_t i = 0; i < elements.size(); ++i) I.element(elements[i]) = x[i];
  for (auto& r : I.run)
    if (r.feeds_ode) r.held = r.y;
  I.step_reinit = true;
  I.step_restart = true;
}

std::string Simulator::continuous_state_name(int i) const {
  for (std::size_t s = 0; s < impl_->run.size(); ++s) {
    const auto& slot = impl_->d.slots[s];
    if (i >= slot.xc_offset && i < slot.xc_offset + slot.xc_size)
      return impl_->state_name(static_cast<int>(s), true, i - slot.xc_offset);
  }
  return fmt::format("xc[{}]", i);
}

void Simulator::continuous_derivatives(const Vector& x, Vector& dx) {
  auto& I = *impl_;
  if (x.size() != I.xc.size()) throw RuntimeError("continuous_derivatives: wrong state size");
  dx.resize(x.size());
  const double t = time();
  I.t_major = t;
  if (I.rhs(t, x.data(), dx.data()) != 0) throw RuntimeError(I.bad_derivative);
}

}  // namespace aidrive
