#!/bin/sh
# Runs the libFuzzer targets (docs/fuzzing.md) one after another, each for FUZZ_SECONDS.
# Usage: tools/fuzz.sh BUILD_DIR [TARGET...]   (default: every fuzz_* program in BUILD_DIR/fuzz)
#
# Inputs: fuzz/corpus/<target>/, the shipped folders fuzz/shipped-seeds.txt names and
# fuzz/regressions/<target>/ (all read only). New corpus
# entries go to BUILD_DIR/corpus/<target>/, crash inputs to BUILD_DIR/crashes/<target>/.
# Limits (a defect when broken): 10 s per input, 2048 MiB of memory, no single allocation
# over 64 MiB (four times the 16 MiB a YAML file may have). Exit 1 when any target found
# a defect, after printing the input and the command that reproduces it.
set -u
build=${1:?usage: tools/fuzz.sh BUILD_DIR [TARGET...]}
shift
seconds=${FUZZ_SECONDS:-60}
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "$build" && pwd)
if [ $# -eq 0 ]; then
  set -- $(cd "$build/fuzz" && ls fuzz_* 2>/dev/null | sed 's/^fuzz_//')
fi
[ $# -gt 0 ] || { echo "fuzz: no fuzz_* programs in $build/fuzz (make fuzz builds them)" >&2; exit 2; }

status=0
summary=""
for t in "$@"; do
  exe="$build/fuzz/fuzz_$t"
  work="$build/corpus/$t"
  crashes="$build/crashes/$t"
  log="$build/logs/$t.log"
  mkdir -p "$work" "$crashes" "$build/logs"
  # Files are YAML of up to a few kB; link messages are at most 1 kB (a serial stream a few).
  # The YAML targets also get the parsers' keys as a dictionary (fuzz/yaml.dict).
  case "$t" in
    scenario|vehicle|campaign_plan|set_override) max_len=16384; dict="-dict=$root/fuzz/yaml.dict" ;;
    *) max_len=4096; dict="" ;;
  esac
  dirs="$work $root/fuzz/corpus/$t"
  for d in $(awk -v t="$t" '$1 == t { print $2 }' "$root/fuzz/shipped-seeds.txt"); do
    dirs="$dirs $root/$d"
  done
  [ -d "$root/fuzz/regressions/$t" ] && dirs="$dirs $root/fuzz/regressions/$t"
  echo "fuzz: $t for $seconds s"
  # shellcheck disable=SC2086
  "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=64 \
    -max_len="$max_len" $dict -print_final_stats=1 -artifact_prefix="$crashes/" $dirs >"$log" 2>&1
  rc=$?
  done_line=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -n 1)
  [ -n "$done_line" ] || done_line=$(grep -E '^#[0-9]+' "$log" | tail -n 1)
  cov=$(echo "$done_line" | sed -n 's/.*cov: \([0-9]*\).*/\1/p')
  ft=$(echo "$done_line" | sed -n 's/.*ft: \([0-9]*\).*/\1/p')
  execs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}')
  rate=$(grep -E '^stat::average_exec_per_sec' "$log" | awk '{print $2}')
  summary="$summary$(printf '%-16s execs %10s  exec/s %7s  cov %6s  ft %6s' "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}")
"
  if [ $rc -ne 0 ]; then
    status=1
    input=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -n 1)
    echo "fuzz: $t FOUND A DEFECT (exit $rc); its log: $log" >&2
    grep -E 'fuzz defect|ERROR: (AddressSanitizer|libFuzzer|LeakSanitizer)|runtime error|==ERROR' "$log" | head -n 5 >&2
    if [ -n "$input" ]; then
      echo "fuzz: the input: $input" >&2
      echo "fuzz: reproduce: $exe $input" >&2
      echo "fuzz: minimise:  $exe -minimize_crash=1 -runs=10000 $input" >&2
    fi
  fi
done
printf '%s' "$summary" | tee "$build/fuzz-summary.txt"
exit $status
