// What the fit tests share: a fit run as the tests run it, and its results by name.
#pragma once

#include <catch2/catch.hpp>
#include <string>

#include "analysis/fit.hpp"
#include "tests/support/sim_helpers.hpp"

namespace aidrive::test {

/// `spec` fitted on two threads, without figures.
inline FitResult fit_without_figures(const FitSpec& spec) {
  FitOptions opt;
  opt.jobs = 2;
  opt.figures = false;
  return run_fit(spec, all_blocks(), opt);
}

/// The estimate of parameter `name` (the test fails without one).
inline const FitEstimate& estimate(const FitResult& r, const std::string& name) {
  for (const auto& e : r.estimates)
    if (e.name == name) return e;
  FAIL("no estimate " << name);
  throw;
}

}  // namespace aidrive::test
