// Memory over a long run: one simulated hour of the shipped hierarchical
// controller (diagrams/hierarchical.yaml as it is: rosenbrock3, the 500 Hz loop,
// sensor noise; its CSV log of every logged signal at 10 Hz, not the diagram's
// 500 Hz, which would write 1.7 GB, to a temporary file). The peak
// resident set (VmHWM) is read once per simulated minute; it must stay flat
// after start-up. Open descriptors are counted before and after.
//
//   bench_memory [duration s (default 3600)]
//
// Prints a Markdown section (scripts/bench.sh assembles docs/PERFORMANCE.md).
// Exits 1 if the peak grew by more than 64 kB after the first minute or a
// descriptor was left open.
#include <dirent.h>
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "blocks/ai/register.hpp"
#include "blocks/generic/register.hpp"
#include "engine/csv_log.hpp"
#include "engine/loader.hpp"
#include "engine/simulator.hpp"
#include "plant/register.hpp"

namespace {

using namespace aidrive;

long status_kb(const std::string& field) {  // e.g. "VmHWM:" from /proc/self/status
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == field) {
      long kb = -1;
      in >> kb;
      return kb;
    }
    in.ignore(4096, '\n');
  }
  return -1;
}

int open_fds() {
  int n = 0;
  if (DIR* d = opendir("/proc/self/fd")) {
    while (readdir(d)) ++n;
    closedir(d);
  }
  return n - 3;  // ".", ".." and the directory's own descriptor
}

// The CSV log, sampling the peak resident set every `every` simulated seconds.
class SamplingLog : public CsvLog {
 public:
  SamplingLog(const std::string& path, double every) : CsvLog(path), every_(every) {
    peaks_.reserve(256);
  }
  void row(double t, const std::vector<double>& values) override {
    CsvLog::row(t, values);
    if (t >= next_) {
      peaks_.push_back(status_kb("VmHWM:"));
      next_ += every_;
    }
  }
  const std::vector<long>& peaks() const { return peaks_; }

 private:
  double every_, next_ = 0.0;
  std::vector<long> peaks_;
};

}  // namespace

int main(int argc, char** argv) {
  const double duration = argc > 1 ? std::atof(argv[1]) : 3600.0;
  const auto diagram =
      (std::filesystem::path(__FILE__).parent_path() / "../../diagrams/hierarchical.yaml")
          .lexically_normal()
          .string();
  const auto dir = std::filesystem::temp_directory_path() / "aidrive_bench_memory";
  std::filesystem::create_directories(dir);
  Registry registry;
  register_generic_blocks(registry);
  register_ai_blocks(registry);
  register_plant_blocks(registry);

  const int fds_before = open_fds();
  const long rss_before = status_kb("VmRSS:");
  RunStats stats;
  std::vector<long> peaks;
  double wall = 0, log_rate = 0;
  std::uintmax_t log_bytes = 0;
  {
    LoadedDiagram d = load_diagram_file(
        diagram, registry,
        {parse_override(fmt::format("time.duration={}", duration)), parse_override("log.rate=10")});
    SamplingLog log((dir / "log.csv").string(), 60.0);
    log_rate = d.log.rate;
    Simulator sim(*d.diagram, d.time);
    sim.set_log(&log, d.log);
    const auto t0 = std::chrono::steady_clock::now();
    stats = sim.run();
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    peaks = log.peaks();
    log.flush();
    log_bytes = std::filesystem::file_size(dir / "log.csv");
  }
  const int fds_after = open_fds();
  std::filesystem::remove_all(dir);

  const long first = peaks.size() > 1 ? peaks[1] : -1;
  const long growth = peaks.size() > 1 ? peaks.back() - first : 0;
  const bool ok = stats.completed && peaks.size() > 1 && growth <= 64 && fds_after == fds_before;

  fmt::print("## Memory: one simulated hour of the hierarchical controller (bench_memory)\n\n");
  fmt::print(
      "diagrams/hierarchical.yaml as shipped (the default rule's rosenbrock3, the 500 Hz loop, sensor noise), {:.0f} s "
      "simulated in {:.0f} s wall, its CSV log (the diagram's signals at {:g} Hz, {:.1f} MB) "
      "written to a temporary file. Peak resident set (VmHWM) sampled at every simulated minute; "
      "{} sample hits, {} solver restarts.\n\n",
      stats.t_end, wall, log_rate, static_cast<double>(log_bytes) / 1e6, stats.sample_hits,
      stats.solver_restarts);
  fmt::print("| | kB |\n|---|---:|\n");
  fmt::print("| resident before loading the diagram | {} |\n", rss_before);
  fmt::print("| peak at t = 0 (after start-up) | {} |\n", peaks.empty() ? -1 : peaks.front());
  fmt::print("| peak at t = 60 s | {} |\n", first);
  fmt::print("| peak at t = {:.0f} s | {} |\n", 60.0 * static_cast<double>(peaks.size() - 1),
             peaks.empty() ? -1 : peaks.back());
  fmt::print("| growth after the first minute | {} |\n\n", growth);
  fmt::print("Open descriptors: {} before, {} after. {}\n\n", fds_before, fds_after,
             ok ? "Flat: target met." : "NOT flat: target missed.");
  return ok ? 0 : 1;
}
