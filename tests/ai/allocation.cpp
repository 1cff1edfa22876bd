// After construction, a layer step (output, derivatives, update) and the other
// active inference blocks allocate nothing on the heap. This file replaces
// glibc's malloc family with counting versions for the whole test executable
// (they count only while a test switches counting on). The global operator new
// of libstdc++ and Eigen's allocator both go through malloc, so both are counted;
// the first check below makes sure of that.
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <new>

#include "blocks/ai/df_dmu_v.hpp"
#include "blocks/ai/df_dmu_x.hpp"
#include "blocks/ai/eps_x.hpp"
#include "blocks/ai/free_energy.hpp"
#include "blocks/ai/generalizer.hpp"
#include "blocks/ai/kinematic_map.hpp"
#include "blocks/ai/layer.hpp"
#include "tests/ai/fixture.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define AIDRIVE_AI_NO_COUNTING 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define AIDRIVE_AI_NO_COUNTING 1
#endif
#endif

namespace {
// This file counts with its own allocator hooks (it cannot link tests/support's, which
// define the same symbols), so it states the AIDRIVE_REQUIRE_ALL rule itself: fail
// where counting is required (CI), warn where a developer's build cannot count.
[[maybe_unused]] void counting_unavailable(const char* what) {
#ifdef AIDRIVE_REQUIRE_ALLOCATION_COUNTING
  FAIL(what << ": allocation counting is unavailable in a build that requires it "
               "(AIDRIVE_REQUIRE_ALL=ON; it needs glibc without a sanitizer)");
#else
  WARN(what << ": allocation counting is unavailable in this build (sanitizer or not glibc)");
#endif
}
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
[[maybe_unused]] void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if !defined(AIDRIVE_AI_NO_COUNTING) && defined(__GLIBC__)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t n) noexcept {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) noexcept {
  count();
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  count();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  count();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  count();
  *out = __libc_memalign(alignment, n);
  return *out ? 0 : 12;  // ENOMEM
}
}
#define AIDRIVE_AI_COUNTING 1
#endif

using namespace aidrive;
using namespace aidrive::test;

namespace {

struct [[maybe_unused]] Counting {
  Counting() {
    allocations = 0;
    counting = true;
  }
  ~Counting() { counting = false; }
  long count() const { return allocations.load(); }
};

// The thesis' two layers (top n_x=3, n_y=1, n_v=2; bottom n_x=2, n_y=2, n_a=2).
[[maybe_unused]] Params top_params(int order, bool discrete) {
  Params p = make_params("layer", {{"n_x", num(3)},
                                   {"order", num(order)},
                                   {"tau", num(0.5)},
                                   {"G_y", mat(Eigen::RowVector3d(0, 0, 1))},
                                   {"G_v_kinematics", str("body_to_wheels")},
                                   {"r", num(0.098)},
                                   {"b", num(0.5621)},
                                   {"c", num(0.05)},
                                   {"kappa_v", num(4)},
                                   {"dy_dv", mat(Eigen::RowVector2d(-1, 1))}});
  if (discrete) p.set("rate", num(500));
  return p;
}
// The same top layer with a nonlinear model (f, g_y, g_v as expressions).
[[maybe_unused]] Params nonlinear_top_params(int order) {
  return make_params(
      "layer", {{"n_x", num(3)},
                {"order", num(order)},
                {"f", Value::strings({"(eta[0] - mu[0]) / 0.5", "-mu[1] * cos(mu[2])",
                                      "(eta[2] - mu[2]) / 0.5 + 0.1 * sin(mu[0])"})},
                {"g_y", Value::strings({"mu[2]"})},
                {"g_v", Value::strings({"(mu[0] - 0.28 * mu[2]) / 0.098",
                                        "(mu[0] + 0.28 * mu[2]) / 0.098"})},
                {"c", num(0.05)},
                {"kappa_v", num(4)},
                {"dy_dv", mat(Eigen::RowVector2d(-1, 1))}});
}
[[maybe_unused]] Params bottom_params(int order, bool discrete) {
  Params p =
      make_params("layer", {{"n_x", num(2)},
                            {"order", num(order)},
                            {"tau", num(0.1)},
                            {"n_y", num(2)},
                            {"n_a", num(2)},
                            {"kappa_a", num(0.1)},
                            {"a_min", num(-1)},
                            {"a_max", num(1)},
                            {"sigma_y", vec(Eigen::VectorXd::LinSpaced(order + 1, 1, 1e3))}});
  if (discrete) p.set("rate", num(500));
  return p;
}

}  // namespace

