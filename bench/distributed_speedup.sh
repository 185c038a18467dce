#!/bin/sh
# Strong scaling on this machine's ranks (docs/performance.md §10): one scene run serially, on K ranks with the
# assembly replicated, and on K ranks with it distributed; prints seconds per step by phase and the speed-ups.
# Each rank needs a core of its own and nothing else may run meanwhile: a shared core halves a rank's speed.
#   bench/distributed_speedup.sh [STRIBECK] [K] [OUT]   (defaults: build/stribeck, 2, bench-distributed)
# The scene: N = 100 068 (the paper's φ = 0.57 log-decay scene in a box of 102.5), γ̂ = 10, CG + pbjacobi,
# 0.02 strain (about 57 steps) from a fresh state.
set -eu
stribeck=${1:-build/stribeck} ranks=${2:-2} out=${3:-bench-distributed}
dir=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
scene="$dir/cases/paper/phi057_log_decay.toml --no-progress --set particles.box=102.5 --set flow.shear_rate=10
  --set flow.strain=0.02 --set flow.steady_from=0 --set output.sample_every=0.002 --set solver.backend=petsc
  --set solver.pc=pbjacobi"
mpi="mpirun --bind-to core -n $ranks"
[ "$(id -u)" = 0 ] && mpi="mpirun --allow-run-as-root --bind-to core -n $ranks"
for mode in serial replicated distributed; do
  rm -rf "$out/$mode"
  echo "running $mode ..." >&2
  case $mode in
    serial) taskset -c 0 "$stribeck" run $scene --set output.directory="$out/$mode" >"$out/$mode.log" 2>&1 ;;
    replicated) $mpi "$stribeck" run $scene --set solver.assembly=replicated --set output.directory="$out/$mode" \
                  >"$out/$mode.log" 2>&1 ;;
    distributed) $mpi "$stribeck" run $scene --set output.directory="$out/$mode" >"$out/$mode.log" 2>&1 ;;
  esac
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
rows = {m: json.load(open(f"{out}/{m}/summary.json")) for m in ("serial", "replicated", "distributed")}
phases = ["neighbour_search", "assembly", "analysis", "factorization", "solve", "stress_and_motion"]
per_step = {m: {p: d["seconds"][p] / d["steps"] for p in phases} for m, d in rows.items()}
print("| phase (s per step) | " + " | ".join(rows) + " | speed-up replicated | speed-up distributed |")
print("|---|---|---|---|---|---|")
for p in phases + ["step"]:
    v = {m: (sum(per_step[m].values()) if p == "step" else per_step[m][p]) for m in rows}
    s = lambda m: v["serial"] / v[m] if v[m] > 0 else float("nan")
    print(f"| {p} | " + " | ".join(f"{v[m]:.3f}" for m in rows) + f" | {s('replicated'):.2f} | {s('distributed'):.2f} |")
w = {m: d["seconds"]["wall"] for m, d in rows.items()}
print(f"| whole run (wall s) | " + " | ".join(f"{w[m]:.1f}" for m in rows) +
      f" | {w['serial'] / w['replicated']:.2f} | {w['serial'] / w['distributed']:.2f} |")
eta = {m: d["averages"]["eta_r/total"]["mean"] for m, d in rows.items()}
print("steps:", {m: d["steps"] for m, d in rows.items()}, " assembly:", {m: d["assembly"] for m, d in rows.items()})
print("eta_r:", {m: repr(e) for m, e in eta.items()},
      " relative to serial:", {m: f"{abs(e / eta['serial'] - 1):.1e}" for m, e in eta.items()})
PY
