#!/bin/sh
# The PETSc backend on two MPI ranks gives the η_r of one rank, to solver tolerance.
# usage: mpi_matches_serial.sh MPIEXEC STRIBECK SCENE WORKDIR
set -eu
mpiexec=$1 stribeck=$2 scene=$3 work=$4
rm -rf "$work"
mkdir -p "$work"

"$stribeck" run "$scene" --no-progress --set output.directory="$work/serial" >"$work/serial.log" 2>&1 ||
  { cat "$work/serial.log"; echo "FAIL: the serial run failed"; exit 1; }
# One output directory per rank, so that a rank that wrongly writes cannot hide behind rank 0's files.
"$mpiexec" --allow-run-as-root --oversubscribe -n 2 \
  sh -c 'exec "$0" run "$1" --no-progress --set output.directory="$2/mpi-rank$OMPI_COMM_WORLD_RANK"' \
  "$stribeck" "$scene" "$work" >"$work/mpi.log" 2>&1 ||
  { cat "$work/mpi.log"; echo "FAIL: the 2-rank run failed"; exit 1; }

. "$(dirname "$0")/json_field.sh"
serial=$(field "$work/serial/summary.json" averages eta_r/total mean)
mpi=$(field "$work/mpi-rank0/summary.json" averages eta_r/total mean)
solver=$(field "$work/mpi-rank0/summary.json" solver)

case $solver in
  *ranks=2*) ;;
  *) echo "FAIL: the mpirun run did not solve on 2 ranks (solver: $solver)"; exit 1 ;;
esac
awk -v a="$serial" -v b="$mpi" 'BEGIN {
  number = "^[-+]?[0-9]*[.]?[0-9]+([eE][-+]?[0-9]+)?$"
  if (a !~ number || b !~ number) { printf "FAIL: eta_r mean serial \"%s\", 2 ranks \"%s\": not numbers\n", a, b; exit 1 }
  d = a - b; if (d < 0) d = -d; s = a < 0 ? -a : a
  r = s > 0 ? d / s : d
  if (!(d <= 1e-6 * s)) { printf "FAIL: eta_r mean serial %s vs 2 ranks %s: relative difference %g > 1e-6\n", a, b, r; exit 1 }
  printf "ok: eta_r mean serial %s, 2 ranks %s, relative difference %g\n", a, b, r
}'
