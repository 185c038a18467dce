#!/usr/bin/env bash
# Step-size bias where whole runs decorrelate (γ̂ ~ 1): every setting branches from the same steady state (a
# parent run's checkpoint: positions, velocities and contact springs) and runs a short window, short enough
# that a setting and the reference stay correlated, so that their paired difference resolves a bias that
# seed-to-seed scatter hides. Each parent gives one accuracy sweep (tools/accuracy_sweep.sh) in
# OUT/<parent>/; tools/accuracy_ensemble.py OUT/*/ then averages the differences over parents.
#   tools/accuracy_windows.sh OUT RATE WINDOW FROM PARENT_DIR... [-- --set key=value ...]
# PARENT_DIR is a finished run (its scene.toml and checkpoint.bin); the window is WINDOW strain units
# averaged from FROM on. SETTINGS as for accuracy_sweep.sh.
set -uo pipefail
out=$1 rate=$2 window=$3 from=$4
shift 4
parents=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do parents+=("$1"); shift; done
[ $# -gt 0 ] && shift
here=$(dirname "$0")
mkdir -p "$out"
for parent in "${parents[@]}"; do
  name=$(basename "$(dirname "$parent")")_$(basename "$parent")
  mkdir -p "$out/$name"
  "$here/accuracy_sweep.sh" "$parent/scene.toml" "$out/$name" "$rate" \
    --set particles.checkpoint="$(realpath "$parent/checkpoint.bin")" \
    --set flow.strain="$window" --set flow.steady_from="$from" "$@" > "$out/$name/table.md"
done
/usr/bin/python3 "$here/accuracy_ensemble.py" "$out"/*/
