#!/usr/bin/env bash
# Step-size bias where whole runs decorrelate (γ̂ ~ 1): every setting branches from the same steady state (a
# parent run's checkpoint: positions, velocities and contact springs) and runs a short window, short enough
# that a setting and the reference stay correlated, so that their paired difference resolves a bias that
# seed-to-seed scatter hides. Each parent gives one accuracy sweep, run as a scan in OUT/<parent>/;
# tools/accuracy_ensemble.py OUT/*/ then averages the differences over parents.
#   tools/accuracy_windows.sh SCAN OUT RATE WINDOW FROM PARENT_DIR... [-- key=value ...]
# SCAN is the sweep: a scan file whose [grid] and [zip] give the settings, its first point the reference
# (cases/scans/accuracy_phi057_rate1.toml, or one of your own). PARENT_DIR is a finished run (its scene.toml
# and checkpoint.bin); the window is WINDOW strain units at rate RATE, averaged from FROM on. key=value pairs
# after -- are added to the sweep's [set] for every window.
# The zip lists give every key at every point, so a parent's own value of a key the sweep varies is replaced;
# the keys it does not vary keep the parent's values. The sweep's base, output and the length of its runs
# (flow.strain, flow.steady_from) are replaced.
set -uo pipefail
scan=$1 out=$2 rate=$3 window=$4 from=$5
shift 5
parents=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do parents+=("$1"); shift; done
[ $# -gt 0 ] && shift
here=$(dirname "$0")
bin=${STRIBECK:-build/stribeck}
mkdir -p "$out"
for parent in "${parents[@]}"; do
  name=$(basename "$(dirname "$parent")")_$(basename "$parent")
  mkdir -p "$out/$name"
  # `stribeck scan` takes no overrides, so each parent gets a scan file of its own, written next to its points.
  /usr/bin/python3 - "$scan" "$(realpath "$parent")" "$(realpath "$out/$name")" "$rate" "$window" "$from" "$@" \
    > "$out/$name/windows.toml" <<'EOF' || exit 2
import json
import sys
import tomllib

scan_file, parent, output, rate, window, start, *extra = sys.argv[1:]
with open(scan_file, "rb") as f:
    scan = tomllib.load(f)


def toml(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # a JSON string is a TOML basic string
    return "[" + ", ".join(toml(x) for x in v) + "]"


def value(text):
    """As --set reads a value: TOML first, else a bare word as a string."""
    try:
        return tomllib.loads("v = " + text)["v"]
    except tomllib.TOMLDecodeError:
        return text


def flat(table, prefix=""):
    """Dotted keys (flow.strain = 1) and quoted ones ("flow.strain" = 1) alike, as section.key."""
    for k, v in table.items():
        if isinstance(v, dict):
            yield from flat(v, prefix + k + ".")
        else:
            yield prefix + k, v


fixed = dict(flat(scan.get("set", {})))
fixed.update({"particles.checkpoint": parent + "/checkpoint.bin", "flow.shear_rate": value(rate),
              "flow.strain": value(window), "flow.steady_from": value(start)})
for item in extra:
    key, _, text = item.partition("=")
    fixed[key] = value(text)
print(f"# Windows of {scan_file} from {parent}, written by tools/accuracy_windows.sh.")
print(f"base = {toml(parent + '/scene.toml')}")
print(f"output = {toml(output)}")
print(f"jobs = {scan.get('jobs', 1)}")
print("\n[set]")
for k, v in fixed.items():
    print(f"{toml(k)} = {toml(v)}")
for table in ("grid", "zip"):
    if table in scan:
        print(f"\n[{table}]")
        for k, v in flat(scan[table]):
            print(f"{toml(k)} = {toml(v)}")
EOF
  # A failed point is in the table with its status; the other windows still run.
  "$bin" scan "$out/$name/windows.toml" > "$out/$name.log" 2>&1 || echo "$name: exit $? (see $out/$name.log)"
  /usr/bin/python3 "$here/accuracy_table.py" "$out/$name" > "$out/$name/table.md"
done
/usr/bin/python3 "$here/accuracy_ensemble.py" "$out"/*/
