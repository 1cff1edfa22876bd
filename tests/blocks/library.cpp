// The generic library as a whole: registration, documentation, and the rule
// that output(), derivatives() and update() never allocate.
#include <set>

#include "blocks/generic/register.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/blocks/harness.hpp"

using namespace aidrive;
using namespace aidrive::test;

namespace {

const Registry& generic() {
  static const Registry r = [] {
    Registry reg;
    register_generic_blocks(reg);
    return reg;
  }();
  return r;
}

// Typical instances of every type: parameters, and the sizes of the signals
// wired to the inputs.
struct Example {
  std::string type;
  std::vector<std::pair<std::string, Value>> params;
  std::vector<int> wired;
};

std::vector<Example> examples() {
  return {
      {"constant", {{"value", vec({1, 2})}}, {}},
      {"clock", {}, {}},
      {"step", {{"after", vec({1, 2, 3})}}, {}},
      {"sine", {{"amplitude", vec({1, 2})}}, {}},
      {"samples", {{"times", vec({0, 1, 2})}, {"values", mat({{1, 2}, {3, 4}, {5, 7}})}}, {}},
      {"gain", {{"k", mat({{1, 2, 3}, {4, 5, 6}})}}, {}},
      {"gain", {{"k", vec({1, 2})}}, {}},
      {"gain", {{"k", num(3)}}, {4}},
      {"sum", {{"signs", Value::string("+-+")}}, {3, 3, 3}},
      {"saturation", {{"lower", num(-1)}, {"upper", num(1)}}, {4}},
      {"selector", {{"indices", vec({1, 0})}}, {2}},
      {"mux", {{"sizes", vec({2, 3})}}, {}},
      {"integrator", {{"initial", vec({1, 2})}}, {}},
      {"integrator", {{"rate", num(100)}}, {3}},
      {"zoh", {{"rate", num(10)}}, {3}},
      {"unit_delay", {{"rate", num(10)}}, {3}},
      {"state_space",
       {{"A", mat({{0, 1}, {-2, -3}})},
        {"B", mat({{0}, {1}})},
        {"C", mat({{1, 0}})},
        {"D", mat({{0.5}})}},
       {}},
      {"expression",
       {{"dx", Value::strings({"x[1]", "-sin(x[0]) + u[1]"})},
        {"x0", vec({0.1, 0})},
        {"y", Value::strings({"x[0] * cos(u[0]) + t", "2^u[2]"})}},
       {3}},
  };
}

std::unique_ptr<Block> make(const Example& e) {
  Params p("b", e.type);
  for (const auto& [name, value] : e.params) p.set(name, value);
  Built built = generic().find(e.type)->make(p);
  return std::move(std::get<std::unique_ptr<Block>>(built));
}

// "in1, in2, ..." documents every port named in<k>.
bool documented(const std::vector<PortDoc>& docs, const std::string& port) {
  for (const PortDoc& d : docs) {
    if (d.name == port) return true;
    if (d.name == "in1, in2, ..." && port.size() > 2 && port.rfind("in", 0) == 0 &&
        port.find_first_not_of("0123456789", 2) == std::string::npos)
      return true;
  }
  return false;
}

}  // namespace

TEST_CASE("the generic library registers every block type, documented") {
  const std::set<std::string> expected{"constant", "clock",      "step",       "sine", "samples", "gain",
                                       "sum",      "saturation", "selector",   "mux",  "integrator",
                                       "zoh",      "unit_delay", "state_space", "expression"};
  const auto types = generic().types();
  CHECK(std::set<std::string>(types.begin(), types.end()) == expected);
  for (const auto& [type, entry] : generic().entries()) {
    INFO(type);
    CHECK(entry.doc.type == type);
    CHECK_FALSE(entry.doc.summary.empty());
    for (const ParamDoc& p : entry.doc.params) {
      INFO(p.name);
      CHECK_FALSE(p.doc.empty());
    }
    for (const PortDoc& p : entry.doc.inputs) CHECK_FALSE((p.doc.empty() || p.size.empty()));
    for (const PortDoc& p : entry.doc.outputs) CHECK_FALSE((p.doc.empty() || p.size.empty()));
  }
}

TEST_CASE(
    "every port of every generic block is in its BlockDoc, as is every parameter of the examples") {
  std::set<std::string> covered;
  for (const Example& example : examples()) covered.insert(example.type);
  const auto types = generic().types();
  CHECK(covered == std::set<std::string>(types.begin(), types.end()));  // an example per type
  for (const Example& example : examples()) {
    INFO(example.type);
    const BlockDoc& doc = generic().find(example.type)->doc;
    const auto block = make(example);
    for (const Port& p : block->inputs()) {
      INFO(p.name);
      CHECK(documented(doc.inputs, p.name));
    }
    for (const Port& p : block->outputs()) {
      INFO(p.name);
      CHECK(documented(doc.outputs, p.name));
    }
    for (const auto& [name, value] : example.params) {
      INFO(name);
      bool listed = false;
      for (const ParamDoc& d : doc.params) listed = listed || d.name == name;
      CHECK(listed);
    }
  }
}

TEST_CASE("the allocation counter sees allocations") {
  if (!allocation_counting_available()) return allocation_counting_unavailable("the counter");
  AllocationCounter counter;
  Vector big = Vector::Zero(1000);
  CHECK(counter.count() > 0);
  CHECK(big.size() == 1000);
}

TEST_CASE("output, derivatives and update of every generic block allocate nothing") {
  if (!allocation_counting_available()) return allocation_counting_unavailable("generic blocks");
  for (const Example& example : examples()) {
    INFO(example.type);
    Harness h(make(example), example.wired);
    for (Vector& u : h.u) u.setLinSpaced(-1.0, 2.0);
    AllocationCounter counter;
    for (double t : {0.0, 0.5, 2.0}) {
      h.output(t);
      h.derivatives(t);
      h.update(t);
    }
    CHECK(counter.count() == 0);
  }
}
