#!/usr/bin/env bash
# Instructions per step of bench_engine's cases under callgrind: the engine
# (Simulator::run) and the hand-written loop, per size n. Reproducible on a
# loaded machine, where the benchmark's times are not (docs/PERFORMANCE.md).
#   scripts/engine_instructions.sh [bench_engine binary] [steps (default 20000)]
set -euo pipefail
bin=${1:-build/tests/bench/bench_engine}
steps=${2:-20000}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
count() {  # callgrind file, function: its inclusive instruction count
  callgrind_annotate --inclusive=yes "$1" 2>/dev/null |
    awk -v f="$2" 'index($0, f) && !done { gsub(",", "", $1); print $1; done = 1 }'
}
printf '| case | n | engine [instr/step] | hand loop [instr/step] | ratio |\n|---|---:|---:|---:|---:|\n'
for c in discrete continuous; do
  sizes="1 3 12 48"
  [[ $c == continuous ]] && sizes="2 6 12 48"
  hand=run_discrete_by_hand
  [[ $c == continuous ]] && hand=run_continuous_by_hand
  for n in $sizes; do
    f=$out/$c.$n
    valgrind --tool=callgrind --callgrind-out-file="$f" "$bin" 1 "$steps" "$c" "$n" >/dev/null 2>&1
    e=$(count "$f" 'simulator.cpp:aidrive::Simulator::run()')
    h=$(count "$f" "$hand")
    awk -v c="$c" -v n="$n" -v e="$e" -v h="$h" -v s="$steps" \
      'BEGIN { printf "| %s | %d | %.0f | %.0f | %.2f |\n", c, n, e / s, h / s, e / h }'
  done
done
