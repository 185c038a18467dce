# Sourced by the shell tests: field FILE KEY... prints one value of a JSON file (jq, or python3 without it).
field() {
  file=$1
  shift
  if command -v jq >/dev/null 2>&1; then jq -r 'getpath($ARGS.positional)' "$file" --args "$@"
  else python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
for k in sys.argv[2:]: d = d[k]
print(repr(d) if isinstance(d, float) else d)' "$file" "$@"; fi
}
