// aidrive fit on a real recording: a Husky A200 on indoor flooring (BorealTC,
// tests/data/husky_flooring/PROVENANCE.md). The measured wheel speeds drive the plant;
// the fit finds how the floor turns a wheel-speed difference into a yaw rate (the
// lateral friction against the longitudinal one) and the IMU's lag, and predicts the
// yaw rate of a held-out run.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "analysis/fit.hpp"
#include "tests/fit/fit_helpers.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/sim_helpers.hpp"

using namespace aidrive;
using namespace aidrive::test;

namespace {

const FitScore& score(const FitResult& r, const std::string& recording) {
  for (const auto& s : r.scores)
    if (s.recording == recording) return s;
  FAIL("no score for " << recording);
  throw;
}

}  // namespace

TEST_CASE("aidrive fit of a real Husky on flooring: the floor's lateral friction is "
          "identified and predicts the held-out run's yaw rate",
          "[fit][no-asan]") {
  FitSpec spec = load_fit(source_path("tests/data/husky_flooring/fit.yaml"));
  // The file also fits run 08's IMU lag (docs/fitting.md gives that result); kept at 0
  // here, the fit needs a few simulations instead of dozens. Not in the sanitized build
  // (about 77 s there): the synthetic fits run the same code under ASan.
  REQUIRE(spec.recordings[0].fit_delay);
  spec.recordings[0].fit_delay = false;
  spec.out = (std::filesystem::path(fresh_dir("aidrive_fit_husky")) / "out").string();
  const FitResult r = fit_without_figures(spec);
  const auto& mu = estimate(r, "params.mu_lateral");
  const auto& fitted = score(r, "run-08");
  const auto& held = score(r, "run-01");
  INFO("mu_lateral " << mu.value << " +- " << mu.sigma << ", fitted rms " << fitted.rms
                     << " R^2 " << fitted.r2 << ", held out rms " << held.rms << " R^2 "
                     << held.r2);
  CHECK(r.cost < 0.95 * r.cost_start);  // the start 0.39 is off
  CHECK(mu.identified);
  CHECK_FALSE(mu.at_bound);
  CHECK(mu.sigma < 0.05 * mu.value);
  // Lateral below longitudinal (0.5): the turn costs more than the track alone explains.
  CHECK(mu.value > 0.25);
  CHECK(mu.value < 0.45);
  REQUIRE(held.validation);
  // Measured: held out R^2 0.61, rms 0.039 rad/s; fitted rms 0.033 rad/s.
  CHECK(held.r2 > 0.5);
  CHECK(held.rms < 0.045);
  CHECK(fitted.rms < 0.04);
}
