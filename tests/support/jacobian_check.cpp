#include "tests/support/jacobian_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace aidrive::test {

namespace {
struct Eval {
  std::vector<Vector> y;
  Vector dx;
};

Eval evaluate(Block& b, const std::vector<int>& out, const std::vector<Vector>& u,
              const Vector& xc, const Vector& xd, double t) {
  std::vector<const Vector*> ptr;
  for (const auto& v : u) ptr.push_back(&v);
  const Context c{t, std::span<const Vector* const>(ptr.data(), ptr.size()),
                  ConstVecMap(xc.data(), xc.size()), ConstVecMap(xd.data(), xd.size())};
  Eval e;
  for (int size : out) e.y.push_back(Vector::Zero(size));
  e.dx = Vector::Zero(xc.size());
  b.output(c, e.y);
  if (xc.size() > 0) b.derivatives(c, VecMap(e.dx.data(), e.dx.size()));
  return e;
}
}  // namespace

double jacobian_error(Block& b, const std::vector<int>& out, const std::vector<Vector>& u,
                      const Vector& xc, const Vector& xd, double t, std::string& where) {
  const int n = static_cast<int>(xc.size());
  std::vector<int> in;
  for (const auto& v : u) in.push_back(static_cast<int>(v.size()));
  BlockJacobian J;
  J.resize(n, in, out);
  {
    std::vector<const Vector*> ptr;
    for (const auto& v : u) ptr.push_back(&v);
    const Context c{t, std::span<const Vector* const>(ptr.data(), ptr.size()),
                    ConstVecMap(xc.data(), xc.size()), ConstVecMap(xd.data(), xd.size())};
    std::vector<Vector> y;
    for (int s : out) y.push_back(Vector::Zero(s));
    b.output(c, y);  // the engine's order: output() first
    b.jacobian(c, J);
  }
  double worst = 0.0;
  auto compare = [&](double analytic, double fd, const std::string& what) {
    const double err = std::abs(analytic - fd) / std::max(1.0, std::abs(fd));
    if (!(err <= worst)) {
      worst = std::isnan(err) ? INFINITY : err;
      where = fmt::format("{}: {} vs {} (central difference)", what, analytic, fd);
    }
  };
  // Central differences with Richardson extrapolation, (4 D(h/2) - D(h)) / 3:
  // O(h^4), so that a steep smooth block (the contact's Stribeck curve) is judged
  // by its derivative, not by the truncation error of the reference.
  auto derivative = [&](auto at, double step) {
    auto central = [&](double h) {
      const Eval p = at(h), m = at(-h);
      Eval d;
      d.dx = (p.dx - m.dx) / (2 * h);
      for (std::size_t o = 0; o < p.y.size(); ++o) d.y.push_back((p.y[o] - m.y[o]) / (2 * h));
      return d;
    };
    Eval d = central(step), d2 = central(step / 2);
    d.dx = (4 * d2.dx - d.dx) / 3;
    for (std::size_t o = 0; o < d.y.size(); ++o) d.y[o] = (4 * d2.y[o] - d.y[o]) / 3;
    return d;
  };
  for (int j = 0; j < n; ++j) {
    const double h = 1e-5 * std::max(1.0, std::abs(xc[j]));
    const Eval d = derivative([&](double delta) {
      Vector x = xc;
      x[j] += delta;
      return evaluate(b, out, u, x, xd, t);
    }, h);
    for (int i = 0; i < n; ++i)
      compare(J.dx_dx(i, j), d.dx[i], fmt::format("d derivatives[{}] / d state[{}]", i, j));
    for (std::size_t o = 0; o < out.size(); ++o)
      for (int i = 0; i < out[o]; ++i)
        compare(J.dy_dx[o](i, j), d.y[o][i],
                fmt::format("d output '{}'[{}] / d state[{}]", b.outputs()[o].name, i, j));
  }
  for (std::size_t k = 0; k < u.size(); ++k)
    for (int j = 0; j < in[k]; ++j) {
      const double h = 1e-5 * std::max(1.0, std::abs(u[k][j]));
      const Eval d = derivative([&](double delta) {
        std::vector<Vector> v = u;
        v[k][j] += delta;
        return evaluate(b, out, v, xc, xd, t);
      }, h);
      const std::string name = b.inputs()[k].name;
      for (int i = 0; i < n; ++i)
        compare(J.dx_du[k](i, j), d.dx[i],
                fmt::format("d derivatives[{}] / d input '{}'[{}]", i, name, j));
      for (std::size_t o = 0; o < out.size(); ++o) {
        if (!b.feedthrough(static_cast<int>(o), static_cast<int>(k))) continue;
        for (int i = 0; i < out[o]; ++i)
          compare(J.dy_du_of(static_cast<int>(o), static_cast<int>(k))(i, j), d.y[o][i],
                  fmt::format("d output '{}'[{}] / d input '{}'[{}]", b.outputs()[o].name, i,
                              name, j));
      }
    }
  return worst;
}

Vector uniform_vector(std::mt19937& rng, Eigen::Index n, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  Vector v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = d(rng);
  return v;
}

double worst_entry_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  double worst = 0;
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      worst = std::max(worst, std::abs(a(i, j) - b(i, j)) / std::max(1.0, std::abs(b(i, j))));
  return worst;
}

}  // namespace aidrive::test
