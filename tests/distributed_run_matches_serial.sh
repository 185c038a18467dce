#!/bin/sh
# Distributed assembly in whole runs (docs/model.md §7.3.2), on the frictional restart scene (60 particles,
# springs that stick and slide), 50 steps of a fixed dt:
# 1. 2 ranks against one: every final position and the mean η_r differ by no more than the same serial run
#    differs from itself at a ten times tighter solver tolerance (times 10, plus round-off). That is "within the
#    solver tolerance": the trajectory amplifies any change of the velocities, so the measure is what a change
#    of the tolerance does, not a fixed number. The mean η_r, a sum over steps whose changes partly cancel, can
#    come out of the tighter run by chance almost unchanged, so it is allowed 10⁻⁸ besides.
# 2. A 2-rank checkpoint taken after 30 steps, resumed (particles.checkpoint) on 1, 2 and 3 ranks for the other
#    20: each ends where the uninterrupted 2-rank run does, within the same measure. A checkpoint that missed
#    the springs another rank kept current would not.
# usage: distributed_run_matches_serial.sh MPIEXEC STRIBECK SCENE WORKDIR
set -eu
mpiexec=$1 stribeck=$2 scene=$3 work=$4
. "$(dirname "$0")/json_field.sh"
rm -rf "$work"
mkdir -p "$work"
common="--no-progress --set solver.backend=petsc --set solver.pc=pbjacobi --set time.dt=0.002"

run() {  # run RANKS NAME SETTINGS...: one run, its last frame converted to NAME.txt
  ranks=$1 name=$2
  shift 2
  if [ "$ranks" = 1 ]; then set -- "$stribeck" run "$scene" $common "$@" --set output.directory="$work/$name"
  else set -- "$mpiexec" --allow-run-as-root --oversubscribe -n "$ranks" "$stribeck" run "$scene" $common "$@" \
    --set output.directory="$work/$name"; fi
  "$@" >"$work/$name.log" 2>&1 || { cat "$work/$name.log"; echo "FAIL: run $name on $ranks ranks failed"; exit 1; }
  "$stribeck" convert "$work/$name/results.h5" "$work/$name.txt" >/dev/null
  if [ "$ranks" -gt 1 ]; then
    mode=$(field "$work/$name/summary.json" assembly)
    [ "$mode" = "distributed over $ranks ranks" ] || { echo "FAIL: run $name: assembly \"$mode\""; exit 1; }
  fi
}
apart() {  # apart A B: the largest difference of a coordinate between the last frames of runs A and B
  awk '!/^#/ { k = FNR; if (FILENAME == ARGV[1]) { for (c = 1; c <= 3; ++c) x[k, c] = $c; n = k }
               else for (c = 1; c <= 3; ++c) { d = $c - x[k, c]; if (d < 0) d = -d; if (d > m) m = d } }
       END { printf "%.3e\n", m + 0 }' "$work/$1.txt" "$work/$2.txt"
}
eta() { field "$work/$1/summary.json" averages eta_r/total mean; }
within() {  # within WHAT DIFFERENCE REFERENCE [FLOOR]: DIFFERENCE <= 10 REFERENCE + FLOOR (default 1e-12)
  awk -v what="$1" -v d="$2" -v r="$3" -v floor="${4:-1e-12}" 'BEGIN {
    ok = d + 0 <= 10 * r + floor
    printf "%s: %s: %s against %s at the tighter tolerance\n", ok ? "ok" : "FAIL", what, d, r
    exit ok ? 0 : 1 }'
}

steps="--set flow.strain=0.099"  # 50 steps of 0.002
run 1 serial $steps --set solver.rtol=1e-12
run 1 serial_tight $steps --set solver.rtol=1e-13
run 2 two_ranks $steps --set solver.rtol=1e-12
reference=$(apart serial serial_tight)
eta_d=$(awk -v a="$(eta serial)" -v b="$(eta two_ranks)" 'BEGIN { d = (a - b) / a; printf "%.3e", d < 0 ? -d : d }')
eta_r=$(awk -v a="$(eta serial)" -v b="$(eta serial_tight)" 'BEGIN { d = (a - b) / a; printf "%.3e", d < 0 ? -d : d }')
within "2 ranks against 1, positions after 50 steps" "$(apart serial two_ranks)" "$reference"
within "2 ranks against 1, relative mean eta_r" "$eta_d" "$eta_r" 1e-8

run 2 parent --set flow.strain=0.059 --set solver.rtol=1e-12  # 30 steps
branch="--set flow.strain=0.039 --set particles.checkpoint=\"$work/parent/checkpoint.bin\" --set solver.rtol=1e-12"
for ranks in 1 2 3; do
  eval run "$ranks" "resumed_on_$ranks" $branch
  within "a 2-rank checkpoint resumed on $ranks ranks, against the uninterrupted run" \
    "$(apart two_ranks "resumed_on_$ranks")" "$reference"
done
