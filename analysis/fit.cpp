#include "analysis/fit.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <limits>
#include <thread>

#include "analysis/fit_model.hpp"
#include "analysis/fit_report.hpp"
#include "engine/errors.hpp"

namespace aidrive {

namespace fs = std::filesystem;

namespace {

/// Runs f(0) ... f(count - 1) on `jobs` threads.
template <class F>
void parallel_for(std::size_t count, int jobs, F f) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next++) < count;) f(i);
  };
  std::vector<std::thread> pool;
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(count)));
  for (int k = 1; k < n; ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

/// The weighted residuals of every fitted recording, stacked, as a function of the
/// scaled parameters x = p / scale; the Jacobian by finite differences, each
/// perturbed simulation a task of the thread pool.
class Residuals {
 public:
  Residuals(const FitModel& model, int jobs) : model_(model), jobs_(jobs) {
    for (std::size_t r = 0; r < model.runs().size(); ++r)
      if (!model.runs()[r].recording->validation) {
        fitted_.push_back(r);
        offset_.push_back(size_);
        size_ += model.runs()[r].residuals;
      }
    for (std::size_t j = 0; j < model.size(); ++j) {
      lower_.push_back(model.lower()[j] / model.scale()[j]);
      upper_.push_back(model.upper()[j] / model.scale()[j]);
    }
  }
  std::size_t size() const { return size_; }
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }

  /// r(x) into `r` (size()), and with J (size() x n, row-major) its Jacobian.
  bool evaluate(const double* x, double* r, double* J, const std::string& kind) const {
    const std::size_t n = model_.size();
    const std::vector<double> x0(x, x + n);
    // Task 0..R-1: the point; then per parameter j a step +h_j (and -h_j if central).
    const auto& spec = model_.spec();
    std::vector<double> h(n, 0.0);
    std::vector<int> sides(n, 0);  // +1 forward, -1 backward, 2 central
    for (std::size_t j = 0; J && j < n; ++j) {
      h[j] = spec.step * std::max(std::abs(x0[j]), 1.0);
      const bool up = x0[j] + h[j] <= upper_[j], down = x0[j] - h[j] >= lower_[j];
      sides[j] = spec.central && up && down ? 2 : up ? 1 : -1;
    }
    struct Task {
      std::size_t run, param;  // param == n: the point itself
      double sign;
    };
    std::vector<Task> tasks;
    for (std::size_t k = 0; k < fitted_.size(); ++k) tasks.push_back({k, n, 0.0});
    for (std::size_t j = 0; J && j < n; ++j)
      for (std::size_t k = 0; k < fitted_.size(); ++k) {
        // A recording's delay moves only its own residuals: the other cells stay 0.
        if (!acts_on(j, fitted_[k])) continue;
        tasks.push_back({k, j, sides[j] == -1 ? -1.0 : 1.0});
        if (sides[j] == 2) tasks.push_back({k, j, -1.0});
      }
    std::vector<std::vector<double>> out(tasks.size());
    std::vector<char> ok(tasks.size(), 0);
    parallel_for(tasks.size(), jobs_, [&](std::size_t i) {
      const Task& t = tasks[i];
      std::vector<double> xs = x0;
      if (t.param < n) xs[t.param] += t.sign * h[t.param];
      std::vector<double> p(n);
      for (std::size_t j = 0; j < n; ++j) p[j] = xs[j] * model_.scale()[j];
      const std::size_t run = fitted_[t.run];
      out[i].resize(model_.runs()[run].residuals);
      ok[i] = model_.residuals(run, p, out[i].data(), t.param < n ? "jacobian" : kind);
    });
    if (std::find(ok.begin(), ok.end(), 0) != ok.end()) return false;
    for (std::size_t k = 0; k < fitted_.size(); ++k)
      std::copy(out[k].begin(), out[k].end(), r + offset_[k]);
    if (!J) return true;
    std::fill(J, J + size_ * n, 0.0);
    for (std::size_t i = fitted_.size(); i < tasks.size(); ++i) {
      const Task& t = tasks[i];
      const double* base = r + offset_[t.run];
      const double denom = sides[t.param] == 2 ? 2.0 * h[t.param] : h[t.param];
      for (std::size_t q = 0; q < out[i].size(); ++q) {
        double& cell = J[(offset_[t.run] + q) * n + t.param];
        // forward: (r+ - r)/h; backward: (r - r-)/h; central: (r+ - r-)/2h, in two halves.
        if (sides[t.param] == 2)
          cell += t.sign * out[i][q] / denom;
        else
          cell += t.sign * (out[i][q] - base[q]) / denom;
      }
    }
    return true;
  }

 private:
  // Whether parameter j can change run r's residuals (a delay only its recording's).
  bool acts_on(std::size_t j, std::size_t r) const {
    const auto& runs = model_.runs();
    for (std::size_t q = 0; q < runs.size(); ++q)
      if (runs[q].delay_parameter == static_cast<std::ptrdiff_t>(j)) return q == r;
    return true;
  }

  const FitModel& model_;
  int jobs_;
  std::vector<std::size_t> fitted_, offset_;
  std::size_t size_ = 0;
  std::vector<double> lower_, upper_;
};

class CeresCost : public ceres::CostFunction {
 public:
  explicit CeresCost(const Residuals& r, int n) : r_(r) {
    set_num_residuals(static_cast<int>(r.size()));
    mutable_parameter_block_sizes()->push_back(n);
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    return r_.evaluate(x[0], residuals, jacobians ? jacobians[0] : nullptr, "point");
  }

 private:
  const Residuals& r_;
};

class Progress : public ceres::IterationCallback {
 public:
  explicit Progress(const FitOptions& o) : o_(o) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (o_.progress)
      o_.progress(fmt::format("iteration {}: cost {:.6g}{}", s.iteration, s.cost,
                              s.step_is_successful ? "" : " (step rejected)"));
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const FitOptions& o_;
};

}  // namespace

