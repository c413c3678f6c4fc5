#!/usr/bin/env bash
# A second ground station watches a quadsim-driven PX4 flight (label autopilot): node-mavlink
# (tests/autopilot/node, installed into the build tree as the cross-check does) listens on
# UDP 14550, PX4's normal GCS port, while quadsim flies scenarios/px4/takeoff_hover_land.yaml
# through PX4's offboard port. The watcher must see PX4's heartbeat, armed, and its position
# reports climb to the hover. Exit 77 (skipped, said loudly) without QUADSIM_PX4_DIR, node
# or the package.
#   px4_second_gcs.sh QUADSIM SCENARIO NODE_SOURCE_DIR WORK_DIR
set -euo pipefail
quadsim=$1 scenario=$2 src=$3 work=$4
skip() { echo "SKIPPED: $*: the second ground station test did not run" >&2; exit 77; }
[ -n "${QUADSIM_PX4_DIR:-}" ] || skip "QUADSIM_PX4_DIR not set (the folder of a PX4 SITL build)"
command -v node >/dev/null 2>&1 || skip "node not found"
command -v npm >/dev/null 2>&1 || skip "npm not found"
mkdir -p "$work"
if [ ! -d "$work/node_modules/node-mavlink" ] || ! cmp -s "$src/package-lock.json" "$work/package-lock.json"; then
  cp "$src/package.json" "$src/package-lock.json" "$work/"
  (cd "$work" && npm ci --no-audit --no-fund --loglevel=error) || skip "npm ci failed in $work"
fi
# Instance 8: PX4 is MAVLink system 9; its GCS link sends from UDP 18578 to 14550.
coproc WATCH { NODE_PATH="$work/node_modules" exec node "$src/gcs_watch.js" 9 2>"$work/gcs_watch.err"; }
watch_in=${WATCH[1]} watch_out=${WATCH[0]}
for _ in $(seq 100); do grep -q listening "$work/gcs_watch.err" 2>/dev/null && break; sleep 0.1; done
grep -q listening "$work/gcs_watch.err" || { cat "$work/gcs_watch.err" >&2; echo "FAIL: the watcher did not bind 14550" >&2; exit 1; }
status=0
"$quadsim" run "$scenario" --quiet --set controller.instance=8 --out "$work/flight" || status=$?
exec {watch_in}>&-
read -r -t 30 seen <&"$watch_out" || seen='{}'
echo "second ground station saw: $seen"
[ "$status" -eq 0 ] || { echo "FAIL: the flight itself failed (exit $status)" >&2; exit 1; }
python3 - "$seen" <<'PY'
import json, sys
s = json.loads(sys.argv[1] or "{}")
problems = []
if s.get("heartbeats", 0) < 10: problems.append("fewer than 10 heartbeats from PX4 (system 9)")
if not s.get("armed_seen"): problems.append("never saw PX4 armed")
if s.get("position_messages", 0) < 10: problems.append("fewer than 10 GLOBAL_POSITION_INT")
if s.get("max_relative_alt_m", -1) < 1.5: problems.append("PX4's reported altitude never passed 1.5 m")
for p in problems: print("FAIL: " + p, file=sys.stderr)
sys.exit(1 if problems else 0)
PY
