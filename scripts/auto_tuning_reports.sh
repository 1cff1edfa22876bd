#!/usr/bin/env bash
# Regenerates the two automatic-tuning reports (docs/tuning-auto.md): the hierarchical
# controller's (docs/results/auto_tuning.md) and the non-hierarchical one's
# (docs/results/auto_tuning_nonhierarchical.md), each tuned from the hand tuning and
# validated on its scenarios and on its thesis experiments
# (diagrams/experiments/thesis_experiments.yaml), with the figures in docs/figures
# and each tune's overlay (OUT/tuned.yaml) copied to docs/results/<tune>.tuned.yaml.
# About 10 minutes on a loaded 2-core machine. Extra arguments go to both tunes
# (e.g. --resume to rebuild the reports from the journals in runs/tune/ in seconds,
# or --budget-scale 0.5).
#
#   bash scripts/auto_tuning_reports.sh [-jN] [aidrive tune options]
#   AIDRIVE=path/to/aidrive bash scripts/auto_tuning_reports.sh
set -euo pipefail
cd "$(dirname "$0")/.."
aidrive=${AIDRIVE:-build/engine/cli/aidrive}
[ -x "$aidrive" ] || { echo "auto_tuning_reports.sh: no aidrive at $aidrive (build it, or set AIDRIVE)" >&2; exit 1; }
for file in diagrams/tuning/hierarchical_tune.yaml diagrams/tuning/nonhierarchical_tune.yaml; do
  started=$SECONDS
  echo "== aidrive tune $file $*"
  "$aidrive" tune "$file" "$@"
  name=$(sed -n 's/^tune: *//p' "$file")
  out=$(sed -n 's/^out: *//p' "$file")
  cp "${out:-runs/tune/$name}/tuned.yaml" "docs/results/$name.tuned.yaml"
  echo "== $file: $((SECONDS - started)) s wall"
done
