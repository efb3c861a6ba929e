#!/usr/bin/env bash
# A throw-away single-node SLURM cluster on this machine (for CI and for trying the
# `workflow/profiles/slurm` profile; its pitfalls are in the README, "On a cluster"):
#   scripts/slurm_cluster.sh start    install (only if missing), start munged, slurmctld, slurmd,
#                                     wait until the node is idle, srun smoke test
#   scripts/slurm_cluster.sh stop     scancel every job, then SIGTERM exactly the daemons' PIDs
#                                     (from their pid files, never by name), wait for them to exit,
#                                     and remove the slurm.conf it wrote
#   scripts/slurm_cluster.sh status   daemons, node state and queue
# Needs root (apt-get, /etc/slurm, /run). Debian 12: slurm 22.05, munge 0.5.15.
# Exit codes: 0 ok, 1 failure, 2 usage, 3 SLURM cannot be installed here (not root, no apt-get).
# It writes /etc/slurm/slurm.conf, and refuses to overwrite a slurm.conf it did not write.
set -euo pipefail

PKGS=(slurmctld slurmd slurm-client munge)
CONF=/etc/slurm/slurm.conf
MARK="# written by scripts/slurm_cluster.sh (single-node CI cluster)"
MUNGE_PID=/run/munge/munged.pid
CTLD_PID=/run/slurmctld.pid
SLURMD_PID=/run/slurmd.pid
LOGDIR=/var/log/slurm
WAIT_S=${SLURM_CLUSTER_WAIT_S:-30}   # bound for each wait while starting
STOP_WAIT_S=30                       # bound for each wait while stopping

say() { echo "slurm_cluster: $*"; }
die() { echo "slurm_cluster: $1" >&2; exit "${2:-1}"; }

# PID from a pid file, if that process is alive and is the expected program.
live_pid() {  # live_pid <pidfile> <comm>
    local pid
    [[ -r $1 ]] || return 1
    pid=$(tr -dc 0-9 <"$1")
    [[ -n $pid ]] && kill -0 "$pid" 2>/dev/null || return 1
    [[ $(cat "/proc/$pid/comm" 2>/dev/null) == "$2" ]] || return 1
    echo "$pid"
}

# Wait (bounded) until a just-launched daemon has written its pid file: only then can a
# failed start, or `stop`, find it by PID.
wait_pid() {  # wait_pid <pidfile> <comm>
    local t
    for ((t = 0; t < WAIT_S * 10; t++)); do
        live_pid "$1" "$2" >/dev/null && return 0
        sleep 0.1
    done
    live_pid "$1" "$2" >/dev/null || die "$2 did not start (no live process in $1); see $LOGDIR/ or /var/log/munge/."
}

need_root() {
    ((EUID == 0)) || die "must run as root to $1 SLURM (apt-get, /etc/slurm, /run); not root (uid $EUID)." 3
}

