#include "engine/solvers/sundials_common.hpp"

#include <fmt/format.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <limits>

#include "engine/errors.hpp"
#include "engine/simulator.hpp"
#include "engine/solvers/solver.hpp"

namespace aidrive::sundials {

void Messages::handler(int, const char* module, const char* function, char* msg, void* user) {
  static_cast<Messages*>(user)->last = fmt::format("{} ({}): {}", function, module, msg);
}

void Jacobian::init(OdeSystem& f, int n, RunStats& stats) {
  f_ = &f;
  stats_ = &stats;
  n_ = n;
  copy_ = Eigen::MatrixXd::Zero(n, n);
}

int Jacobian::form(double t, N_Vector y, N_Vector fy, SUNMatrix J, N_Vector tmp, bool at_restart,
                   N_Vector ewt, double h) {
  Eigen::Map<Eigen::MatrixXd> Jm(SM_DATA_D(J), n_, n_);
  if (at_restart && saved_ && !given_ && restarts_since_ < restarts) {
    Jm = copy_;
    given_ = true;
    ++restarts_since_;
    return 0;
  }
  const int flag = f_->difference_jacobian()
                       ? difference(t, y, fy, J, tmp, ewt, h)
                       : f_->jacobian(t, N_VGetArrayPointer(y), SM_DATA_D(J));
  if (flag != 0) return flag;
  copy_ = Jm;
  saved_ = true;
  given_ = true;  // this interval has its fresh one
  restarts_since_ = 0;
  ++stats_->jacobians;
  return 0;
}

int Jacobian::difference(double t, N_Vector y, N_Vector fy, SUNMatrix J, N_Vector tmp,
                         N_Vector ewt, double h) {
  double* yd = N_VGetArrayPointer(y);
  const double* fyd = N_VGetArrayPointer(fy);
  double* ft = N_VGetArrayPointer(tmp);
  const double* w = N_VGetArrayPointer(ewt);
  const double uround = std::numeric_limits<double>::epsilon(), srur = std::sqrt(uround);
  const double fnorm = N_VWrmsNorm(fy, ewt);
  const double min_inc =
      fnorm != 0 ? 1000 * std::abs(h) * uround * static_cast<double>(n_) * fnorm : 1.0;
  for (int j = 0; j < n_; ++j) {
    const double yj = yd[j];
    const double inc = std::max(srur * std::abs(yj), min_inc / w[j]);
    yd[j] += inc;
    const int flag = f_->rhs(t, yd, ft);
    yd[j] = yj;
    if (flag != 0) return flag;
    double* col = SM_COLUMN_D(J, j);
    for (int i = 0; i < n_; ++i) col[i] = (ft[i] - fyd[i]) / inc;
  }
  return 0;
}

std::string largest_local_error(const OdeSystem& f, N_Vector local_errors, N_Vector weights) {
  const double* e = N_VGetArrayPointer(local_errors);
  const double* w = N_VGetArrayPointer(weights);
  const int n = f.size();
  int worst = 0;
  for (int i = 1; i < n; ++i)
    if (std::abs(e[i] * w[i]) > std::abs(e[worst] * w[worst])) worst = i;
  return "largest local error in " + f.describe_state(worst);
}

void fail(const char* solver, double t, int flag, const std::string& message,
          const std::string& culprit) {
  throw RuntimeError(fmt::format("solver {} failed at t = {} s: {}{}", solver, t,
                                 message.empty() ? fmt::format("flag {}", flag) : message,
                                 culprit.empty() ? "" : "; " + culprit));
}

}  // namespace aidrive::sundials
