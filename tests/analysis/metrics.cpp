// Metrics against closed forms of first- and second-order step responses.
#include "analysis/metrics.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "analysis/study.hpp"
#include "engine/errors.hpp"
#include "tests/support/sim_helpers.hpp"

namespace m = aidrive::metrics;

namespace {
struct Signal {
  std::vector<double> t, y;
};
Signal sampled(double t_end, double dt, const std::function<double(double)>& f) {
  Signal s;
  for (int k = 0; k * dt <= t_end + 1e-12; ++k) {
    s.t.push_back(k * dt);
    s.y.push_back(f(k * dt));
  }
  return s;
}
}  // namespace

TEST_CASE("first-order step: rise time is tau ln 9, 2% settling tau ln 50", "[analysis]") {
  const double tau = 0.2, t0 = 1.0, dt = 1e-4;
  auto s = sampled(5, dt,
                   [&](double t) { return t < t0 ? 0.0 : 3.0 * (1 - std::exp(-(t - t0) / tau)); });
  CHECK(*m::rise_time(s.t, s.y, t0, 3.0) == Approx(tau * std::log(9.0)).margin(2 * dt));
  CHECK(*m::settling_time(s.t, s.y, t0, 3.0) == Approx(tau * std::log(50.0)).margin(2 * dt));
  CHECK(m::overshoot_percent(s.t, s.y, t0, 3.0) == Approx(0).margin(1e-9));
  CHECK(m::mean(s.t, s.y, 4, 5) == Approx(3.0).epsilon(1e-6));
}

TEST_CASE("second-order step: overshoot is exp(-zeta pi / sqrt(1 - zeta^2))", "[analysis]") {
  const double zeta = 0.3, wn = 5, t0 = 0.5, wd = wn * std::sqrt(1 - zeta * zeta);
  auto s = sampled(10, 1e-4, [&](double t) {
    if (t < t0) return 0.0;
    double u = t - t0;
    return 1 - std::exp(-zeta * wn * u) *
                   (std::cos(wd * u) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * u));
  });
  CHECK(m::overshoot_percent(s.t, s.y, t0, 1.0) ==
        Approx(100 * std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta))).epsilon(1e-3));
  auto ts = m::settling_time(s.t, s.y, t0, 1.0);
  REQUIRE(ts);
  CHECK(*ts > 2.0);  // the envelope exp(-zeta wn t) reaches 2 % after about 2.6 s
  CHECK(*ts < 3.0);
}

TEST_CASE("metrics say when a signal never settles or never rises", "[analysis]") {
  auto s = sampled(5, 0.01, [](double t) { return std::sin(10 * t); });
  CHECK_FALSE(m::settling_time(s.t, s.y, 0, 0.5).has_value());
  CHECK_FALSE(m::rise_time(s.t, s.y, 0, 5.0).has_value());
  CHECK(m::rms_deviation(s.t, s.y, 0, 5) == Approx(std::sqrt(0.5)).epsilon(0.02));
  CHECK(m::peak_abs(s.t, s.y, 0, 5) == Approx(1).epsilon(1e-3));
  CHECK_FALSE(m::bounded(std::vector<double>{1, NAN}, 10));
  CHECK_FALSE(m::bounded(std::vector<double>{1, 20}, 10));
  CHECK(m::bounded(std::vector<double>{1, -2}, 10));
}

