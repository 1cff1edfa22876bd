// Soak: many runs in one process (the library API), and one long run, must not
// grow memory or leak file descriptors. Measured from /proc/self: resident set
// (statm), peak resident set (status VmHWM) and open descriptors (fd/).
// Under AddressSanitizer the allocator's quarantine makes RSS meaningless, so
// there only descriptors are checked (ASan's leak checker covers the heap).
#include <dirent.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/csv_log.hpp"
#include "engine/errors.hpp"
#include "tests/support/sim_helpers.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define AIDRIVE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AIDRIVE_ASAN 1
#endif
#endif

namespace fs = std::filesystem;

namespace {

#ifdef AIDRIVE_ASAN
constexpr bool measure_memory = false;
#else
constexpr bool measure_memory = true;
#endif

long resident_kb() {
  long pages = 0, resident = 0;
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  REQUIRE(f);
  REQUIRE(std::fscanf(f, "%ld %ld", &pages, &resident) == 2);
  std::fclose(f);
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

long peak_resident_kb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  long kb = -1;
  while (in >> key) {
    if (key == "VmHWM:") {
      in >> kb;
      break;
    }
    in.ignore(4096, '\n');
  }
  return kb;
}

int open_fds() {
  int n = 0;
  DIR* d = opendir("/proc/self/fd");
  REQUIRE(d);
  while (dirent* e = readdir(d)) n += e->d_name[0] != '.';
  closedir(d);
  return n - 1;  // the directory stream itself
}

// A small mixed diagram: a continuous oscillator under CVODE, a discrete
// integrator and a zoh feeding it back, a step event.
const char* small_diagram = R"(
time: {duration: 0.5, solver: cvode-bdf}
blocks:
  force: {type: step, time: 0.2, before: 0, after: 1}
  plant: {type: state_space, A: [[0, 1], [-4, -0.4]], B: [[0], [1]], C: [[1, 0]]}
  sample: {type: zoh, rate: 100}
  acc: {type: integrator, rate: 100}
  fb: {type: gain, k: -0.5}
  total: {type: sum, signs: "++"}
wires: [force.out -> total.in1, fb.out -> total.in2, total.out -> plant.in,
        plant.out -> sample.in, sample.out -> acc.in, acc.out -> fb.in]
log: {rate: 100}
)";

const char* diverging_diagram = R"(
time: {duration: 100, solver: cvode-bdf}
blocks:
  u: {type: constant, value: 0}
  grow: {type: state_space, A: [[60]], B: [[0]], C: [[1]], initial: [1]}
wires: [u.out -> grow.in]
log: {rate: 10}
)";

// One run of each kind a long-lived process sees: a normal run logged to a
// CSV file, a run that fails with a RuntimeError, a diagram that is rejected.
void one_round(const std::string& dir, int k) {
  {
    auto d = aidrive::load_diagram_string(small_diagram, aidrive::test::all_blocks());
    aidrive::CsvLog log(dir + "/log" + std::to_string(k % 3) + ".csv");
    aidrive::Simulator sim(*d.diagram, d.time);
    sim.set_log(&log, d.log);
    REQUIRE(sim.run().completed);
  }
  {
    auto d = aidrive::load_diagram_string(diverging_diagram, aidrive::test::all_blocks());
    aidrive::MemoryLog log;
    aidrive::Simulator sim(*d.diagram, d.time);
    sim.set_log(&log, d.log);
    REQUIRE_THROWS_AS(sim.run(), aidrive::RuntimeError);
  }
  REQUIRE_THROWS_AS(aidrive::load_diagram_string("blocks:\n  g: {type: gain, k: 2}\n",
                                                 aidrive::test::all_blocks()),
                    aidrive::InputError);
}

}  // namespace

TEST_CASE("200 back-to-back runs in one process leak neither memory nor descriptors",
          "[hardening][soak]") {
  const fs::path dir = fs::temp_directory_path() / "aidrive_soak";
  fs::remove_all(dir);
  fs::create_directories(dir);
  constexpr int warm_up = 20, rounds = 200;
  for (int k = 0; k < warm_up; ++k) one_round(dir.string(), k);
  const long rss0 = resident_kb();
  const int fds0 = open_fds();
  for (int k = warm_up; k < rounds; ++k) one_round(dir.string(), k);
  const long rss1 = resident_kb();
  const int fds1 = open_fds();
  std::printf(
      "soak: %d rounds (3 runs each): RSS %ld kB after %d rounds, %ld kB after %d; "
      "%d open descriptors before, %d after\n",
      rounds, rss0, warm_up, rss1, rounds, fds0, fds1);
  CHECK(fds1 == fds0);
  // A leak of one Eigen vector or one string per run would show as growth
  // proportional to the 540 runs; allow allocator noise of a few pages.
  if (measure_memory) CHECK(rss1 - rss0 <= 256);
  fs::remove_all(dir);
}

namespace {
// Logs to CSV and samples the peak resident set once per simulated minute.
class SamplingCsvLog : public aidrive::CsvLog {
 public:
  SamplingCsvLog(const std::string& path, int rows_per_sample)
      : CsvLog(path), every_(rows_per_sample) {
    peak_.reserve(128);
  }
  void row(double t, const std::vector<double>& values) override {
    CsvLog::row(t, values);
    if (rows_++ % every_ == 0) peak_.push_back(peak_resident_kb());
  }
  const std::vector<long>& peaks() const { return peak_; }

 private:
  int every_;
  long rows_ = 0;
  std::vector<long> peak_;
};
}  // namespace

TEST_CASE("a one-hour simulated run keeps a flat peak memory after start-up", "[hardening][soak]") {
  // The small diagram for 3600 s: 360,000 discrete hits per block, a CSV log
  // at 10 Hz (36,000 rows), solver restarts at every hit.
  const fs::path dir = fs::temp_directory_path() / "aidrive_soak_hour";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto d = aidrive::load_diagram_string(
      small_diagram, aidrive::test::all_blocks(),
      {aidrive::parse_override("time.duration=3600"), aidrive::parse_override("log.rate=10")});
  SamplingCsvLog log((dir / "log.csv").string(), 600);
  aidrive::Simulator sim(*d.diagram, d.time);
  sim.set_log(&log, d.log);
  const auto stats = sim.run();
  REQUIRE(stats.completed);
  CHECK(stats.t_end == 3600);
  const auto& peaks = log.peaks();
  REQUIRE(peaks.size() == 61);  // t = 0, 60, ..., 3600 s
  std::printf(
      "soak: 1 h simulated, %ld sample hits, %ld solver restarts: peak RSS %ld kB at "
      "t = 60 s, %ld kB at t = 3600 s\n",
      stats.sample_hits, stats.solver_restarts, peaks[1], peaks.back());
  if (measure_memory) CHECK(peaks.back() - peaks[1] <= 64);
  fs::remove_all(dir);
}
