#!/bin/sh
# ctest autopilot/mavlink_node_crosscheck: installs node-mavlink from tests/autopilot/node
# (package.json, package-lock.json) into the build tree, then runs the cross-check.
# Exit 77 (skipped, said loudly) when node or npm is missing or the install fails.
#   node_crosscheck.sh CROSSCHECK_BINARY NODE_SOURCE_DIR WORK_DIR
set -u
bin=$1 src=$2 work=$3
skip() { echo "SKIPPED: $*: the MAVLink cross-check against node-mavlink did not run"; exit 77; }
command -v node >/dev/null 2>&1 || skip "node not found"
command -v npm >/dev/null 2>&1 || skip "npm not found"
mkdir -p "$work" || exit 1
if [ ! -d "$work/node_modules/node-mavlink" ] || ! cmp -s "$src/package-lock.json" "$work/package-lock.json"; then
  cp "$src/package.json" "$src/package-lock.json" "$work/" || exit 1
  (cd "$work" && npm ci --no-audit --no-fund --loglevel=error) || skip "npm ci failed in $work"
fi
cd "$work" && NODE_PATH="$work/node_modules" exec "$bin" "$src/crosscheck.js"