TEST_CASE("a study runs every run, writes the report, table and figures", "[analysis][study]") {
  namespace fs = std::filesystem;
  auto study = aidrive::load_study(aidrive::test::source_path("examples/oscillator_study.yaml"));
  fs::path dir = fs::temp_directory_path() / "aidrive_study_test";
  fs::remove_all(dir);
  study.figures_dir = (dir / "figures").string();
  study.report = (dir / "RESULTS.md").string();
  study.csv = (dir / "RESULTS.csv").string();
  study.logs_dir = (dir / "logs").string();
  for (auto& r : study.runs) r.diagram = aidrive::test::source_path(r.diagram);
  aidrive::StudyOptions opt;
  opt.jobs = 2;
  int lines = 0;
  opt.progress = [&](const std::string&) { ++lines; };
  auto out = aidrive::run_study(study, aidrive::test::all_blocks(), opt);
  REQUIRE(out.size() == 3);
  CHECK(lines == 3);
  for (const auto& o : out) {
    CHECK(o.ok);
    CHECK(fs::file_size(o.figure) > 10000);
    CHECK(*o.values.at("stable") == 1.0);
    CHECK(*o.values.at("final") == Approx(0.25).epsilon(0.01));  // 1 / omega^2
  }
  // More damping: less overshoot.
  CHECK(*out[0].values.at("overshoot [%]") > *out[1].values.at("overshoot [%]"));
  CHECK(*out[1].values.at("overshoot [%]") > *out[2].values.at("overshoot [%]"));
  std::ifstream md(study.report);
  std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  CHECK(text.find("## critically damped") != std::string::npos);
  CHECK(text.find("| [damping-0.4](figures/damping-0.4.png) |") != std::string::npos);
  CHECK(fs::exists(study.csv));
}

TEST_CASE("a study with a bad run or metric is rejected before running", "[analysis][study]") {
  namespace fs = std::filesystem;
  fs::path f = fs::temp_directory_path() / "aidrive_bad_study.yaml";
  std::ofstream(f) << "runs:\n  - {name: a, diagram: nothere.yaml}\nmetrics:\n  - {name: x, kind: "
                      "bogus, signal: a.b}\n";
  CHECK_THROWS_WITH(aidrive::load_study(f.string()),
                    Catch::Matchers::Contains("unknown metric kind 'bogus'"));
  std::ofstream(f) << "runs:\n  - {name: a, diagram: nothere.yaml}\n";
  auto s = aidrive::load_study(f.string());
  CHECK_THROWS_WITH(
      aidrive::run_study(s, aidrive::test::all_blocks(), {}),
      Catch::Matchers::Contains("run 'a'") && Catch::Matchers::Contains("does not exist"));
}

TEST_CASE("a study's compare panels draw one figure per group, and run figures can be switched off",
          "[analysis][study]") {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "aidrive_compare_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string diagram = aidrive::test::source_path("examples/damped_oscillator.yaml");
  std::ofstream(dir / "study.yaml")
      << "study: cmp\nrun_figures: false\nfigures: " << (dir / "fig").string()
      << "\nreport: " << (dir / "R.md").string() << "\nlogs: " << (dir / "logs").string()
      << "\ndefaults: {diagram: " << diagram << ", set: [time.duration=3]}\n"
      << "runs:\n"
      << "  - {name: soft, set: [params.damping=0.4], group: Damping (fig. 1)}\n"
      << "  - {name: hard, set: [params.damping=4], group: Damping (fig. 1)}\n"
      << "  - {name: alone, group: other, figure: true}\n"
      << "compare:\n"
      << "  - {title: position, signals: [\"plant.out[0]\"], range: [-1, 2]}\n"
      << "  - plant.out\n";
  auto study = aidrive::load_study((dir / "study.yaml").string());
  REQUIRE(study.compare.size() == 2);
  CHECK(study.compare[0].ymin == -1);
  CHECK_FALSE(study.runs[0].figure);
  CHECK(study.runs[2].figure);
  auto out = aidrive::run_study(study, aidrive::test::all_blocks(), {});
  CHECK(out[0].figure.empty());
  CHECK(out[1].figure.empty());
  CHECK(fs::exists(out[2].figure));
  const fs::path group_png = dir / "fig" / "cmp-damping-fig-1.png";
  REQUIRE(fs::exists(group_png));
  CHECK(fs::file_size(group_png) > 10000);
  CHECK(fs::exists(dir / "fig" / "cmp-other.png"));
  std::ifstream md(dir / "R.md");
  std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  CHECK(text.find("![Damping (fig. 1)](fig/cmp-damping-fig-1.png)") != std::string::npos);

  std::ofstream(dir / "bad.yaml") << "runs:\n  - {name: a, diagram: x.yaml}\ncompare:\n"
                                  << "  - {signals: [a.b], range: [2, 1]}\n";
  CHECK_THROWS_WITH(aidrive::load_study((dir / "bad.yaml").string()),
                    Catch::Matchers::Contains("low < high"));
}

