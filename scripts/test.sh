#!/usr/bin/env bash
# The whole test suite (builds first if needed), in three stages:
#   1. build/       ctest of the normal build (tests that need a ROS master start
#                   their own roscore on a free loopback port and stop it by its pid;
#                   with slurm-wlm installed, the slurm: test starts its own one-node
#                   SLURM cluster on loopback and always stops it);
#   2. build-san/   the same suite under AddressSanitizer + UndefinedBehaviorSanitizer
#                   (clang; without ROS, the Python package, the thesis tests and the Catch
#                   tests tagged [no-asan], see tests/CMakeLists.txt), any report fails
#                   the test that triggered it;
#   3. build-san/   the diagram-loader fuzzer (libFuzzer, same tree) for 30 s on the
#                   committed corpus (docs/hardening.md).
# Arguments go to the first ctest only (e.g. -R 'engine:'). Environment:
#   AIDRIVE_JOBS=n            parallel jobs (default: nproc)
#   AIDRIVE_SANITIZERS=0      skip stage 2;  AIDRIVE_FUZZ_SECONDS=0 skips stage 3
#   AIDRIVE_REQUIRE_ALL=OFF   let build/ skip ROS and the allocation tests with a warning
#                             (default ON, as in CI: a missing dependency fails)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${AIDRIVE_JOBS:-$(nproc)}
fuzz_seconds=${AIDRIVE_FUZZ_SECONDS:-30}
stage() { echo "== test.sh: $1 ($(date -u +%H:%M:%S))"; }

stage "1/3 normal build and tests"
[ -d build ] || cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG"  # as scripts/setup.sh
cmake -S . -B build -DAIDRIVE_REQUIRE_ALL="${AIDRIVE_REQUIRE_ALL:-ON}" >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs" "$@"
# ctest splits a Catch test name at ';' into names that match nothing and pass,
# and a name starting with '-' reaches the test program as an option.
if bad=$(for t in build/tests/test_*; do if [ -x "$t" ]; then "$t" --list-test-names-only; fi; done | grep -E ";|^-"); then
  echo "test.sh: test names must not contain ';' nor start with '-' (ctest would split them or pass them as options):" >&2
  echo "$bad" >&2
  exit 1
fi

# Stages 2 and 3 share one clang tree, build-san/: every translation unit is compiled once
# with AddressSanitizer, UndefinedBehaviorSanitizer and libFuzzer's coverage
# instrumentation (fuzzer-no-link), the tests link it without libFuzzer and the fuzz
# target with it. clang compiles a sanitized translation unit in about 80 % of gcc's time
# (tests/engine/solvers.cpp: 18 s against 23 s of CPU), and the fuzz
# stage no longer compiles the libraries a third time (docs/hardening.md).
# -O1 -g1 without NDEBUG: assertions (Eigen's index and size checks among them) stay on.
# No precompiled headers: they change what the compilers warn about, and only build/
# (-O2, gcc) has been checked with them.
san_configure() {
  [ -f build-san/CMakeCache.txt ] ||
    cmake -S . -B build-san -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
      -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DAIDRIVE_SANITIZE=ON -DAIDRIVE_FUZZ=ON -DAIDRIVE_PCH=OFF \
      -DAIDRIVE_WITH_ROS=OFF -DAIDRIVE_WITH_ROS2=OFF -DAIDRIVE_WITH_PYTHON=OFF
}

if [ "${AIDRIVE_SANITIZERS:-1}" != 0 ]; then
  stage "2/3 tests under ASan + UBSan (build-san)"
  san_configure
  # The CLI, the test executables and the fuzz target (the benchmarks are not run here),
  # without test_thesis: its tests run the shipped thesis diagrams for seconds to check
  # the thesis' numbers; the same blocks, solvers and diagrams run here under the blocks',
  # layers', plant's, solvers' and stability tests; nor test_slurm, whose one ctest (the
  # cluster) runs in stage 1 only (see below). ROS, ROS 2 and the Python package are left
  # out: their libraries are not instrumented, and an instrumented extension would need
  # the sanitizer runtime preloaded into python3.
  mapfile -t targets < <(cmake --build build-san --target help |
    sed -n 's/^\.\.\. \(aidrive\|fuzz_diagram\|test_[a-z_]*\)$/\1/p' | grep -vxE "test_(thesis|slurm)")
  cmake --build build-san -j"$jobs" --target "${targets[@]}"
  # Leaks, heap errors and undefined behaviour all abort the test with a report.
  # The mutation check is left to stage 1: it reruns the same tests with faults put
  # in (each of which runs here anyway), and under ASan it took ~45 s of this stage.
  # So is the SLURM cluster test: what it adds to the unit tests is the scheduler, not
  # memory checks, and it would start a second cluster.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-san --output-on-failure -j"$jobs" -E '^(mutation|slurm|thesis):|^test_thesis_NOT_BUILT'
fi

if ((fuzz_seconds > 0)); then
  stage "3/3 fuzzing the diagram loader for ${fuzz_seconds} s (build-san)"
  san_configure
  cmake --build build-san -j"$jobs" --target fuzz_diagram  # built by stage 2 unless skipped
  # New inputs go to a scratch directory; the committed corpus is only read.
  # A crash, leak, timeout or out-of-memory leaves its reproducer in build-san/.
  scratch=$(mktemp -d)
  trap 'rm -rf "$scratch"' EXIT
  (cd build-san && ./tests/fuzz/fuzz_diagram -max_total_time="$fuzz_seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len=8192 -dict=../tests/fuzz/diagram.dict -print_final_stats=1 \
    "$scratch" ../tests/fuzz/corpus)
fi
stage "done"
