// Once a jackal_sim run has started, its blocks allocate nothing: output(),
// derivatives() and update() of every part, in every mode, with noise.
#include <catch2/catch.hpp>
#include <optional>

#include "tests/plant/jackal_diagram.hpp"
#include "tests/support/alloc_counter.hpp"

using namespace aidrive;
using namespace aidrive::test;

namespace {
// Counts from the second logged row (CVODE's one-time set-up is on its first step) to the last.
class CountingSink : public LogSink {
 public:
  void header(const std::vector<std::string>&) override {}
  void row(double, const std::vector<double>&) override {
    if (rows_ == 1) counter_.emplace();
    if (counter_) last_ = counter_->count();
    ++rows_;
  }
  void flush() override {}
  long allocations() const { return last_; }

 private:
  std::optional<AllocationCounter> counter_;
  long last_ = 0, rows_ = 0;
};
}  // namespace

TEST_CASE("jackal_sim: a running simulation allocates nothing", "[plant]") {
  if (!allocation_counting_available()) {
    WARN("allocation counting is unavailable in this build (sanitizers)");
    return;
  }
  for (const char* mode : {"pwm", "velocity", "twist"}) {
    JackalRun r;
    r.mode = mode;
    r.command = "{type: step, time: 0.2, before: [0, 0], after: [0.1, 0.3]}";
    r.duration = 1.0;
    r.plant_extra = ", encoder_latency: 2, encoder_counts_per_rev: 1152";
    LoadedDiagram d = load_diagram_string(jackal_yaml(r), all_blocks());
    CountingSink sink;
    Simulator sim(*d.diagram, d.time);
    sim.set_log(&sink, d.log);
    sim.run();
    CAPTURE(mode);
    CHECK(sink.allocations() == 0);
  }
}
