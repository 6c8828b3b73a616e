#!/usr/bin/env bash
# The cluster recipes of docs/parallel.md on a one-node SLURM started here
# (Debian's slurm-wlm: munged, slurmctld and slurmd in a private directory,
# on their own ports and socket): a sweep job array of scripts/sweep.py
# --slurm --ranks 2 and the one-big-run sbatch script of docs/parallel.md,
# both on 2 ranks, finish and are bitwise the run of one process.
# Skipped (77), with the reason, where SLURM is not installed or its
# daemons cannot run (they need root).
#   slurm_local.sh CORALSPH SOURCE_DIR PYTHON
set -u
bin="$1"; src="$2"; python="$3"
skip() { echo "SKIP: $*"; exit 77; }
for tool in munged mungekey slurmctld slurmd sbatch squeue sinfo mpirun; do
  command -v "$tool" >/dev/null 2>&1 || skip "$tool is not installed (CORALSPH_SLURM=1 scripts/setup.sh installs SLURM)"
done
[ "$(id -u)" -eq 0 ] || skip "slurmd runs jobs as their user only when it runs as root"
tmp=$(mktemp -d)
cleanup() {
  for pid in "$tmp"/slurmd.pid "$tmp"/slurmctld.pid "$tmp"/munged.pid; do
    [ -f "$pid" ] && kill "$(cat "$pid")" 2>/dev/null
  done
  sleep 1
  rm -rf "$tmp"
}
trap cleanup EXIT
fail=0
say_fail() { echo "FAIL: $*"; fail=1; }

# munge with its own key and socket, SLURM on its own ports.
mkdir -p "$tmp/state" "$tmp/spool"
mungekey --create --keyfile="$tmp/munge.key" >/dev/null 2>&1 || skip "mungekey cannot create a key"
munged --force --key-file="$tmp/munge.key" --socket="$tmp/munge.socket" --pid-file="$tmp/munged.pid" \
  --log-file="$tmp/munged.log" --seed-file="$tmp/munged.seed" >/dev/null 2>&1 || skip "munged does not start"
host=$(hostname -s)
memory=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2))
cat > "$tmp/slurm.conf" <<CONF
ClusterName=coralsph_test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge.socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
SlurmctldPort=26817
SlurmdPort=26818
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=$memory State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld >/dev/null 2>&1 || skip "slurmctld does not start: $(tail -n 3 "$tmp/slurmctld.log" 2>/dev/null)"
slurmd >/dev/null 2>&1 || skip "slurmd does not start: $(tail -n 3 "$tmp/slurmd.log" 2>/dev/null)"
for _ in $(seq 30); do
  sinfo -h -N -o "%t" 2>/dev/null | grep -q "idle" && break
  sleep 1
done
sinfo -h -N -o "%t" | grep -q "idle" || skip "the node never came up: $(tail -n 3 "$tmp/slurmd.log")"
# mpirun as root, more ranks than cores (the jobs inherit the environment).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_mpi_yield_when_idle=1
export OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_btl_vader_single_copy_mechanism=none

# Waits for the jobs of sbatch ($@) to leave the queue (at most 5 minutes).
run_job() {
  local id
  id=$(sbatch --parsable "$@") || { say_fail "sbatch $* refused the job"; return 1; }
  for _ in $(seq 300); do
    squeue -h -j "${id%%;*}" 2>/dev/null | grep -q . || return 0
    sleep 1
  done
  say_fail "job $id still queued or running after 5 minutes"; scancel "$id"; return 1
}
steps=(--set growth.steps=2)
"$bin" "$src/cases/coral_quick.yaml" --output "$tmp/single" --threads 1 --quiet "${steps[@]}" ||
  say_fail "the run on one process failed"

# A sweep of one run, two ranks a run.
"$python" "$src/scripts/sweep.py" "$src/cases/coral_quick.yaml" --theta 0.5 --reserves 3.1 "${steps[@]}" \
  --slurm --ranks 2 --cpus-per-task 1 --time 00:05:00 --mem 1G --binary "$bin" --output "$tmp/sweep" >/dev/null ||
  say_fail "sweep.py --slurm failed"
run_job "$tmp/sweep/sweep.slurm"
cat "$tmp"/sweep/slurm-*.out 2>/dev/null | grep -q "run 0 finished" ||
  { say_fail "the sweep's array task did not finish"; cat "$tmp"/sweep/slurm-*.out "$tmp"/sweep/*/stdout.txt 2>/dev/null; }
grep -q "2 processes, slabs" "$tmp/sweep/0.5_3.1_0/run.log" 2>/dev/null || say_fail "the sweep's run did not run on 2 ranks"
"$python" "$src/scripts/compare_runs.py" "$tmp/single" "$tmp/sweep/0.5_3.1_0" --tables >"$tmp/cmp.out" 2>&1 ||
  { say_fail "the sweep's run on 2 ranks differs from one process"; cat "$tmp/cmp.out"; }
echo "sweep.py --slurm --ranks 2: finished, bitwise as one process"

# The one-big-run script of docs/parallel.md, with this case and build and 2 tasks of 1 CPU.
awk '/^    #!\/bin\/bash/ {on = 1} on && /^    / {print substr($0, 5)} on && !/^    / {exit}' \
  "$src/docs/parallel.md" > "$tmp/run.sbatch"
grep -q "mpirun -np \$SLURM_NTASKS" "$tmp/run.sbatch" || { say_fail "no sbatch script in docs/parallel.md"; cat "$tmp/run.sbatch"; }
sed -i -e "s|build/coralsph|$bin|" -e "s|cases/coral_quick_3d.yaml|$src/cases/coral_quick.yaml ${steps[*]} --quiet|" \
  -e "s|out/coral_3d|$tmp/big|" -e "s|--nodes=.*|--nodes=1|" -e "s|--ntasks=.*|--ntasks=2|" \
  -e "s|--cpus-per-task=.*|--cpus-per-task=1|" -e "s|--time=.*|--time=00:05:00|" "$tmp/run.sbatch"
(cd "$tmp" && run_job --output="$tmp/big.out" "$tmp/run.sbatch")
grep -q "2 processes, slabs" "$tmp/big/run.log" 2>/dev/null ||
  { say_fail "the sbatch run did not run on 2 ranks"; cat "$tmp/run.sbatch" "$tmp/big.out"; }
"$python" "$src/scripts/compare_runs.py" "$tmp/single" "$tmp/big" --tables >"$tmp/cmp.out" 2>&1 ||
  { say_fail "the sbatch run on 2 ranks differs from one process"; cat "$tmp/cmp.out"; }
echo "docs/parallel.md's sbatch script on 2 ranks: finished, bitwise as one process"

[ "$fail" -eq 0 ] && echo "slurm_local: all passed"
exit "$fail"
