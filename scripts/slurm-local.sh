#!/usr/bin/env bash
# A one-node Slurm on this machine, for the tests that submit real jobs (and for trying
# `swarm-hh slurm` without a cluster). No systemd, no cgroups: munged, slurmctld and slurmd run
# from a generated slurm.conf whose state, spool, pid and log files all live in one folder.
#
#   scripts/slurm-local.sh start DIR   # writes DIR/slurm.conf, starts the daemons, waits for the
#                                      # node to be idle; prints `export SLURM_CONF=DIR/slurm.conf`
#   scripts/slurm-local.sh stop DIR    # stops what `start DIR` started (by its pid files)
#
# Needs Debian's slurm-wlm and munge (`apt-get install slurm-wlm munge`) and root (the daemons
# run as root; jobs run as the user who submits them).
set -euo pipefail

usage() { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
action=$1
dir=$(mkdir -p "$2" && cd "$2" && pwd)
conf=$dir/slurm.conf

start() {
    for tool in munged slurmctld slurmd sinfo; do
        if ! command -v "$tool" >/dev/null 2>&1; then
            echo "$tool is missing: install it with \`apt-get install slurm-wlm munge\`" >&2
            exit 2
        fi
    done
    local host cpus mem
    host=$(hostname -s)
    cpus=$(nproc)
    # A bit under the machine's total, in MiB, as slurmd measures it.
    mem=$(( $(awk '/^MemTotal:/ { print $2 }' /proc/meminfo) / 1024 * 9 / 10 ))
    # Ports of their own, away from a Slurm this machine may run (6817, 6818) and from another
    # one-node Slurm started by this script.
    local port=$(( 20000 + ($$ % 10000) * 2 ))
    mkdir -p "$dir/state" "$dir/spool"
    cat >"$conf" <<EOF
ClusterName=local
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$(( port + 1 ))
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
AuthType=auth/munge
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    # munged: the package made its key; start it unless one already runs (then it is not ours).
    if ! { [ -f /run/munge/munged.pid ] && kill -0 "$(cat /run/munge/munged.pid)" 2>/dev/null; }; then
        install -d -o munge -g munge -m 0755 /run/munge
        if [ "$(id -u)" -eq 0 ]; then
            runuser -u munge -- munged
        else
            munged
        fi
        cp /run/munge/munged.pid "$dir/munged.pid"
    fi
    export SLURM_CONF=$conf
    slurmctld -D -f "$conf" >>"$dir/slurmctld.out" 2>&1 &
    slurmd -D -f "$conf" >>"$dir/slurmd.out" 2>&1 &
    for _ in $(seq 60); do
        if sinfo --noheader --states=idle --format=%N 2>/dev/null | grep -q .; then
            echo "export SLURM_CONF=$conf"
            return 0
        fi
        sleep 1
    done
    echo "the one-node Slurm did not come up within 60 s; see $dir/slurmctld.log and $dir/slurmd.log" >&2
    stop
    exit 1
}

stop() {
    for daemon in slurmd slurmctld munged; do
        local pidfile=$dir/$daemon.pid
        if [ -f "$pidfile" ]; then
            local pid
            pid=$(cat "$pidfile")
            kill "$pid" 2>/dev/null || true
            # Gone before the next start binds the same ports.
            for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
            rm -f "$pidfile"
        fi
    done
}

case $action in
    start) start ;;
    stop) stop ;;
    *) usage ;;
esac
