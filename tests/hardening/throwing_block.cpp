// A block that throws in the middle of a run (a bug in a block, a lost
// device): the run ends with a RuntimeError naming the block, the call and the
// time, every block is finished, and the log keeps each row before the fault.
#include <catch2/catch.hpp>
#include <stdexcept>

#include "blocks/generic/register.hpp"
#include "engine/csv_log.hpp"
#include "engine/errors.hpp"
#include "engine/loader.hpp"

using Catch::Matchers::Contains;

namespace {

int finished_abnormally = 0;

// Throws from `call` (output, derivatives or update) once t >= after.
class Thrower : public aidrive::Block {
 public:
  explicit Thrower(const aidrive::Params& p) : call_(p.string("call")), after_(p.number("after")) {
    if (call_ == "update") set_sample_time(aidrive::SampleTime::discrete(p.number("rate", 100)));
    add_input("in", 1);
    add_output("out", 1);
  }
  int continuous_state_size() const override { return call_ == "derivatives" ? 1 : 0; }
  int discrete_state_size() const override { return call_ == "update" ? 1 : 0; }
  bool feedthrough(int, int) const override { return false; }
  void output(const aidrive::Context& c, std::span<aidrive::Vector> y) override {
    if (call_ == "output" && c.t >= after_) throw std::runtime_error("sensor unplugged");
    y[0].setZero();
  }
  void derivatives(const aidrive::Context& c, aidrive::VecMap dx) override {
    if (c.t >= after_) throw std::logic_error("model out of its domain");
    dx.setZero();
  }
  void update(const aidrive::Context& c, aidrive::VecMap) override {
    if (c.t >= after_) throw std::out_of_range("table index out of range");
  }
  void finish(bool normal) override { finished_abnormally += normal ? 0 : 1; }

 private:
  std::string call_;
  double after_;
};

const aidrive::Registry& registry() {
  static const aidrive::Registry r = [] {
    aidrive::Registry reg;
    aidrive::register_generic_blocks(reg);
    reg.add({"thrower",
             "throws from one of its calls after a time (test only)",
             {{"call", "", "output | derivatives | update"},
              {"after", "", "s"},
              {"rate", "100", "Hz (update only)"}},
             {{"in", "1", ""}},
             {{"out", "1", ""}}},
            aidrive::make_factory<Thrower>());
    return reg;
  }();
  return r;
}

}  // namespace

TEST_CASE("a block that throws ends the run with its name, its call and the time",
          "[hardening][numerical]") {
  struct Case {
    const char* call;
    const char* solver;
    const char* what;
  };
  for (const Case& c : {Case{"output", "cvode-bdf", "sensor unplugged"},
                        Case{"output", "euler", "sensor unplugged"},
                        Case{"derivatives", "cvode-bdf", "model out of its domain"},
                        Case{"derivatives", "cvode-adams", "model out of its domain"},
                        Case{"derivatives", "euler", "model out of its domain"},
                        Case{"update", "cvode-bdf", "table index out of range"}}) {
    INFO(c.call << " under " << c.solver);
    const std::string yaml = std::string("time: {duration: 10, step: 0.001, solver: ") + c.solver +
                             "}\n"
                             "blocks:\n"
                             "  osc: {type: state_space, A: [[0, 1], [-4, -0.4]], B: [[0], [1]], "
                             "C: [[1, 0]], initial: [1, 0]}\n"
                             "  bad: {type: thrower, call: " +
                             c.call +
                             ", after: 0.505}\n"
                             "wires: [osc.out -> bad.in, bad.out -> osc.in]\n"
                             "log: {rate: 100}\n";
    auto d = aidrive::load_diagram_string(yaml, registry());
    aidrive::MemoryLog log;
    aidrive::Simulator sim(*d.diagram, d.time);
    sim.set_log(&log, d.log);
    finished_abnormally = 0;
    try {
      sim.run();
      FAIL("the run did not fail");
    } catch (const aidrive::RuntimeError& e) {
      const std::string msg = e.what();
      CHECK_THAT(msg, Contains("block 'bad' (thrower) failed in " + std::string(c.call)) &&
                          Contains(c.what) && Contains("at t = 0.5"));
    }
    CHECK(finished_abnormally == 1);
    // Rows at 0, 0.01, ..., 0.50: the fault is between 0.50 and 0.51 (update: at 0.51).
    REQUIRE(log.rows() >= 51);
    CHECK(log.t()[50] == Approx(0.5));
    CHECK(log.rows() <= 52);
  }
}
