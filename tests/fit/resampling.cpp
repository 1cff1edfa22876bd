// The recorded side's resampling: the natural cubic spline a fitted delay is read on.
#include <catch2/catch.hpp>
#include <cmath>

#include "analysis/fit_data.hpp"

using namespace aidrive;

namespace {

// sin(t) sampled at 20 Hz over [0, 3], as an encoder column would be.
Series sampled_sine() {
  Series s;
  for (int k = 0; k <= 60; ++k) {
    s.t.push_back(0.05 * k);
    s.v.push_back(std::sin(0.05 * k));
  }
  return s;
}

}  // namespace

TEST_CASE("a recorded column's cubic spline passes its rows and follows a smooth signal "
          "between them far better than linear interpolation",
          "[fit]") {
  Series s = sampled_sine();
  s.make_smooth();
  for (std::size_t k = 0; k < s.t.size(); ++k) CHECK(s.smooth_at(s.t[k]) == Approx(s.v[k]).margin(1e-12));
  // Between the rows, away from the natural ends: linear is off by up to h^2/8 = 3e-4.
  double worst = 0;
  for (double t = 0.5; t < 2.5; t += 0.0125) worst = std::max(worst, std::abs(s.smooth_at(t) - std::sin(t)));
  CHECK(worst < 1e-5);
  CHECK(std::isnan(s.smooth_at(-0.01)));
  CHECK(std::isnan(s.smooth_at(3.01)));
}

TEST_CASE("a recorded column's cubic spline has no kink at its rows: the slope a fitted delay "
          "sees is continuous",
          "[fit]") {
  Series s = sampled_sine();
  s.make_smooth();
  const double h = 1e-6;
  for (int k = 10; k < 50; k += 7) {
    const double t = 0.05 * k;
    const double left = (s.smooth_at(t) - s.smooth_at(t - h)) / h;
    const double right = (s.smooth_at(t + h) - s.smooth_at(t)) / h;
    INFO("row " << k << ": slope " << left << " left, " << right << " right");
    CHECK(std::abs(left - right) < 1e-4);  // linear: jumps by ~h f'' = 0.05 sin(t)
    CHECK(left == Approx(std::cos(t)).margin(1e-4));
  }
}
