#!/usr/bin/env bash
# The whole test suite (builds first if needed). Tests that need a ROS master
# start their own roscore on a free loopback port and stop it by its pid.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${AIDRIVE_JOBS:-$(nproc)}
[ -d build ] || cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs" "$@"