TEST_CASE("a hierarchical layer step allocates nothing on the heap", "[ai][allocation]") {
#ifndef AIDRIVE_AI_COUNTING
  counting_unavailable("hierarchical layer step");
#else
  {
    Counting probe;  // the counter itself works
    auto* v = new Eigen::VectorXd(100);
    delete v;
    REQUIRE(probe.count() >= 2);
  }
  std::mt19937 rng(41);
  for (int order : {0, 3, 6}) {
    for (int variant = 0; variant < 3; ++variant) {
      const bool discrete = variant == 1, nonlinear = variant == 2;
      Driver top(std::make_unique<Layer>(nonlinear ? nonlinear_top_params(order)
                                                   : top_params(order, discrete)));
      Driver bottom(std::make_unique<Layer>(bottom_params(order, discrete)));
      Driver gen(std::make_unique<Generalizer>(make_params(
                     "generalizer",
                     {{"order", num(order)}, {"rate", num(20)}, {"method", str("window")}})),
                 {2});
      // Orders 3 and 6 run the compile-time-sized kernels (blocks/ai/layer_kernel.hpp),
      // other orders and the nonlinear model the general path: both are counted.
      const bool kernels = order == 3 || order == 6;
      CHECK(dynamic_cast<Layer&>(top.block()).kernel().compile_time_sized() ==
            (kernels && !nonlinear));
      CHECK(dynamic_cast<Layer&>(bottom.block()).kernel().compile_time_sized() == kernels);
      top.in("prior") = random_vector(rng, 3);
      top.in("y") = random_vector(rng, order + 1);
      bottom.in("y") = random_vector(rng, 2 * (order + 1));
      gen.in("in") = random_vector(rng, 2);
      long n = 0;
      {
        Counting counter;
        for (int k = 0; k < 200; ++k) {
          top.output();
          bottom.in("prior") = top.out("down");  // same size: a copy, no allocation
          bottom.output();
          top.in("below") = bottom.out("up");
          if (discrete) {
            top.update();
            bottom.update();
          } else {
            top.derivatives();
            bottom.derivatives();
          }
          gen.output();
          gen.update();
        }
        n = counter.count();
      }
      INFO("order " << order << (discrete ? " discrete" : " continuous")
                    << (nonlinear ? ", nonlinear model" : ""));
      CHECK(n == 0);
    }
  }
#endif
}

TEST_CASE("the small active inference blocks allocate nothing when called", "[ai][allocation]") {
#ifndef AIDRIVE_AI_COUNTING
  counting_unavailable("small active inference blocks");
#else
  std::mt19937 rng(42);
  const int order = 4;
  Driver ex(std::make_unique<EpsX>(make_params("eps_x", {{"n_x", num(3)}, {"order", num(order)}})));
  Driver gx(
      std::make_unique<DfDmuX>(make_params("df_dmu_x", {{"n_x", num(3)},
                                                        {"order", num(order)},
                                                        {"G_y", mat(random_matrix(rng, 2, 3))},
                                                        {"G_v", mat(random_matrix(rng, 2, 3))}})));
  Driver gv(
      std::make_unique<DfDmuV>(make_params("df_dmu_v", {{"order", num(order)},
                                                        {"n_v", num(2)},
                                                        {"dy_dv", mat(random_matrix(rng, 2, 2))},
                                                        {"n_y", num(2)}})));
  Driver F(std::make_unique<FreeEnergy>(make_params(
      "free_energy", {{"n_x", num(3)}, {"order", num(order)}, {"n_y", num(2)}, {"n_v", num(2)}})));
  Driver km(std::make_unique<KinematicMap>(make_params(
      "kinematic_map", {{"direction", str("wheels_to_body")}, {"r", num(0.1)}, {"b", num(0.5)}})));
  Counting counter;
  for (int k = 0; k < 100; ++k) {
    ex.output();
    gx.output();
    gv.output();
    F.output();
    km.output();
  }
  CHECK(counter.count() == 0);
#endif
}
