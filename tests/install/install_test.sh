#!/usr/bin/env bash
# ctest install/prefix: installs the build into a fresh prefix P, then
#   (a) flies the installed quadsim from an unrelated folder with QUADSIM_DATA_DIR unset, on a
#       vehicle and a model that exist only under P, taking a snapshot with the installed plugin;
#   (b) builds tests/install/consumer against P with find_package(quadsim) and runs it.
# usage: install_test.sh BUILD_DIR SOURCE_DIR CMAKE CXX_COMPILER
# Exits 1 naming the first check that failed; the prefix is then kept for a look.
set -euo pipefail

build=$1 src=$2 cmake=$3 cxx=$4
work=$(mktemp -d "${TMPDIR:-/tmp}/quadsim-install-test.XXXXXX")
P=$work/prefix

fail() {
  echo "install test: $*" >&2
  echo "install test: prefix and outputs kept in $work" >&2
  exit 1
}
expect_file() { [[ -f $1 ]] || fail "${2:-missing after install}: $1"; }

# --------------------------------------------------------------------------- install
"$cmake" --install "$build" --prefix "$P" > "$work/install.log" || fail "cmake --install failed (install.log)"
for f in bin/quadsim bin/quadsim-fc lib/quadsim/libquadsim_render.so \
         share/quadsim/vehicles/fg_quad.yaml share/quadsim/scenarios/takeoff_hover_land.yaml \
         share/quadsim/assets/fg_quad.ac share/quadsim/flightgear/quadsim/quadsim-iris-set.xml \
         share/quadsim/tools/plot.py include/quadsim/engine/core/errors.h \
         include/quadsim/engine/physics/world.h lib/cmake/quadsim/quadsimConfig.cmake \
         lib/cmake/quadsim/quadsimConfigVersion.cmake lib/cmake/quadsim/quadsimTargets.cmake; do
  expect_file "$P/$f"
done
"$P/bin/quadsim-fc" --help > /dev/null || fail "the installed quadsim-fc --help failed"
# The package must stand on its own: no path into the tree it was built from.
if grep -rlF -e "$src" -e "$build" "$P/lib/cmake/quadsim"; then
  fail "the installed CMake package names the source or build tree (files above)"
fi

# --------------------------------------------------------------------------- (a) the installed quadsim
# A vehicle and a model that exist only in the installed data: were the source tree used,
# "unknown vehicle" or "no model file" would fail the run.
data=$P/share/quadsim
cp "$data/assets/fg_quad.ac" "$data/assets/install_probe.ac"
sed -e 's/^name: .*/name: install_probe/' -e 's/file: fg_quad\.ac/file: install_probe.ac/' \
  "$data/vehicles/fg_quad.yaml" > "$data/vehicles/install_probe.yaml"
grep -q 'file: install_probe.ac' "$data/vehicles/install_probe.yaml" || fail "fg_quad.yaml has no model line to point at the probe model"

elsewhere=$work/elsewhere
mkdir -p "$elsewhere"
cd "$elsewhere"
quadsim() { env -u QUADSIM_DATA_DIR -u QUADSIM_RENDER_PLUGIN "$P/bin/quadsim" "$@"; }

help=$(quadsim run --help) || fail "quadsim run --help failed"
[[ $help == *"(now: $data)"* ]] || fail "quadsim run --help does not name $data as the data folder:
$help"
vehicles=$(quadsim list vehicles) || fail "quadsim list vehicles failed"
grep -q '^install_probe ' <<< "$vehicles" || fail "quadsim list vehicles does not list the installed probe:
$vehicles"
# The shipped campaign plan finds its base scenario among the installed scenarios.
plan_check=$(quadsim check "$data/scenarios/campaigns/motor_loss_sweep.yaml") ||
  fail "quadsim check of the installed motor_loss_sweep plan failed:
$plan_check"

# The demo, cut to 3 s without its expectations (their windows lie past the end), on the probe:
# it takes its takeoff snapshot, which needs the plugin; LD_DEBUG=files names the file opened.
if ! LD_DEBUG=files quadsim run "$data/scenarios/takeoff_hover_land.yaml" --quiet --out run \
       --set duration_s=3 --set 'expect=[]' --set vehicle=install_probe 2> "$work/run.err"; then
  grep -Ev '^ *[0-9]+:' "$work/run.err" >&2 || true  # without the LD_DEBUG lines
  fail "quadsim run of the installed demo failed"
fi
grep -q "file=$P/lib/quadsim/libquadsim_render.so " "$work/run.err" ||
  fail "the snapshot did not load the installed plugin $P/lib/quadsim/libquadsim_render.so (run.err)"
for f in log.csv events.csv summary.json takeoff.png; do
  expect_file "$elsewhere/run/$f" "the installed demo's run left no"
done
grep -q "\"vehicle_file\": *\"$data/vehicles/install_probe.yaml\"" run/summary.json ||
  fail "summary.json does not name the probe's file under $data"

# A vehicle given by path resolves against the scenario's folder, not the working directory.
mkdir -p "$work/mine/airframes"
cp "$data/vehicles/iris.yaml" "$work/mine/airframes/my_iris.yaml"
printf 'name: by_path\nvehicle: airframes/my_iris.yaml\nduration_s: 0.5\ncontroller: {type: open_loop}\n' \
  > "$work/mine/by_path.yaml"
quadsim run "$work/mine/by_path.yaml" --quiet --out by_path || fail "a vehicle path relative to the scenario file was not found"

# --------------------------------------------------------------------------- (b) find_package(quadsim)
consumer=$work/consumer
"$cmake" -S "$src/tests/install/consumer" -B "$consumer" -DCMAKE_PREFIX_PATH="$P" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release > "$work/consumer-configure.log" 2>&1 ||
  { cat "$work/consumer-configure.log" >&2; fail "the consumer project did not configure"; }
grep -q "quadsim package: $P/lib/cmake/quadsim" "$work/consumer-configure.log" ||
  { cat "$work/consumer-configure.log" >&2; fail "the consumer found a quadsim package other than $P's"; }
"$cmake" --build "$consumer" > "$work/consumer-build.log" 2>&1 ||
  { cat "$work/consumer-build.log" >&2; fail "the consumer project did not build"; }
out=$("$consumer/free_fall") || { echo "$out" >&2; fail "the consumer's free fall failed"; }
echo "$out"
[[ $(tail -n 1 <<< "$out") == ok ]] || fail "the consumer did not report ok"

cd /
rm -rf "$work"
echo "install test: ok"
