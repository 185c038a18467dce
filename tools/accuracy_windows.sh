#!/usr/bin/env bash
# Step-size bias where whole runs decorrelate (γ̂ ~ 1): every setting branches from the same steady state (a
# parent run's checkpoint: positions, velocities and contact springs) and runs a short window, short enough
# that a setting and the reference stay correlated, so that their paired difference resolves a bias that
# seed-to-seed scatter hides. Each parent gives one accuracy sweep, run as a scan in OUT/<parent>/;
# tools/accuracy_ensemble.py OUT/*/ then averages the differences over parents.
#   tools/accuracy_windows.sh SCAN OUT RATE WINDOW FROM PARENT_DIR... [-- key=value ...]
# SCAN is the sweep: a scan file whose cases, [grid] and [zip] give the settings, its first point the reference
# (cases/scans/accuracy_phi057.toml, or one of your own). PARENT_DIR is a finished run (its scene.toml
# and checkpoint.bin); the window is WINDOW strain units at rate RATE, averaged from FROM on. key=value pairs
# after -- are set for every window, after the sweep's [set].
# Each window is the parent's scene (--base) with the sweep's [set] and settings on top: a key the sweep sets
# takes the sweep's value, one it does not set keeps the parent's. The sweep's output and the length of its runs
# (flow.strain, flow.steady_from) are replaced; a key given after -- must not be one the sweep varies.
set -uo pipefail
scan=$1 out=$2 rate=$3 window=$4 from=$5
shift 5
parents=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do parents+=("$1"); shift; done
[ $# -gt 0 ] && shift
extra=()
for item in "$@"; do extra+=(--set "$item"); done
here=$(dirname "$0")
bin=${STRIBECK:-build/stribeck}
mkdir -p "$out"
for parent in "${parents[@]}"; do
  name=$(basename "$(dirname "$parent")")_$(basename "$parent")
  mkdir -p "$out/$name"
  # A failed point is in the table with its status; the other windows still run. Bad input (exit code 2) stops.
  "$bin" scan "$scan" --base "$parent/scene.toml" --output "$out/$name" \
    --set particles.checkpoint="$parent/checkpoint.bin" --set flow.shear_rate="$rate" \
    --set flow.strain="$window" --set flow.steady_from="$from" "${extra[@]}" > "$out/$name.log" 2>&1
  status=$?
  [ "$status" -eq 2 ] && { echo "$name: the scan refused its input:" >&2; tail -n 5 "$out/$name.log" >&2; exit 2; }
  [ "$status" -ne 0 ] && echo "$name: exit $status (see $out/$name.log)"
  /usr/bin/python3 "$here/accuracy_table.py" "$out/$name" > "$out/$name/table.md"
done
/usr/bin/python3 "$here/accuracy_ensemble.py" "$out"/*/
