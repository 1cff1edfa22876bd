#!/usr/bin/env bash
# Regenerates every thesis figure and table: the bottom-layer tuning sweeps (fig. 6.1-6.5),
# the non-hierarchical tuning, the causal-state study (fig. 6.6-6.9, Euler and CVODE), the
# 8 experiments (tables 3.1 / 7.1, fig. 7.1-7.8) and the ground finding with the friction
# terms. Writes docs/figures/*.png, docs/results/*.md|csv and docs/RESULTS.md; logs go to
# runs/<study>/<run>/log.csv. The automatic tunings' reports and the stability report have
# their own scripts (scripts/auto_tuning_reports.sh, scripts/stability_report.sh); their
# figures in docs/figures are left alone.
#
#   bash examples/reproduce_thesis.sh            # builds build/ first if needed
#   AIDRIVE_JOBS=1 bash examples/reproduce_thesis.sh   # one simulation at a time
#   AIDRIVE_BUILD=build-mine bash examples/reproduce_thesis.sh
set -euo pipefail
cd "$(dirname "$0")/.."
build=${AIDRIVE_BUILD:-build}
jobs=${AIDRIVE_JOBS:-$(nproc)}
aidrive=$build/engine/cli/aidrive

if [ ! -x "$aidrive" ]; then
  echo "== building $aidrive"
  [ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo
  cmake --build "$build" -j"$jobs" --target aidrive
fi

studies=(
  diagrams/tuning/bottom_layer_study.yaml
  diagrams/tuning/nonhierarchical_study.yaml
  diagrams/tuning/causal_study.yaml
  diagrams/experiments/thesis_experiments.yaml
  diagrams/experiments/ground_friction.yaml
)
mkdir -p docs/figures docs/results
start=$SECONDS
for i in "${!studies[@]}"; do
  echo "== [$((i + 1))/${#studies[@]}] aidrive study ${studies[$i]} (-j$jobs, $((SECONDS - start)) s so far)"
  "$aidrive" study "${studies[$i]}" -j"$jobs"
done
# A figure no document links to is left over from an older run (e.g. a renamed study run).
stale=()
for f in docs/figures/*.png; do
  grep -rqF "figures/$(basename "$f")" README.md docs || stale+=("$f")
done
[ ${#stale[@]} -eq 0 ] || echo "== figures no document links to (stale? delete them by hand): ${stale[*]}"
echo "== done in $((SECONDS - start)) s: docs/RESULTS.md, docs/results/, docs/figures/ ($(ls docs/figures | wc -l) figures, $(du -sh docs/figures | cut -f1))"
