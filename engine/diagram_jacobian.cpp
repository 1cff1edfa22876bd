#include "engine/diagram_jacobian.hpp"

#include <fmt/format.h>

#include <cmath>
#include <exception>
#include <limits>

#include "engine/errors.hpp"

namespace aidrive {

DiagramJacobian::DiagramJacobian(Diagram& d, std::vector<int> order, std::vector<SlotRun> run)
    : d_(d), run_(std::move(run)), part_of_slot_(d.slots.size(), -1) {
  const int total = d.xc_total;
  parts_.reserve(order.size());
  for (int s : order) {
    const BlockSlot& slot = d.slots[s];
    Part p;
    p.slot = s;
    p.n = slot.xc_size;
    p.offset = slot.xc_offset;
    p.analytic = slot.block->has_jacobian();
    p.jac.resize(p.n, slot.in_sizes, slot.out_sizes);
    for (int rows : slot.out_sizes) p.sens.push_back(Eigen::MatrixXd::Zero(rows, total));
    for (const auto& src : slot.sources) p.moves.push_back(run_[src.first].continuous ? 1 : 0);
    const int ins = static_cast<int>(slot.in_sizes.size());
    for (int o = 0; o < static_cast<int>(slot.out_sizes.size()); ++o)
      for (int i = 0; i < ins; ++i) p.feeds.push_back(slot.block->feedthrough(o, i) ? 1 : 0);
    if (!p.analytic) {
      p.xs = Vector::Zero(p.n);
      p.dx0 = Vector::Zero(p.n);
      p.dx1 = Vector::Zero(p.n);
      for (int m : slot.in_sizes) p.u_copy.push_back(Vector::Zero(m));
      for (int rows : slot.out_sizes) p.y_probe.push_back(Vector::Zero(rows));
      for (const Vector& u : p.u_copy) p.u_ptr.push_back(&u);
    }
    part_of_slot_[s] = static_cast<int>(parts_.size());
    parts_.push_back(std::move(p));
  }
}

int DiagramJacobian::differenced_blocks() const {
  int k = 0;
  for (const Part& p : parts_) k += p.analytic ? 0 : 1;
  return k;
}

Context DiagramJacobian::context(const Part& p, double t, double t_major, const double* x) const {
  const SlotRun& r = run_[p.slot];
  return Context{t, std::span<const Vector* const>(r.u->data(), r.u->size()),
                 ConstVecMap(x ? x + p.offset : nullptr, p.n),
                 ConstVecMap(r.xd->data(), r.xd->size()), t_major};
}

const Eigen::MatrixXd* DiagramJacobian::source_sensitivity(const Part& p, int input) const {
  if (!p.moves[input]) return nullptr;  // a held discrete output
  const auto& [slot, port] = d_.slots[p.slot].sources[input];
  return &parts_[part_of_slot_[slot]].sens[port];
}

int DiagramJacobian::evaluate(double t, double t_major, const double* x, double* J) {
  const Eigen::Index total = d_.xc_total;
  // Every continuous output at (t, x) first: a block's derivatives may read an
  // output later in the order (through a non-feedthrough input).
  for (Part& p : parts_) {
    const BlockSlot& slot = d_.slots[p.slot];
    try {
      slot.block->output(context(p, t, t_major, x), *run_[p.slot].y);
    } catch (const RuntimeError&) {
      throw;
    } catch (const std::exception& e) {
      throw RuntimeError(fmt::format("block '{}' ({}) failed in output at t = {} s: {}", slot.name,
                                     slot.type, t, e.what()));
    }
  }
  for (Part& p : parts_) {
    block_partials(p, t, t_major, x);
    sensitivities(p);
  }
  Eigen::Map<Eigen::MatrixXd> Jm(J, total, total);
  Jm.setZero();
  for (Part& p : parts_) {
    if (p.n == 0) continue;
    auto rows = Jm.middleRows(p.offset, p.n);
    rows.middleCols(p.offset, p.n) = p.jac.dx_dx;  // A_b E_b
    for (int i = 0; i < static_cast<int>(p.moves.size()); ++i)
      if (const Eigen::MatrixXd* S = source_sensitivity(p, i))
        rows.noalias() += p.jac.dx_du[i] * *S;  // B_i S_src(i)
  }
  if (!Jm.allFinite()) {
    for (const Part& p : parts_)
      if (p.n > 0 && !Jm.middleRows(p.offset, p.n).allFinite()) {
        const BlockSlot& slot = d_.slots[p.slot];
        failure_ = fmt::format("block '{}' ({}) gave a non-finite Jacobian at t = {} s", slot.name,
                               slot.type, t);
        break;
      }
    return 1;
  }
  return 0;
}

// The block's own partial derivatives, or its finite differences.
void DiagramJacobian::block_partials(Part& p, double t, double t_major, const double* x) {
  const BlockSlot& slot = d_.slots[p.slot];
  try {
    if (p.analytic) {
      const Context c = context(p, t, t_major, x);
      slot.block->output(c, *run_[p.slot].y);  // what jacobian() may reuse (block.hpp)
      p.jac.set_zero();
      slot.block->jacobian(c, p.jac);
    } else {
      difference(p, t, t_major, x);
    }
  } catch (const RuntimeError&) {
    throw;
  } catch (const std::exception& e) {
    throw RuntimeError(fmt::format("block '{}' ({}) failed in jacobian at t = {} s: {}", slot.name,
                                   slot.type, t, e.what()));
  }
}

namespace {
double increment(double v) {
  static const double srur = std::sqrt(std::numeric_limits<double>::epsilon());
  return srur * std::max(std::abs(v), 1.0);
}
}  // namespace

// Outputs and derivatives of the block alone at its perturbed copies.
void DiagramJacobian::probe(Part& p, const Context& c) {
  Block& b = *d_.slots[p.slot].block;
  b.output(c, p.y_probe);
  if (p.n > 0) b.derivatives(c, VecMap(p.dx1.data(), p.n));
}

// Forward differences of this block's outputs and derivatives in its own
// states and in each input whose source moves with x (the others are held).
void DiagramJacobian::difference(Part& p, double t, double t_major, const double* x) {
  const SlotRun& r = run_[p.slot];
  bool moves = p.n > 0;
  for (char m : p.moves) moves = moves || m;
  if (!moves) return;  // nothing of it changes with x: its partials stay zero
  if (p.n > 0) p.xs = ConstVecMap(x + p.offset, p.n);
  for (std::size_t i = 0; i < p.u_copy.size(); ++i) p.u_copy[i] = *(*r.u)[i];
  const Context c{t, std::span<const Vector* const>(p.u_ptr.data(), p.u_ptr.size()),
                  ConstVecMap(p.xs.data(), p.n), ConstVecMap(r.xd->data(), r.xd->size()), t_major};
  const std::vector<Vector>& y0 = *r.y;
  probe(p, c);
  p.dx0 = p.dx1;
  for (int j = 0; j < p.n; ++j) {
    const double v = p.xs[j], h = increment(v);
    p.xs[j] = v + h;
    probe(p, c);
    p.xs[j] = v;
    p.jac.dx_dx.col(j) = (p.dx1 - p.dx0) / h;
    for (std::size_t o = 0; o < y0.size(); ++o) p.jac.dy_dx[o].col(j) = (p.y_probe[o] - y0[o]) / h;
  }
  const int ins = static_cast<int>(p.u_copy.size());
  for (int i = 0; i < ins; ++i) {
    if (!p.moves[i]) continue;
    for (Eigen::Index k = 0; k < p.u_copy[i].size(); ++k) {
      const double v = p.u_copy[i][k], h = increment(v);
      p.u_copy[i][k] = v + h;
      probe(p, c);
      p.u_copy[i][k] = v;
      if (p.n > 0) p.jac.dx_du[i].col(k) = (p.dx1 - p.dx0) / h;
      for (std::size_t o = 0; o < y0.size(); ++o)
        if (p.feeds[o * ins + i]) p.jac.dy_du_of(static_cast<int>(o), i).col(k) =
                                      (p.y_probe[o] - y0[o]) / h;
    }
  }
  probe(p, c);  // leave what the block keeps between calls at the unperturbed point
}

// S_o = C_o E_b + sum over feedthrough inputs of D_oi S_src(i).
void DiagramJacobian::sensitivities(Part& p) {
  const int ins = static_cast<int>(p.moves.size());
  for (std::size_t o = 0; o < p.sens.size(); ++o) {
    Eigen::MatrixXd& S = p.sens[o];
    S.setZero();
    if (p.n > 0) S.middleCols(p.offset, p.n) = p.jac.dy_dx[o];
    for (int i = 0; i < ins; ++i)
      if (p.feeds[o * ins + i])
        if (const Eigen::MatrixXd* Si = source_sensitivity(p, i))
          S.noalias() += p.jac.dy_du_of(static_cast<int>(o), i) * *Si;
  }
}

}  // namespace aidrive
