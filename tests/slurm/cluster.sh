#!/usr/bin/env bash
# A throw-away single-node SLURM cluster on this machine, for `make test-slurm`:
#
#     tests/slurm/cluster.sh COMMAND [ARGS...]
#
# installs Debian's slurm-wlm and munge if missing, starts munged, slurmctld and slurmd (no
# accounting database) from a fresh state folder, waits for the node to be idle, runs COMMAND, and
# always tears the cluster down again (a trap): it cancels the cluster's jobs, ends only the daemons
# it started, by their PID files, and puts back whatever /etc/slurm/slurm.conf and gres.conf were
# there before. The node offers one stand-in GPU (a gres on /dev/null, no device behind it), so
# that a job's GPU request is scheduled as on a real GPU node.
# Exits with COMMAND's status. Needs root (it installs packages and writes /etc/slurm).
#
# The config must live at /etc/slurm/slurm.conf: the executor plugin's job step clears every SLURM_*
# variable (SLURM_CONF too) before its inner srun, which then reads the default path.
set -euo pipefail

if [[ $# -eq 0 ]]; then
    echo "usage: $0 COMMAND [ARGS...]  (runs COMMAND on a one-node SLURM cluster)" >&2
    exit 2
fi
if [[ $(id -u) -ne 0 ]]; then
    echo "$0: needs root, to install slurm-wlm and munge and to write /etc/slurm/slurm.conf" >&2
    exit 2
fi

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    echo "installing slurm-wlm and munge (Debian packages)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi

STATE=$(mktemp -d /tmp/armvae-slurm.XXXXXX)
CONF=/etc/slurm/slurm.conf
GRES=/etc/slurm/gres.conf
HOST=$(hostname -s)

teardown() {
    set +e
    scancel --full --quiet --user "$(id -un)" 2>/dev/null
    for daemon in slurmd slurmctld munged; do
        pid=$(cat "$STATE/$daemon.pid" 2>/dev/null) && kill "$pid" 2>/dev/null
    done
    for daemon in slurmd slurmctld munged; do  # wait for each to exit, at most 10 s
        pid=$(cat "$STATE/$daemon.pid" 2>/dev/null) || continue
        for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
    done
    for file in "$CONF" "$GRES"; do
        before="$STATE/$(basename "$file").before"
        if [[ -f "$before" ]]; then mv "$before" "$file"; else rm -f "$file"; fi
    done
    rm -rf "$STATE"
    echo "SLURM test cluster torn down"
}
trap teardown EXIT
trap 'exit 130' INT TERM  # (replaced below, once COMMAND runs)

# munge: a fresh key and its own socket, so that a munged already running here is left alone
dd if=/dev/urandom of="$STATE/munge.key" bs=1024 count=1 status=none
chmod 400 "$STATE/munge.key"
munged --force --socket="$STATE/munge.socket" --key-file="$STATE/munge.key" \
    --pid-file="$STATE/munged.pid" --seed-file="$STATE/munge.seed" --log-file="$STATE/munged.log"

mkdir -p "$(dirname "$CONF")" "$STATE/spool" "$STATE/state"
for file in "$CONF" "$GRES"; do
    [[ -f "$file" ]] && cp -p "$file" "$STATE/$(basename "$file").before"
done
MEMORY_MB=$(( $(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo) - 2048 ))
cat >"$CONF" <<EOF
# written by tests/slurm/cluster.sh for a test cluster; removed when it stops
ClusterName=armvae-test
SlurmctldHost=$HOST
SlurmctldPort=6917
SlurmdPort=6918
AuthType=auth/munge
AuthInfo=socket=$STATE/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
# finished jobs stay listed by squeue for an hour: the test reads them after its runs
MinJobAge=3600
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmdSpoolDir=$STATE/spool
StateSaveLocation=$STATE/state
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
GresTypes=gpu
NodeName=$HOST CPUs=$(nproc) RealMemory=$MEMORY_MB Gres=gpu:1 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF

printf '# a stand-in GPU: nothing behind it\nNodeName=%s Name=gpu File=/dev/null\n' "$HOST" >"$GRES"

slurmctld -f "$CONF"
slurmd -f "$CONF"
for _ in $(seq 300); do  # up to 30 s for the node to report idle
    [[ $(sinfo --noheader --format=%T 2>/dev/null) == idle ]] && break
    sleep 0.1
done
if [[ $(sinfo --noheader --format=%T 2>/dev/null) != idle ]]; then
    echo "the SLURM test cluster did not come up; its logs:" >&2
    tail -n 20 "$STATE"/*.log >&2
    exit 1
fi
echo "SLURM test cluster up: node $HOST, $(nproc) CPUs, ${MEMORY_MB} MB, 1 stand-in GPU, partition debug"

# COMMAND in the background, so that a signal to this script ends it and tears down at once
# (bash runs traps only between commands, and a foreground command may run for minutes)
"$@" &
command_pid=$!
trap 'kill -TERM "$command_pid" 2>/dev/null; wait "$command_pid"; exit 130' INT TERM
set +e
wait "$command_pid"
status=$?
exit "$status"