TEST_CASE("a metric's signal may list alternatives, the first logged one is used",
          "[analysis][study]") {
  aidrive::MemoryLog log;
  log.header({"b.out[0]"});
  for (int k = 0; k <= 10; ++k) log.row(0.1 * k, {2.0});
  aidrive::MetricSpec m;
  m.name = "level";
  m.kind = "mean";
  m.signal = "a.out[0]";
  m.alternatives = {"b.out[0]"};
  CHECK(*aidrive::compute_metric(m, log, true) == Approx(2.0));
  m.alternatives = {"c.out[0]"};
  CHECK_THROWS_WITH(aidrive::compute_metric(m, log, true),
                    Catch::Matchers::Contains("'a.out[0]' or 'c.out[0]' is not logged"));
}

TEST_CASE("stable with a signal checks only that signal against its bound", "[analysis][study]") {
  aidrive::MemoryLog log;
  log.header({"wheel[0]", "energy[0]"});
  for (int k = 0; k <= 10; ++k) log.row(0.1 * k, {k % 2 ? 20.0 : -20.0, 5e3});
  aidrive::MetricSpec m;
  m.name = "stable";
  m.kind = "stable";
  m.bound = 1e4;
  CHECK(*aidrive::compute_metric(m, log, true) == 1.0);  // every column below 1e4
  m.signal = "wheel[0]";
  m.bound = 10;
  CHECK(*aidrive::compute_metric(m, log, true) == 0.0);  // the wheel swings to +-20
  m.bound = 25;
  CHECK(*aidrive::compute_metric(m, log, true) == 1.0);   // the energy column is not looked at
  CHECK(*aidrive::compute_metric(m, log, false) == 0.0);  // a run that stopped is not stable
}

