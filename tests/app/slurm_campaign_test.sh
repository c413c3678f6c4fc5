#!/usr/bin/env bash
# `quadsim campaign --slurm` against a REAL Slurm (Debian's slurm-wlm and munge, both in
# tools/debian-packages.txt): this script writes its own slurm.conf for one node (this
# machine, its CPUs, ports that are not Slurm's defaults, every state, spool, log and munge
# file in a temp folder), starts munged, slurmctld and slurmd as root, waits until the node
# is idle, then
#   1. flies scenarios/campaigns/motor_loss_sweep.yaml locally (--jobs 2) and through Slurm
#      (11 array tasks of 4 cases) and compares campaign.csv, .md and .json byte for byte;
#      then once more with the default sizing (one task of 44 cases on 2 CPUs);
#   2. submits it again (4 tasks of 11, one at a time), cancels one task with scancel
#      while it is flying its cases, checks that the command names exactly that shard's
#      cases and exits 3, then `campaign collect --resume` and compares with the local run.
# Every daemon is stopped at the end, also on failure. Without slurm-wlm it FAILS (CI
# installs it); it prints the throughput figures it measured (not asserted).
# Usage: slurm_campaign_test.sh QUADSIM_BINARY SOURCE_DIR
set -euo pipefail
export PATH=$PATH:/usr/sbin:/sbin  # munged, slurmctld and slurmd live in sbin
quadsim=$1
src=$2
plan=$src/scenarios/campaigns/motor_loss_sweep.yaml

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
for tool in munged mungekey slurmctld slurmd sbatch squeue scancel sinfo scontrol python3; do
  command -v "$tool" >/dev/null ||
    fail "$tool not found: this test needs Debian's slurm-wlm and munge (tools/debian-packages.txt; run tools/install-deps.sh)"
done
[ "$(id -u)" -eq 0 ] || fail "needs root (slurmd runs the tasks as the submitting user and SlurmUser=root)"

work=$(mktemp -d /tmp/quadsim-slurm.XXXXXX)
chmod 755 "$work"  # munged wants its socket's folders searchable by all
mkdir -m 700 "$work/munge" && mkdir -m 755 "$work/munge-socket"
mkdir -p "$work/state" "$work/spool" "$work/log" "$work/runs"

stop_daemons() {
  # slurmctld and slurmd by their pid files, then munged; each waited for (bounded).
  for pidfile in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
    [ -f "$pidfile" ] || continue
    pid=$(cat "$pidfile")
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
}
waiter=""
on_exit() {
  rc=$?
  [ -n "$waiter" ] && kill "$waiter" 2>/dev/null
  stop_daemons
  if [ "$rc" -ne 0 ]; then
    echo "--- slurmctld.log (tail)" >&2; tail -n 20 "$work/log/slurmctld.log" 2>/dev/null >&2 || true
    echo "--- slurmd.log (tail)" >&2; tail -n 20 "$work/log/slurmd.log" 2>/dev/null >&2 || true
  fi
  [ -n "${QUADSIM_KEEP_SLURM_TEST:-}" ] && echo "kept $work" >&2 || rm -rf "$work"
}
trap on_exit EXIT

# Two free TCP ports for slurmctld and slurmd (never 6817/6818, a real cluster's).
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)

mungekey --create --keyfile="$work/munge/munge.key"
chmod 400 "$work/munge/munge.key"
munge_socket=$work/munge-socket/munge.socket
munged --socket="$munge_socket" --key-file="$work/munge/munge.key" --log-file="$work/munge/munged.log" \
  --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/munged.seed"

export SLURM_CONF=$work/slurm.conf
cat > "$SLURM_CONF" <<EOF
# One node, this machine; written by tests/app/slurm_campaign_test.sh.
ClusterName=quadsimtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$munge_socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
InactiveLimit=0
MinJobAge=600
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=quadsim Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -i
slurmd

# The node is idle once slurmd has registered: a bounded number of looks.
state=""
for _ in $(seq 1 120); do
  state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || fail "the node did not become idle (sinfo says \"$state\")"
echo "slurm: node $host idle ($(nproc) CPUs), slurmctld on port $ctld_port"

now() { date +%s.%N; }
elapsed() { python3 -c "print(f'{$2 - $1:.2f}')"; }
same_outputs() {  # same_outputs DIR_A DIR_B: campaign.csv, .md, .json byte for byte
  for f in campaign.csv campaign.md campaign.json; do
    cmp "$1/$f" "$2/$f" || fail "$2/$f differs from $1/$f"
  done
}

# --- 1. local and through Slurm ---------------------------------------------------------
t0=$(now)
"$quadsim" campaign "$plan" --jobs 2 --quiet --out "$work/runs/local"
t1=$(now)
"$quadsim" campaign "$plan" --slurm --cases-per-task 4 --poll 0.5 --out "$work/runs/slurm" \
  > "$work/slurm.out" 2> "$work/slurm.err" || { cat "$work/slurm.out" "$work/slurm.err"; fail "the Slurm campaign exited $?"; }
t2=$(now)
cat "$work/slurm.out"
tail -n 1 "$work/slurm.err"
grep -q "submitted job [0-9]*: 11 array task(s) of up to 4 case(s) (44 cases)" "$work/slurm.out" ||
  fail "no submission line in: $(cat "$work/slurm.out")"
same_outputs "$work/runs/local" "$work/runs/slurm"
for id in $("$quadsim" campaign "$plan" --list | cut -d' ' -f1); do
  [ -f "$work/runs/slurm/$id/summary.json" ] || fail "no $id/summary.json in the Slurm campaign's folder"
done
echo "ok: the Slurm campaign's campaign.csv/.md/.json equal the local --jobs 2 run's"

