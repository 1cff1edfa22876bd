// The divergence guard's vector test (engine/divergence.hpp): branch-free, two
// elements per comparison, so every position of short and long vectors is
// checked (the pairs and the odd tail), and the run stops at the first hit.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/divergence.hpp"
#include "engine/errors.hpp"
#include "tests/support/sim_helpers.hpp"

using Catch::Matchers::Contains;

TEST_CASE("the divergence test finds a bad element at every position of vectors of 0 to 11",
          "[engine][runtime]") {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double bound = 10.0;
  for (int n = 0; n <= 11; ++n) {
    INFO("n = " << n);
    std::vector<double> v(n);
    for (int i = 0; i < n; ++i) v[i] = i % 2 ? -bound : bound;  // on the bound: within
    CHECK(aidrive::within_bound(v.data(), n, bound));
    for (int i = 0; i < n; ++i)
      for (double bad : {nan, inf, -inf, std::nextafter(bound, inf), -11.0}) {
        INFO("element " << i << " = " << bad);
        std::vector<double> w = v;
        w[i] = bad;
        CHECK_FALSE(aidrive::within_bound(w.data(), n, bound));
        CHECK(aidrive::first_outside_bound(w.data(), n, bound) == i);
      }
  }
}

TEST_CASE("under an infinite bound the divergence test passes Inf and stops only NaN",
          "[engine][runtime]") {
  const double inf = std::numeric_limits<double>::infinity();
  for (int n = 1; n <= 5; ++n) {
    std::vector<double> v(n, 1.0);
    v[n - 1] = -inf;
    CHECK(aidrive::within_bound(v.data(), n, inf));
    v[0] = std::numeric_limits<double>::quiet_NaN();
    CHECK_FALSE(aidrive::within_bound(v.data(), n, inf));
  }
}

TEST_CASE("a discrete loop stops at the first hit where one element of an output leaves its bound",
          "[engine][runtime]") {
  // acc.out = 0.1 k e_j at hit k (10 Hz): 0.5 > 0.45 at k = 5, t = 0.5 s, in
  // element j of a 5-vector (j = 1 in the pairs, j = 4 the tail).
  struct Case {
    const char* value;
    int element;
  };
  for (const Case& c : {Case{"[0, 1, 0, 0, 0]", 1}, Case{"[0, 0, 0, 0, 1]", 4}}) {
    INFO(c.value);
    const std::string yaml = std::string("time: {duration: 2}\nblocks:\n  k: {type: constant, value: ") +
                             c.value +
                             "}\n  acc: {type: integrator, rate: 10}\n"
                             "  g: {type: gain, k: 1, bound: 0.45}\n"
                             "wires: [k.out -> acc.in, acc.out -> g.in]\n";
    CHECK_THROWS_WITH(aidrive::test::run_yaml(yaml),
                      Contains("block 'g' (gain): output 'out'[" + std::to_string(c.element) +
                               "] = 0.5 exceeds the divergence bound 0.45 at t = 0.5 s"));
  }
}
