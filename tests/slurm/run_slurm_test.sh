#!/usr/bin/env bash
# The Slurm recipe, run (CTest label `slurm`).
#
#   tests/slurm/run_slurm_test.sh WALKER SOURCE_DIR WORK_DIR
#
# Starts a single-node Slurm on localhost (Debian's slurm-wlm: slurmctld and slurmd in the
# foreground, from a minimal slurm.conf generated here, on two free ports, every file under
# WORK_DIR; auth/none, so no munge daemon is needed), submits the README's job array
# (tools/slurm-verify.sbatch, which README.md must quote verbatim) for the tiny suite
# tests/slurm/tiny_suite.json in K = 2 shards, waits, merges the shards with
# `walker verify merge`, and compares the merged trials.jsonl byte for byte with a
# single-process run of the same suite.
#
# Comparison rule: every byte must agree (rows carry no timing: that is in timing.jsonl).
#
# Every daemon started here is stopped on exit, failure included.  Needs root (slurmd
# launches jobs as their owner); exits 77 (skipped) for another user.
set -euo pipefail

walker=$(readlink -f "$1")
src=$(readlink -f "$2")
work=$3
shards=2
suite=$src/tests/slurm/tiny_suite.json
script=$src/tools/slurm-verify.sbatch

if [ "$(id -u)" -ne 0 ]; then
  echo "SKIP: the Slurm test runs slurmd, which needs root"
  exit 77
fi
for cmd in slurmctld slurmd sbatch sinfo squeue; do
  command -v "$cmd" >/dev/null || { echo "FAIL: $cmd not found (Debian: apt-get install slurm-wlm; tools/bootstrap.sh does)"; exit 1; }
done

# The README quotes the script it tells users to submit: they must not drift apart.
if ! /usr/bin/python3 -c 'import sys; sys.exit(0 if open(sys.argv[2]).read() in open(sys.argv[1]).read() else 1)' \
    "$src/README.md" "$script"; then
  echo "FAIL: README.md does not quote tools/slurm-verify.sbatch verbatim"
  exit 1
fi

ms() { echo $(( $(date +%s%N) / 1000000 )); }
seconds() { printf "%d.%03d" $(( $1 / 1000 )) $(( $1 % 1000 )); }
start=$(ms)
rm -rf "$work"
mkdir -p "$work/state" "$work/spool" "$work/run"
work=$(readlink -f "$work")
pids=()
cleanup() {
  local status=$?
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  if [ $status -ne 0 ]; then
    echo "--- slurmctld.log (tail)"; tail -n 20 "$work/slurmctld.log" 2>/dev/null || true
    echo "--- slurmd.log (tail)"; tail -n 20 "$work/slurmd.log" 2>/dev/null || true
    for f in "$work"/run/walker-verify-*.log; do [ -e "$f" ] && { echo "--- $f"; tail -n 20 "$f"; }; done
  fi
  exit $status
}
trap cleanup EXIT

read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
node=$(hostname -s)
export SLURM_CONF=$work/slurm.conf
cat > "$SLURM_CONF" <<EOF
ClusterName=walkertest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/none
CredType=cred/none
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/pgid
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=walker Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -D -i >"$work/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D >"$work/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 150); do
  [ "$(sinfo -h -o %t 2>/dev/null)" = "idle" ] && break
  sleep 0.2
done
if [ "$(sinfo -h -o %t 2>/dev/null)" != "idle" ]; then
  echo "FAIL: the node did not come up idle: $(sinfo 2>&1)"
  exit 1
fi
up=$(ms)
echo "slurm up on $node (ports $ctld_port, $slurmd_port) after $(seconds $((up - start))) s"

# The README's recipe, from the repository root's point of view: WALKER points at the build.
cd "$work/run"
WALKER=$walker timeout 300 sbatch --array=0-$((shards - 1)) --wait "$script" "$suite" "$shards"
"$walker" verify merge shards/* --out merged
done_slurm=$(ms)

"$walker" verify --suite "$suite" --out single >/dev/null
if ! cmp merged/trials.jsonl single/trials.jsonl; then
  echo "FAIL: the merged shards differ from the single-process run:"
  diff merged/trials.jsonl single/trials.jsonl | cut -c1-300 | head -20
  exit 1
fi
# The comparison must be able to fail: a copy with one changed byte is caught.
sed -E '1s/"seed":"([0-9])/"seed":"9\1/' merged/trials.jsonl > tampered.jsonl
if cmp -s tampered.jsonl single/trials.jsonl; then
  echo "FAIL: the comparison let a changed row through"
  exit 1
fi
rows=$(wc -l < merged/trials.jsonl)
if [ "$rows" -ne 4 ]; then
  echo "FAIL: $rows merged rows, expected 4 (2 laws x 2 trials)"
  exit 1
fi
echo "PASS: $rows rows from $shards Slurm array tasks, merged, equal byte for byte to one process"
echo "took $(seconds $(( $(ms) - start ))) s (Slurm start $(seconds $((up - start))) s, array and merge $(seconds $((done_slurm - up))) s)"