# Slurm's own view of the tasks: start and end of each (squeue keeps them MinJobAge).
job=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['submissions'][0]['job_id'])" \
  "$work/runs/slurm/slurm.json")
task_s=$(squeue --array -t all -h -j "$job" -o "%S %e" | python3 -c '
import sys, datetime
p = lambda s: datetime.datetime.fromisoformat(s)
spans = [(p(a), p(b)) for a, b in (l.split() for l in sys.stdin if l.strip())]
print(f"{sum((b - a).total_seconds() for a, b in spans) / len(spans):.2f}")')
# Local: 44 cases in (t1 - t0) on 2 CPUs; per case on one CPU ~ 2 (t1 - t0) / 44.
echo "figures: local --jobs 2: $(elapsed "$t0" "$t1") s for 44 cases; slurm (11 tasks x 4 cases, 1 CPU each, 2 at once): $(elapsed "$t1" "$t2") s wall incl. submit, wait and merge; mean task span per squeue $task_s s (Slurm times have 1 s resolution)"

# The default sizing: 44 cases of 20 s are one task (6000 s of flight per CPU and task),
# here with 2 CPUs (--jobs 2 -> --cpus-per-task=2).
t5=$(now)
"$quadsim" campaign "$plan" --slurm --jobs 2 --poll 0.5 --out "$work/runs/one-task" -q ||
  fail "the one-task Slurm campaign exited $?"
t6=$(now)
grep -q '^#SBATCH --array=1-1$' "$work/runs/one-task/slurm.sh" || fail "default sizing is not one task"
grep -q '^#SBATCH --cpus-per-task=2$' "$work/runs/one-task/slurm.sh" || fail "--jobs 2 is not 2 CPUs per task"
same_outputs "$work/runs/local" "$work/runs/one-task"
echo "figures: slurm default sizing (1 task x 44 cases, 2 CPUs): $(elapsed "$t5" "$t6") s wall incl. submit, wait and merge"
echo "--- scheduler log of the 11-task job (allocations and completions):"
grep -E "sched: Allocate JobId=${job}_|_job_complete: JobId=${job}_[0-9]+\([0-9]+\) done" "$work/log/slurmctld.log" || true

# --- 2. a task cancelled mid-run, then --resume --------------------------------------------
out2=$work/runs/killed
"$quadsim" campaign "$plan" --slurm --cases-per-task 11 --array-max 1 --poll 0.5 --out "$out2" \
  > "$work/killed.out" 2> "$work/killed.err" &
waiter=$!
# The job id once slurm.json is written, then the first shard seen flying (a case of it has
# finished, its campaign.json is not there yet): cancel that task.
for _ in $(seq 1 600); do [ -f "$out2/slurm.json" ] && break; sleep 0.05; done
[ -f "$out2/slurm.json" ] || fail "no slurm.json after submitting"
job=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['submissions'][0]['job_id'])" "$out2/slurm.json")
cancelled="" tried=" "
for _ in $(seq 1 3000); do
  kill -0 "$waiter" 2>/dev/null || break
  for k in 1 2 3 4; do
    case $tried in *" $k "*) continue ;; esac
    compgen -G "$out2/shards/$k/*/summary.json" >/dev/null || continue
    [ -f "$out2/shards/$k/campaign.json" ] && continue
    scancel "${job}_$k"
    tried="$tried$k "
    # Cancelled, or finished before scancel reached it (then try the next shard).
    for _ in $(seq 1 200); do
      task_state=$(squeue --array -t all -h -j "$job" -o "%K %T" | awk -v k="$k" '$1 == k {print $2}')
      case $task_state in CANCELLED|COMPLETED|FAILED) break ;; esac
      sleep 0.05
    done
    if [ "$task_state" = CANCELLED ] && [ ! -f "$out2/shards/$k/campaign.json" ]; then
      cancelled=$k
      break 2
    fi
  done
  sleep 0.02
done
[ -n "$cancelled" ] || fail "never caught a shard mid-run to cancel (tried:$tried)"
rc=0
wait "$waiter" || rc=$?
waiter=""
[ "$rc" -eq 3 ] || { cat "$work/killed.out" "$work/killed.err"; fail "expected exit 3 after a cancelled task, got $rc"; }
grep "^shard " "$work/killed.err"
expected_cases=$("$quadsim" campaign "$plan" --list --shard "$cancelled/4" | cut -d' ' -f1 | paste -sd, | sed 's/,/, /g')
grep -qF "shard $cancelled/4 (job ${job}_$cancelled, CANCELLED without results): no result for $expected_cases" \
  "$work/killed.err" || fail "the report does not name shard $cancelled's cases ($expected_cases): $(cat "$work/killed.err")"
[ "$(grep -c '^shard ' "$work/killed.err")" -eq 1 ] || fail "more than the cancelled shard reported"
[ ! -f "$out2/campaign.csv" ] || fail "merged although a shard is missing"
echo "ok: cancelling task ${job}_$cancelled names its 11 cases and exits 3"

t3=$(now)
"$quadsim" campaign collect "$out2" --resume --poll 0.5 > "$work/resume.out" 2> "$work/resume.err" ||
  { cat "$work/resume.out" "$work/resume.err"; fail "collect --resume exited $?"; }
t4=$(now)
cat "$work/resume.out"
grep -q "resubmitted 1 shard(s) ($cancelled) as job" "$work/resume.out" || fail "not only shard $cancelled resubmitted"
same_outputs "$work/runs/local" "$out2"
echo "ok: collect --resume reran shard $cancelled alone ($(elapsed "$t3" "$t4") s) and the result equals the local run"