void estimate_uncertainty(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                          const std::vector<double>& scale, std::vector<FitEstimate>& est,
                          FitResult& result) {
  const auto m = J.rows(), n = J.cols();
  const double dof = static_cast<double>(std::max<Eigen::Index>(m - n, 1));
  const double s2 = r.squaredNorm() / dof;  // residual variance
  result.residual_sigma = std::sqrt(s2);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  const Eigen::MatrixXd& V = svd.matrixV();
  result.singular_values.assign(s.data(), s.data() + s.size());
  const double s_max = s.size() ? s[0] : 0.0;
  // A flat direction: a singular value below 1e-6 of the largest (J^T J rank-deficient
  // to the precision of the differences); its parameters are not identified.
  constexpr double flat = 1e-6;
  for (Eigen::Index k = 0; k < s.size(); ++k) {
    if (s_max > 0 && s[k] > flat * s_max) continue;
    std::vector<std::string> terms;
    for (Eigen::Index j = 0; j < n; ++j)
      if (std::abs(V(j, k)) > 0.1) terms.push_back(fmt::format("{:+.2f} {}", V(j, k), est[static_cast<std::size_t>(j)].name));
    result.warnings.push_back(fmt::format(
        "flat direction (singular value {:.3g} of the largest {:.3g}): {} changes nothing the "
        "data see",
        s[k], s_max, fmt::join(terms, " ")));
    for (Eigen::Index j = 0; j < n; ++j)
      if (std::abs(V(j, k)) > 0.1) {
        auto& e = est[static_cast<std::size_t>(j)];
        e.identified = false;
        e.note = "on a flat direction of the data (J^T J rank-deficient)";
      }
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    auto& e = est[static_cast<std::size_t>(j)];
    // Cov = s2 (J^T J)^-1 = s2 V S^-2 V^T, back in the parameters' units.
    double var = 0;
    for (Eigen::Index k = 0; k < s.size(); ++k)
      var += s[k] > 0 ? V(j, k) * V(j, k) / (s[k] * s[k])
                      : (V(j, k) != 0 ? std::numeric_limits<double>::infinity() : 0.0);
    e.sigma = scale[static_cast<std::size_t>(j)] * std::sqrt(s2 * var);
    const double rel = e.sigma / std::max(std::abs(e.value), 1e-300);
    if (e.identified && !(rel <= 1.0)) {
      e.identified = false;
      e.note = fmt::format("relative uncertainty {:.3g}: the data do not determine it", rel);
    }
  }
}

FitResult run_fit(const FitSpec& spec, const Registry& registry, const FitOptions& options) {
  FitModel model(spec, registry);
  FitResult result;
  result.out = options.out.empty() ? spec.out : options.out;
  fs::create_directories(result.out);
  model.open_journal(result.out + "/journal.csv");
  const Residuals residuals(model, options.jobs);
  const std::size_t n = model.size();
  std::vector<double> x(n);
  for (std::size_t j = 0; j < n; ++j) x[j] = model.start()[j] / model.scale()[j];
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddResidualBlock(new CeresCost(residuals, static_cast<int>(n)), nullptr, x.data());
  for (std::size_t j = 0; j < n; ++j) {
    if (std::isfinite(residuals.lower()[j]))
      problem.SetParameterLowerBound(x.data(), static_cast<int>(j), residuals.lower()[j]);
    if (std::isfinite(residuals.upper()[j]))
      problem.SetParameterUpperBound(x.data(), static_cast<int>(j), residuals.upper()[j]);
  }
  ceres::Solver::Options so;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = spec.max_iterations;
  so.num_threads = 1;  // the parallelism is in the simulations (Residuals)
  so.logging_type = ceres::SILENT;
  // The differences of simulations are good to ~1e-6 relative: tighter tolerances only
  // spend simulations on rejected steps.
  so.function_tolerance = 1e-7;
  so.parameter_tolerance = 1e-6;
  Progress progress(options);
  so.callbacks.push_back(&progress);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (summary.termination_type == ceres::FAILURE || !summary.IsSolutionUsable())
    throw RuntimeError("fit: the solver failed: " + summary.message);
  result.cost_start = summary.initial_cost;
  result.cost = summary.final_cost;
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.termination = summary.message;
  result.evaluations = summary.num_residual_evaluations + summary.num_jacobian_evaluations;
  // The Jacobian at the optimum, for the uncertainties.
  Eigen::VectorXd r(residuals.size());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(residuals.size(), n);
  if (!residuals.evaluate(x.data(), r.data(), J.data(), "final"))
    throw RuntimeError("fit: the simulation fails at the optimum");
  result.residuals = residuals.size();
  for (std::size_t j = 0; j < n; ++j) {
    FitEstimate e;
    e.name = model.names()[j];
    e.start = model.start()[j];
    e.value = x[j] * model.scale()[j];
    const double tol = 1e-6 * model.scale()[j];
    e.at_bound = std::abs(e.value - model.lower()[j]) < tol ||
                 std::abs(e.value - model.upper()[j]) < tol;
    result.estimates.push_back(e);
  }
  estimate_uncertainty(J, r, model.scale(), result.estimates, result);
  for (const auto& e : result.estimates)
    if (e.at_bound)
      result.warnings.push_back(fmt::format("{} ends on a bound ({}): its uncertainty assumes an "
                                            "interior optimum",
                                            e.name, e.value));
  std::vector<double> p(n);
  for (std::size_t j = 0; j < n; ++j) p[j] = result.estimates[j].value;
  write_fit_outputs(model, p, options.figures, result);
  return result;
}

}  // namespace aidrive
