// The latency histograms of the robot blocks' reports (jackal_ros, jackal_ros2).
#include "plant/duration_histogram.hpp"

#include <catch2/catch.hpp>

using aidrive::robot_io::DurationHistogram;

TEST_CASE("a duration histogram reports the true percentiles beyond its fine range", "[plant]") {
  DurationHistogram h(1e-5, 0.05);  // jackal_ros' sensor ages: 10 us bins to 50 ms
  // A 1 Hz stream sampled at 500 Hz: ages spread evenly over [0, 1) s.
  for (int i = 0; i < 5000; ++i) h.add((i % 500) / 500.0);
  CHECK(h.max() == 0.998);
  CHECK(h.percentile(0.99) == Approx(0.99).epsilon(0.011));  // bins 1 % wide beyond 50 ms
  CHECK(h.percentile(0.5) == Approx(0.5).epsilon(0.011));
  CHECK(h.percentile(0.01) == Approx(0.008).margin(1.1e-5));  // 10 us bins below 50 ms
  CHECK(h.percentile(1.0) == 0.998);                         // never above the maximum
}

TEST_CASE("a duration histogram keeps 10 us resolution in its fine range", "[plant]") {
  DurationHistogram h(1e-5, 0.05);
  for (int i = 0; i < 100; ++i) h.add(0.001234);
  h.add(3600.0);  // one hour: far beyond, still counted
  CHECK(h.percentile(0.5) == Approx(0.00124).margin(1e-9));
  CHECK(h.percentile(1.0) == 3600.0);
  CHECK(h.count() == 101);
}
