#!/usr/bin/env bash
# Step-size bias where whole runs decorrelate (γ̂ ~ 1): every setting restarts from the same steady
# configurations and runs a short window, short enough that a setting and the reference stay correlated, so
# their paired difference resolves a bias that seed-to-seed scatter hides. Each start is one accuracy sweep
# (tools/accuracy_sweep.sh) in OUT/<start>/; tools/accuracy_ensemble.py OUT/* averages the differences.
#   tools/accuracy_windows.sh SCENE OUT RATE WINDOW FROM START... [-- --set key=value ...]
# START is RESULTS.h5@STRAIN (a snapshot of an earlier run); the window is WINDOW strain units, averaged
# from FROM on. SETTINGS as for accuracy_sweep.sh.
set -uo pipefail
scene=$1 out=$2 rate=$3 window=$4 from=$5
shift 5
starts=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do starts+=("$1"); shift; done
[ $# -gt 0 ] && shift
here=$(dirname "$0")
mkdir -p "$out"
for start in "${starts[@]}"; do
  results=${start%@*} strain=${start##*@}
  name=$(basename "$(dirname "$(dirname "$results")")")_$(basename "$(dirname "$results")")_at$strain
  mkdir -p "$out/$name"
  [ -f "$out/$name/start.txt" ] || /usr/bin/python3 "$here/snapshot_to_configuration.py" "$results" "$strain" "$out/$name/start.txt"
  "$here/accuracy_sweep.sh" "$scene" "$out/$name" "$rate" --set particles.configuration="$(realpath "$out/$name/start.txt")" \
    --set flow.strain="$window" --set flow.steady_from="$from" "$@" > "$out/$name/table.md"
done
/usr/bin/python3 "$here/accuracy_ensemble.py" "$out"/*/
