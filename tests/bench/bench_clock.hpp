// Small timing helpers shared by the benchmarks.
#pragma once

#include <algorithm>
#include <ctime>
#include <vector>

namespace aidrive::bench {

/// CPU time of this process, in seconds: on a shared machine it counts only our work.
inline double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Median of the samples (the upper one of an even count).
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace aidrive::bench