namespace {
// Writes `text` as a study file and returns load_study's error ("" when it loads).
std::string study_error(const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path f = fs::temp_directory_path() / "aidrive_study_keys.yaml";
  std::ofstream(f) << text;
  try {
    aidrive::load_study(f.string());
  } catch (const aidrive::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("every unknown key of a study file is an error at its line and column",
          "[analysis][study]") {
  using Catch::Matchers::Contains;
  const std::string run = "runs:\n  - {name: a, diagram: d.yaml}\n";
  CHECK(study_error(run).empty());
  CHECK_THAT(study_error("runs:\n  - {name: a, diagram: d.yaml, sett: [aic.kappa_a=1]}\n"),
             Contains("aidrive_study_keys.yaml:2:32") &&
                 Contains("unknown run key 'sett'; did you mean 'set'?"));
  CHECK_THAT(study_error("defaults: {sett: [time.duration=1]}\n" + run),
             Contains("aidrive_study_keys.yaml:1:12") &&
                 Contains("unknown defaults key 'sett'; did you mean 'set'?"));
  CHECK_THAT(study_error("runs:\n  - {name: a, diagram: d.yaml, grop: g}\n"),
             Contains(":2:32") && Contains("unknown run key 'grop'; did you mean 'group'?"));
  CHECK_THAT(
      study_error(run + "metrics:\n  - {name: r, kind: rise_time, signal: a.out, form: 1.0}\n"),
      Contains(":4:47") && Contains("unknown metric key 'form'; did you mean 'from'?"));
  CHECK_THAT(study_error("titel: x\n" + run),
             Contains(":1:1") && Contains("unknown study key 'titel'; did you mean 'title'?"));
  CHECK_THAT(study_error(run + "compare: [{signals: [a.out], rnge: [0, 1]}]\n"),
             Contains("unknown compare panel key 'rnge'; did you mean 'range'?"));
  CHECK_THAT(study_error("runs:\n\t- {name: a}\n"), Contains("a tab at 2:1"));
}

TEST_CASE("a study run that diverges is marked unstable in its table", "[analysis][study]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "aidrive_study_unstable";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string diagram = aidrive::test::source_path("examples/damped_oscillator.yaml");
  // Negative damping: the oscillator grows as e^(t/2); a bound of 10 stops it in a few seconds.
  std::ofstream(dir / "s.yaml") << "study: unstable\nreport: " << (dir / "RESULTS.md").string()
                                << "\nlogs: " << (dir / "logs").string()
                                << "\ndefaults: {diagram: " << diagram
                                << "}\nruns:\n  - {name: calm}\n"
                                   "  - {name: growing, set: [params.damping=-1, time.bound=10]}\n"
                                   "metrics:\n  - {name: stable, kind: stable}\n";
  auto study = aidrive::load_study((dir / "s.yaml").string());
  aidrive::StudyOptions opt;
  opt.figures = false;
  auto out = aidrive::run_study(study, aidrive::test::all_blocks(), opt);
  REQUIRE(out.size() == 2);
  CHECK(out[0].ok);
  CHECK_FALSE(out[0].unstable);
  CHECK_FALSE(out[1].ok);
  CHECK(out[1].unstable);
  CHECK(*out[1].values.at("stable") == 0.0);
  std::ifstream md(study.report);
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  CHECK(text.find("| growing (**unstable**) |") != std::string::npos);
  CHECK(text.find("`growing` unstable (diverged): block 'plant'") != std::string::npos);
  std::ifstream csv(study.csv);
  const std::string table((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>());
  CHECK(table.find("run,group,ok,status,t_end") != std::string::npos);
  CHECK(table.find("growing,,0,unstable,") != std::string::npos);
  CHECK(table.find("calm,,1,ok,") != std::string::npos);
}

TEST_CASE("a study table quotes groups and metric names holding commas or quotes",
          "[analysis][study]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "aidrive_study_csv_quoting";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string diagram = aidrive::test::source_path("examples/damped_oscillator.yaml");
  std::ofstream(dir / "s.yaml")
      << "study: quoting\nreport: " << (dir / "RESULTS.md").string()
      << "\nlogs: " << (dir / "logs").string() << "\ndefaults: {diagram: " << diagram
      << "}\nruns:\n  - {name: calm, group: 'the 8 experiments, noise \"as on the robot\"', "
         "set: [time.duration=1]}\n"
         "metrics:\n  - {name: 'stable, bounded', kind: stable}\n";
  auto study = aidrive::load_study((dir / "s.yaml").string());
  aidrive::StudyOptions opt;
  opt.figures = false;
  REQUIRE(aidrive::run_study(study, aidrive::test::all_blocks(), opt).size() == 1);
  std::ifstream csv(study.csv);
  const auto rows = aidrive::csv_rows(
      std::string((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>()));
  REQUIRE(rows.size() == 2);
  CHECK(rows[0] == std::vector<std::string>{"run", "group", "ok", "status", "t_end",
                                            "stable, bounded"});
  REQUIRE(rows[1].size() == rows[0].size());
  CHECK(rows[1][0] == "calm");
  CHECK(rows[1][1] == "the 8 experiments, noise \"as on the robot\"");
  CHECK(rows[1][5] == "1");
}

TEST_CASE("IAE, ISE and ITAE integrate the error from the step time", "[analysis][metrics]") {
  std::vector<double> t, y, r;
  for (int k = 0; k <= 3000; ++k) {
    t.push_back(k * 0.001);             // 0 .. 3 s
    y.push_back(t.back() < 1 ? 0 : 1 - (t.back() - 1));  // error 1 - (t - 1) after t = 1
    r.push_back(t.back() < 1 ? 5 : 1);  // before the step time: not counted
  }
  using aidrive::metrics::Integral;
  // e = -(t - 1) on [1, 3]: |e| integrates to 2, e^2 to 8/3, (t - 1)|e| to 8/3.
  CHECK(aidrive::metrics::integral_error(t, y, r, 1, 3, Integral::iae) == Approx(2).epsilon(1e-4));
  CHECK(aidrive::metrics::integral_error(t, y, r, 1, 3, Integral::ise) == Approx(8.0 / 3).epsilon(1e-4));
  CHECK(aidrive::metrics::integral_error(t, y, r, 1, 3, Integral::itae) == Approx(8.0 / 3).epsilon(1e-4));
  CHECK(aidrive::metrics::integral_error(t, y, r, 1, 2, Integral::iae) == Approx(0.5).epsilon(1e-4));
}
