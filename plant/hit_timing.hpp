// What a robot block (jackal_ros, jackal_ros2) measures of its hits on the wall clock:
// each hit's lateness against its grid time, the age of the newest wheel-speed sample at
// the hit, the time from the hit to the command handed to the middleware and, with a
// timing log, one CSV row per hit: t, hit, joint_states_arrival, joint_states_stamp,
// sent, w_L, w_R (steady clock in s; the stamp in the robot's time). The log is buffered
// (1 MiB, set up before the run) so that a hit does not allocate.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "plant/duration_histogram.hpp"
#include "plant/sensor_latch.hpp"

namespace aidrive::robot_io {

class HitTiming {
 public:
  explicit HitTiming(double rate);
  ~HitTiming();
  HitTiming(const HitTiming&) = delete;
  HitTiming& operator=(const HitTiming&) = delete;

  /// Opens the timing log and writes its header; throws RuntimeError naming `who`.
  void open_log(const std::string& path, const std::string& who);
  /// A hit at simulated time `t` begins now (the block's output()).
  void hit(double t);
  /// The age at this hit of the newest wheel-speed sample, s.
  void sensor_age(double age) { age_.add(age); }
  /// This hit's command was handed to the middleware now (update()): the hit-to-send
  /// time, and the log's row with the sensors the hit used.
  void sent(double t, const SensorSample& s);
  /// Flushes and closes the log (idempotent).
  void close_log();

  long hits() const { return hits_; }
  /// The report's lines: the ages of `topic` and the hit-to-`verb` times; the lateness.
  std::vector<std::string> report(const std::string& topic, const std::string& verb) const;

 private:
  double rate_;
  Clock::time_point wall_zero_{}, hit_at_{};
  long hits_ = 0, late_ = 0;
  double max_lateness_ = 0.0;
  DurationHistogram age_, compute_;
  std::FILE* log_ = nullptr;
  std::vector<char> buffer_;
};

}  // namespace aidrive::robot_io
