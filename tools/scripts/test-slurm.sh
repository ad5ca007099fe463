#!/bin/sh
# make test-slurm: sodnf-sweep's Slurm path under a real Slurm. Installs
# slurm-wlm and munge from Debian when missing (as root, like make deps),
# writes a single-node configuration into a temporary directory, starts
# munged, slurmctld and slurmd there (their own ports, sockets and spool:
# nothing of a system Slurm is touched), submits `sodnf-sweep --emit
# slurm`'s array with sbatch, waits, merges, and checks that scores.csv
# equals a local -j 2 run of the same spec. Everything it started is
# stopped whatever happens (a trap). Ends with "slurm: N passed, N failed".
set -e
build=${1:-build}
bin="$(cd "$build/bin" && pwd)"
[ "$(id -u)" = 0 ] || { echo "test-slurm: run as root (it starts slurmctld, slurmd and munged)" >&2; exit 1; }
sh tools/scripts/deps.sh slurm-wlm munge
# slurmd 22.05 cannot start without a cgroup file system (systemd mounts
# one on every normal machine; a bare chroot has none): say so first
grep -q ' /sys/fs/cgroup ' /proc/mounts || {
    echo "test-slurm: slurmd needs the cgroup file system at /sys/fs/cgroup (mount -t cgroup2 none /sys/fs/cgroup)" >&2
    exit 1
}
t=$(mktemp -d /tmp/sodnf_slurm_XXXXXX)
chmod 755 "$t"
cleanup() {
    for p in slurmd slurmctld munged; do
        [ -f "$t/$p.pid" ] && kill "$(cat "$t/$p.pid")" 2>/dev/null || true
    done
    sleep 1
    for p in slurmd slurmctld munged; do
        [ -f "$t/$p.pid" ] && kill -9 "$(cat "$t/$p.pid")" 2>/dev/null || true
    done
    [ "${KEEP:-0}" = 1 ] || rm -rf "$t"
}
trap cleanup EXIT INT TERM
host=$(hostname -s)
mkdir -p "$t/state" "$t/spool" "$t/munge"
# munge: a key of its own, its own socket
dd if=/dev/urandom of="$t/munge/munge.key" bs=1024 count=1 2>/dev/null
chmod 700 "$t/munge"
chmod 400 "$t/munge/munge.key"
munged --force --key-file="$t/munge/munge.key" --socket="$t/munge/munge.socket" \
    --pid-file="$t/munged.pid" --log-file="$t/munged.log" --seed-file="$t/munge/seed"
cat > "$t/slurm.conf" <<CONF
ClusterName=sodnf-test
# loopback addresses: a new machine need not resolve its own name
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$t/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$t/state
SlurmdSpoolDir=$t/spool
SlurmctldPidFile=$t/slurmctld.pid
SlurmdPidFile=$t/slurmd.pid
SlurmctldLogFile=$t/slurmctld.log
SlurmdLogFile=$t/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$t/slurm.conf"
started() { echo "test-slurm: $1 did not start:"; tail -5 "$t/$1.log" 2>/dev/null; exit 1; }
slurmctld || started slurmctld
slurmd || started slurmd
i=0
until sinfo -h -o '%T' 2>/dev/null | grep -q -E '^idle'; do
    i=$((i + 1))
    [ $i -le 60 ] || { echo "test-slurm: the node never came up:"; sinfo 2>&1; tail -5 "$t/slurmctld.log" "$t/slurmd.log"; exit 1; }
    sleep 1
done
echo "test-slurm: single-node Slurm $(sinfo -V | cut -d' ' -f2) up in $t ($(sinfo -h -o '%N %c CPUs %T'))"
pass=0
fail=0
check() { if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "slurm: FAILED: $*"; fi; }

# the same small sweep twice: locally, and as a Slurm array
"$bin/sodnf-sim" --out "$t/sim.lcmlog" --count 3 2>/dev/null
"$bin/sodnf-trial" --make "$t/sim.lcmlog" -o "$t/v.svec" 2>/dev/null
printf 'k_bp = 0.5 0.7\ntrials = 2\npasses = 2\ncriterion = label\n' > "$t/spec.txt"
"$bin/sodnf-sweep" "$t/spec.txt" --vectors "$t/v.svec" --out "$t/local" -j 2 > /dev/null 2>&1
"$bin/sodnf-sweep" "$t/spec.txt" --vectors "$t/v.svec" --out "$t/slurm" --emit slurm > "$t/emit.txt"
job=$(cd "$t" && sbatch --parsable --output="$t/job_%A_%a.out" "$t/slurm/sweep.slurm")
echo "test-slurm: submitted array job $job ($(grep -c . "$t/slurm/jobs.txt" 2>/dev/null || sed -n 's/^# \([0-9]*\) jobs.*/\1/p' "$t/emit.txt") jobs)"
i=0
while squeue -h -j "$job" 2>/dev/null | grep -q .; do
    i=$((i + 1))
    [ $i -le 300 ] || { echo "test-slurm: the array did not finish in 300 s"; squeue; exit 1; }
    sleep 1
done
"$bin/sodnf-sweep" "$t/spec.txt" --vectors "$t/v.svec" --out "$t/slurm" --merge > "$t/merge.txt" 2>&1
check test -s "$t/slurm/scores.csv"
check cmp -s "$t/local/scores.csv" "$t/slurm/scores.csv"
check test "$(ls "$t/slurm/jobs"/c*_t*.csv | wc -l)" -eq 4
echo "test-slurm: $(grep -c . "$t/slurm/scores.csv") lines of scores, Slurm's equal to the local run's: $(cmp -s "$t/local/scores.csv" "$t/slurm/scores.csv" && echo yes || echo NO)"
echo "slurm: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
