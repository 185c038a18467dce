#!/usr/bin/env bash
# The long-step targets of docs/step-targets.md for one regime: STARTS parent states per rate (generated
# configurations of different seeds, each sheared PARENT strain units at the scans' long step so that it is near
# the steady state of its rate), then from each the sweep cases/scans/step_targets.toml on paired windows of
# WINDOW strain (tools/accuracy_windows.sh). tools/step_targets.py tables the result.
#   tools/step_targets.sh OUT SCENE "VALUE ..." [-- key=value ...]
# Each VALUE is a shear rate γ̂, or with CONTROL=stress a stress σ_xy/σ0 (flow.stress; a stress-controlled scene).
# Environment: CONTROL (rate), SWEEP (cases/scans/step_targets.toml; step_targets_stress.toml under stress
# control), STARTS (4), PARENT (0.5), WINDOW (0.1), PARENT_STEP (the parents' step settings, default
# "time.max_displacement=0.01 time.newton_iterations=2"), STRIBECK (build/stribeck). key=value pairs after -- set
# the regime on the parents (the windows inherit them through the parent's scene). Finished parents and windows
# are kept: a rerun continues where the last stopped.
set -uo pipefail
out=$1 scene=$2 rates=$3
shift 3
[ $# -gt 0 ] && [ "$1" = "--" ] && shift
regime=()
for item in "$@"; do regime+=(--set "$item"); done
starts=${STARTS:-4} parent_strain=${PARENT:-0.5} window=${WINDOW:-0.1}
parent_step=()
for item in ${PARENT_STEP:-time.max_displacement=0.01 time.newton_iterations=2}; do parent_step+=(--set "$item"); done
here=$(dirname "$0")
bin=${STRIBECK:-build/stribeck}
export STRIBECK=$bin
mkdir -p "$out/parents"
control=${CONTROL:-rate}
case $control in
  rate) key=flow.shear_rate sweep=${SWEEP:-$here/../cases/scans/step_targets.toml} ;;
  stress) key=flow.stress sweep=${SWEEP:-$here/../cases/scans/step_targets_stress.toml} ;;
  *) echo "CONTROL=$control: rate or stress" >&2; exit 2 ;;
esac
for rate in $rates; do
  parents=()
  for seed in $(seq 1 "$starts"); do
    parent="$out/parents/rate${rate}/seed$seed"
    parents+=("$parent")
    [ -f "$parent/checkpoint.bin" ] && [ -f "$parent/summary.json" ] && continue
    echo "$(date +%T) parent rate $rate seed $seed"
    if ! "$bin" run "$scene" --no-progress "${regime[@]}" --set particles.seed="$seed" --set $key="$rate" \
      --set flow.strain="$parent_strain" --set flow.steady_from=0 "${parent_step[@]}" \
      --set output.directory="$parent" > "$out/parents/rate${rate}_seed$seed.log" 2>&1; then
      echo "parent rate $rate seed $seed failed: see $out/parents/rate${rate}_seed$seed.log" >&2
      exit 1
    fi
  done
  echo "$(date +%T) windows rate $rate"
  # accuracy_windows.sh sets the window's shear rate; under stress control that is only the first guess of the
  # rate, and the stress is the parent's.
  window_rate=$rate
  if [ "$control" = stress ]; then
    window_rate=$(/usr/bin/python3 -c "import json, sys; print(json.load(open(sys.argv[1]))['averages']['shear_rate']['mean'])" \
      "${parents[0]}/summary.json")
  fi
  "$here/accuracy_windows.sh" "$sweep" "$out/rate$rate" "$window_rate" "$window" 0 \
    "${parents[@]}" > "$out/rate$rate.md" 2>&1
done
echo "$(date +%T) done: tools/step_targets.py $out"
