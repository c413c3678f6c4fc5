#!/usr/bin/env bash
# Flies every shipped scenario (and the bench and test scenarios) with one quadsim binary and
# keeps log.csv, events.csv and summary.json without its wall-clock fields, so two builds can
# be compared byte for byte: a refactor must leave every output as it was.
#
#   tools/golden_runs.sh BUILD_DIR OUT_DIR [SEED...]     then   diff -r OUT_A OUT_B
#
# Each scenario flies with its own seed and with every SEED given. Snapshots are drawn as in
# a normal run (their PNG files are not compared).
set -uo pipefail
build=$1 out=$2
shift 2
seeds=("" "$@")
src="$(cd "$(dirname "$0")/.." && pwd)"
bin="$build/app/quadsim"
[ -x "$bin" ] || bin="$build/scenarios/quadsim"  # before the move to app/
mkdir -p "$out"
mapfile -t files < <(cd "$src" && find scenarios tests bench -name '*.yaml' ! -path '*/campaigns/*' \
  ! -path 'tests/hil/*' | sort)
for f in "${files[@]}"; do
  grep -q '^timeline:\|^duration_s:' "$src/$f" || continue
  for seed in "${seeds[@]}"; do
    name="${f%.yaml}${seed:+.seed$seed}"
    dir="$out/${name//\//__}"
    rm -rf "$dir"
    "$bin" run "$src/$f" --quiet --out "$dir" ${seed:+--seed "$seed"} >/dev/null 2>"$dir.stderr"
    echo "$?" >"$dir.exit"
    [ -f "$dir/summary.json" ] && /usr/bin/python3 - "$dir/summary.json" <<'PY'
import json, sys
p = sys.argv[1]
s = json.load(open(p))
for k in ("wall_time_s", "real_time_factor", "scenario_file", "vehicle_file"):
    s.pop(k, None)
json.dump(s, open(p, "w"), indent=1, sort_keys=True)
PY
    find "$dir" -name '*.png' -delete 2>/dev/null
  done
done
echo "$(ls "$out" | grep -c '\.exit$') runs in $out"