install_if_missing() {
    local missing=() p
    for p in "${PKGS[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
    done
    ((${#missing[@]})) || return 0
    command -v apt-get >/dev/null || die "cannot install ${missing[*]}: apt-get is not available on this machine." 3
    say "installing ${missing[*]} (apt-get, --no-install-recommends)"
    local log
    log=$(mktemp)
    if ! { apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"; } >"$log" 2>&1; then
        tail -n 20 "$log" >&2
        die "apt-get failed; full log in $log."
    fi
    rm -f "$log"
}

write_conf() {
    local h n mem
    h=$(hostname -s)
    n=$(nproc)
    mem=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' | head -n1)
    [[ -n $mem ]] || die "could not read RealMemory from 'slurmd -C'."
    if [[ -s $CONF ]] && ! grep -qxF "$MARK" "$CONF"; then
        die "$CONF exists and was not written by this script; refusing to overwrite it (move it away first)."
    fi
    mkdir -p /etc/slurm
    cat >"$CONF" <<EOF
$MARK
ClusterName=ci
SlurmctldHost=${h}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
MailProg=/bin/true
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=$CTLD_PID
SlurmdPidFile=$SLURMD_PID
SlurmctldLogFile=$LOGDIR/slurmctld.log
SlurmdLogFile=$LOGDIR/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
# Keep at 300 s: the Snakemake plugin's squeue status mode needs finished jobs to stay
# visible longer than its longest poll gap (180 s), else it falls back to sacct and hangs.
MinJobAge=300
NodeName=${h} NodeAddr=127.0.0.1 CPUs=${n} RealMemory=${mem} State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
    say "wrote $CONF (node $h, CPUs=$n, RealMemory=$mem MB)"
}

# Stop by PID: cancel every job, then SIGTERM each daemon from its pid file and wait.
stop_cluster() {
    local pid f comm t
    if live_pid "$CTLD_PID" slurmctld >/dev/null; then
        local jobs
        jobs=$(squeue -h -o %i 2>/dev/null || true)
        if [[ -n $jobs ]]; then
            # shellcheck disable=SC2086
            scancel $jobs 2>/dev/null || true
            # wait (bounded) until no job is still pending/running/completing
            for ((t = 0; t < STOP_WAIT_S * 5; t++)); do
                [[ -z $(squeue -h -t PENDING,RUNNING,CONFIGURING,COMPLETING,SUSPENDED -o %i 2>/dev/null) ]] && break
                sleep 0.2
            done
        fi
    fi
    for f in "$SLURMD_PID:slurmd" "$CTLD_PID:slurmctld" "$MUNGE_PID:munged"; do
        comm=${f#*:} f=${f%%:*}
        pid=$(live_pid "$f" "$comm") || { rm -f "$f"; continue; }
        kill -TERM "$pid" 2>/dev/null || true
        for ((t = 0; t < STOP_WAIT_S * 10; t++)); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.1
        done
        if kill -0 "$pid" 2>/dev/null; then
            say "$comm (pid $pid) did not exit within ${STOP_WAIT_S} s of SIGTERM; sending SIGKILL to pid $pid"
            kill -KILL "$pid" 2>/dev/null || true
            sleep 0.5
        fi
        kill -0 "$pid" 2>/dev/null && die "$comm (pid $pid) is still running."
        rm -f "$f"
        say "stopped $comm (pid $pid)"
    done
    # Remove the slurm.conf this script wrote: with it and no slurmctld, every `scontrol show
    # config` waits ~9 s for the absent controller, and Snakemake's SLURM plugin runs that
    # command each time Snakemake starts, for any executor (a local dry run: 3 s -> 12 s).
    if [[ -f $CONF ]] && grep -qxF "$MARK" "$CONF"; then
        rm -f "$CONF"
        say "removed $CONF (start writes it again)"
    fi
}

start_cluster() {
    need_root start
    install_if_missing
    if live_pid "$CTLD_PID" slurmctld >/dev/null && live_pid "$SLURMD_PID" slurmd >/dev/null; then
        say "already running (slurmctld pid $(live_pid "$CTLD_PID" slurmctld), slurmd pid $(live_pid "$SLURMD_PID" slurmd))"
        return 0
    fi
    # From here on, a failure stops whatever this run started (by PID) before exiting.
    trap 'rc=$?; trap - EXIT; if ((rc)); then
            echo "slurm_cluster: start failed (exit $rc); last log lines:" >&2
            tail -n 5 "$LOGDIR"/slurmctld.log "$LOGDIR"/slurmd.log >&2 2>/dev/null || true
            stop_cluster >&2 || true; fi; exit $rc' EXIT
    local t0=$EPOCHREALTIME t

    # munge: key, runtime dir, daemon (as the munge user), self-test
    if [[ ! -s /etc/munge/munge.key ]]; then
        mungekey --create --keyfile /etc/munge/munge.key
    fi
    chown munge:munge /etc/munge/munge.key
    chmod 0400 /etc/munge/munge.key
    install -d -o munge -g munge -m 0755 /run/munge
    if ! live_pid "$MUNGE_PID" munged >/dev/null; then
        rm -f "$MUNGE_PID"
        runuser -u munge -- /usr/sbin/munged
        wait_pid "$MUNGE_PID" munged
    fi
    for ((t = 0; t < WAIT_S * 10; t++)); do
        munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
        sleep 0.1
    done
    munge -n | unmunge >/dev/null || die "munge self-test (munge -n | unmunge) failed."

    # slurm: config, state dirs, controller (clean state) then node daemon
    write_conf
    mkdir -p /var/spool/slurmctld /var/spool/slurmd "$LOGDIR"
    live_pid "$CTLD_PID" slurmctld >/dev/null || { rm -f "$CTLD_PID"; slurmctld -c; wait_pid "$CTLD_PID" slurmctld; }
    live_pid "$SLURMD_PID" slurmd >/dev/null || { rm -f "$SLURMD_PID"; slurmd; wait_pid "$SLURMD_PID" slurmd; }

    local state=""
    for ((t = 0; t < WAIT_S * 10; t++)); do
        state=$(sinfo -h -o %T 2>/dev/null | head -n1 || true)
        [[ $state == idle ]] && break
        sleep 0.1
    done
    [[ $state == idle ]] || die "node did not become idle within ${WAIT_S} s (state: '${state:-none}'; reason: $(sinfo -h -o %E 2>/dev/null))."
    local out
    out=$(timeout 60 srun -t 1 hostname) || die "srun smoke test failed."
    [[ -n $out ]] || die "srun smoke test printed nothing."
    trap - EXIT
    awk -v t0="$t0" -v t1="$EPOCHREALTIME" -v c="$(live_pid "$CTLD_PID" slurmctld)" -v d="$(live_pid "$SLURMD_PID" slurmd)" \
        -v m="$(live_pid "$MUNGE_PID" munged)" -v o="$out" \
        'BEGIN { printf "slurm_cluster: up in %.1f s (munged %s, slurmctld %s, slurmd %s); srun -> %s\n", t1 - t0, m, c, d, o }'
}

status_cluster() {
    local f comm pid rc=0
    for f in "$MUNGE_PID:munged" "$CTLD_PID:slurmctld" "$SLURMD_PID:slurmd"; do
        comm=${f#*:} f=${f%%:*}
        if pid=$(live_pid "$f" "$comm"); then echo "$comm: running (pid $pid)"; else echo "$comm: not running"; rc=1; fi
    done
    if ((rc == 0)); then
        sinfo
        squeue
    fi
    return $rc
}

case ${1:-} in
start) start_cluster ;;
stop)
    need_root stop
    stop_cluster
    ;;
status) status_cluster ;;
*) die "usage: $0 start|stop|status" 2 ;;
esac
