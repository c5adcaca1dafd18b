#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for towerbench's Slurm tests and for trying the
# submitit_slurm launcher before a real cluster. Everything lives in one scratch folder DIR:
# config, state, spool, logs and the daemons' pids. Nothing in /etc is read or written.
#
#   scripts/slurm_cluster.sh up [DIR]       write the config, start the daemons, wait until the node is idle
#   scripts/slurm_cluster.sh down [DIR]     cancel every job, stop the daemons by their pids (the folder stays, with its logs)
#   scripts/slurm_cluster.sh status [DIR]   the daemons' pids and sinfo
#   scripts/slurm_cluster.sh env [DIR]      the line to source: export SLURM_CONF=DIR/etc/slurm.conf
#
# DIR defaults to $TOWERBENCH_SLURM_DIR or /tmp/towerbench-slurm. The daemons:
#   munged      authentication (its own key and socket in DIR/munge)
#   mariadbd    the accounting database, on 127.0.0.1 only
#   slurmdbd    accounting, so that `sacct` answers (submitit polls it for job states)
#   slurmctld   the controller;  slurmd  the one node: this host, with its real CPUs and memory
# Partitions: `debug` (default; its jobs can be preempted and are then requeued) and `urgent`
# (preempts `debug`), so that preemption can be tried. Ports: $TOWERBENCH_SLURM_PORT (default
# 16817) and the three after it. Every daemon runs as the calling user, which must be root
# (Slurm's daemons start jobs as their owners). `make slurm-deps` installs the packages.
set -euo pipefail

usage() { sed -n '5,9p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
CMD=${1:-}
DIR=${2:-${TOWERBENCH_SLURM_DIR:-/tmp/towerbench-slurm}}
[[ -n $CMD ]] || usage
mkdir -p "$DIR" && DIR=$(cd "$DIR" && pwd)
PORT=${TOWERBENCH_SLURM_PORT:-16817}
CLUSTER=towerbench
ETC=$DIR/etc RUN=$DIR/run LOG=$DIR/log
export SLURM_CONF=$ETC/slurm.conf
DAEMONS=(munged mariadbd slurmdbd slurmctld slurmd)  # start order; stopped in reverse

die() { echo "slurm_cluster: $*" >&2; exit 1; }

need() {  # every program the cluster needs, and the Debian package that has it
    local missing=() pkgs=() prog pkg
    for pair in munged:munge munge:munge mariadbd:mariadb-server mariadb-install-db:mariadb-server \
                mariadb:mariadb-client slurmdbd:slurmdbd slurmctld:slurmctld slurmd:slurmd \
                sinfo:slurm-client sacctmgr:slurm-client; do
        prog=${pair%%:*} pkg=${pair#*:}
        if ! command -v "$prog" >/dev/null 2>&1 && [[ ! -x /usr/sbin/$prog ]]; then
            missing+=("$prog"); [[ " ${pkgs[*]} " == *" $pkg "* ]] || pkgs+=("$pkg")
        fi
    done
    if ((${#missing[@]})); then
        die "not installed: ${missing[*]} (Debian packages: ${pkgs[*]}; as root: make slurm-deps)"
    fi
    [[ $(id -u) == 0 ]] || die "the daemons must run as root (Slurm starts each job as its owner); you are $(id -un)"
}

pid_of() { [[ -s $RUN/$1.pid ]] && cat "$RUN/$1.pid"; }
alive() { local p; p=$(pid_of "$1") && kill -0 "$p" 2>/dev/null; }

start() {  # start NAME CMD...: in its own session, in the foreground (so its pid is $!), output to its log
    local name=$1; shift
    setsid "$@" >>"$LOG/$name.out" 2>&1 </dev/null &
    echo $! >"$RUN/$name.pid"
}

wait_for() {  # wait_for DAEMON WHAT SECONDS CMD...: until CMD succeeds, while DAEMON runs
    local name=$1 what=$2 secs=$3 i why; shift 3
    why="did not come up within ${secs}s"
    for ((i = 0; i < secs * 5; i++)); do
        "$@" >/dev/null 2>&1 && return 0
        alive "$name" || { why="exited"; break; }
        sleep 0.2
    done
    echo "slurm_cluster: $what $why; the logs:" >&2
    tail -n 20 "$LOG"/* >&2 || true
    down_daemons
    exit 1
}

write_config() {
    local host node_line dbpass
    host=$(hostname -s)
    node_line=$(slurmd -C | head -n 1)  # this host's real CPUs, sockets, cores and memory
    [[ $node_line == NodeName=* ]] || die "slurmd -C did not describe this node: $node_line"
    dbpass=$(od -An -N12 -tx1 /dev/urandom | tr -d ' \n')
    mkdir -p "$ETC" "$RUN" "$LOG" "$DIR/munge" "$DIR/state" "$DIR/spool" "$DIR/db"
    chmod 755 "$DIR/munge"  # munged: its socket's folder must be searchable by all
    if [[ ! -s $DIR/munge/munge.key ]]; then
        dd if=/dev/urandom of="$DIR/munge/munge.key" bs=1024 count=1 status=none
    fi
    chmod 400 "$DIR/munge/munge.key"
    echo "$dbpass" >"$RUN/db.pass" && chmod 600 "$RUN/db.pass"
    cat >"$ETC/slurm.conf" <<EOF
# written by scripts/slurm_cluster.sh: a single-node cluster in $DIR
ClusterName=$CLUSTER
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
AuthType=auth/munge
# cred_expire: also how long a requeued job waits before it may start again (default 120 s)
AuthInfo=socket=$DIR/munge/munge.socket,cred_expire=10
CredType=cred/munge
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$RUN/slurmctld.own.pid
SlurmdPidFile=$RUN/slurmd.own.pid
SlurmctldLogFile=$LOG/slurmctld.log
SlurmdLogFile=$LOG/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
MailProg=/bin/true
# no cgroups in a container: track a job's processes by their parents
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=2
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
# accounting through slurmdbd: sacct answers, so submitit's polling gets real job states
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=localhost
AccountingStoragePort=$((PORT + 2))
AccountingStoragePass=$DIR/munge/munge.socket  # the munge socket for slurmdbd connections
JobCompType=jobcomp/none
# a job in 'debug' is preempted by one in 'urgent': it is stopped (SIGTERM, then SIGKILL after
# KillWait) and requeued, and starts again from its batch script when the CPUs are free
PreemptType=preempt/partition_prio
PreemptMode=REQUEUE
JobRequeue=1
KillWait=10
MinJobAge=60
$node_line
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP PriorityTier=1 PreemptMode=REQUEUE
PartitionName=urgent Nodes=ALL MaxTime=INFINITE State=UP PriorityTier=2 PreemptMode=OFF
EOF
    cat >"$ETC/slurmdbd.conf" <<EOF
# written by scripts/slurm_cluster.sh
AuthType=auth/munge
AuthInfo=socket=$DIR/munge/munge.socket
DbdHost=localhost
DbdPort=$((PORT + 2))
SlurmUser=root
PidFile=$RUN/slurmdbd.own.pid
LogFile=$LOG/slurmdbd.log
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=$((PORT + 3))
StorageUser=slurm
StoragePass=$dbpass
StorageLoc=slurm_acct_db
EOF
    chmod 600 "$ETC/slurmdbd.conf"
}

sql() { mariadb --no-defaults --socket="$DIR/db/mysql.sock" -u root "$@"; }

up() {
    need
    if alive slurmctld && alive slurmd; then
        echo "slurm_cluster: already up in $DIR"
        env_line
        return 0
    fi
    down_daemons quiet
    local p
    for p in "$PORT" $((PORT + 1)) $((PORT + 2)) $((PORT + 3)); do
        if (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then
            die "port $p is in use (another cluster? scripts/slurm_cluster.sh down DIR); or set TOWERBENCH_SLURM_PORT"
        fi
    done
    rm -rf "$DIR/state" "$DIR/spool" "$DIR/db" "$LOG"  # a fresh cluster: no jobs nor accounting of an earlier one
    write_config
    start munged munged --foreground --force --key-file="$DIR/munge/munge.key" \
        --socket="$DIR/munge/munge.socket" --pid-file="$RUN/munged.own.pid" \
        --log-file="$LOG/munged.log" --seed-file="$DIR/munge/munged.seed"
    wait_for munged munged 20 sh -c "munge -S '$DIR/munge/munge.socket' -n | unmunge -S '$DIR/munge/munge.socket'"

    if [[ ! -d $DIR/db/data/mysql ]]; then
        mariadb-install-db --no-defaults --user=root --datadir="$DIR/db/data" --skip-test-db \
            --auth-root-authentication-method=socket >"$LOG/mariadb-install.out" 2>&1 ||
            { cat "$LOG/mariadb-install.out" >&2; die "mariadb-install-db failed"; }
    fi
    start mariadbd mariadbd --no-defaults --user=root --datadir="$DIR/db/data" --socket="$DIR/db/mysql.sock" \
        --port=$((PORT + 3)) --bind-address=127.0.0.1 --pid-file="$RUN/mariadbd.own.pid" \
        --log-error="$LOG/mariadbd.log" --innodb-buffer-pool-size=64M
    wait_for mariadbd mariadbd 60 sql -e "SELECT 1"
    local pass; pass=$(cat "$RUN/db.pass")
    sql -e "CREATE USER IF NOT EXISTS 'slurm'@'127.0.0.1'; ALTER USER 'slurm'@'127.0.0.1' IDENTIFIED BY '$pass';
            GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1'; FLUSH PRIVILEGES;"

    start slurmdbd slurmdbd -D  # reads slurmdbd.conf beside $SLURM_CONF
    wait_for slurmdbd slurmdbd 60 sacctmgr -n list cluster
    sacctmgr -i add cluster "$CLUSTER" >/dev/null 2>&1 || true
    start slurmctld slurmctld -D -i -f "$ETC/slurm.conf"
    wait_for slurmctld slurmctld 60 scontrol ping
    start slurmd slurmd -D -f "$ETC/slurm.conf"
    wait_for slurmd "the node (idle in sinfo)" 60 sh -c '[ "$(sinfo -h -N -o %T | sort -u)" = idle ]'
    echo "slurm_cluster: up in $DIR: cluster $CLUSTER, node $(hostname -s), partitions debug (default) and urgent"
    env_line
}

down_daemons() {
    local quiet=${1:-} i name p
    if alive slurmctld; then
        scancel --full --quiet --cluster="$CLUSTER" -u "$(id -un)" 2>/dev/null || true
    fi
    for ((i = ${#DAEMONS[@]} - 1; i >= 0; i--)); do
        name=${DAEMONS[i]}
        p=$(pid_of "$name") || continue
        if kill -0 "$p" 2>/dev/null; then
            kill -TERM "$p" 2>/dev/null || true
            for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.2; done
            kill -0 "$p" 2>/dev/null && { kill -KILL "$p" 2>/dev/null || true; }
            [[ -n $quiet ]] || echo "slurm_cluster: stopped $name (pid $p)"
        fi
        rm -f "$RUN/$name.pid"
    done
}

down() {
    [[ -d $RUN ]] || { echo "slurm_cluster: nothing runs from $DIR"; return 0; }
    down_daemons
    echo "slurm_cluster: down; logs kept in $LOG"
}

status() {
    local name p rc=0
    for name in "${DAEMONS[@]}"; do
        if alive "$name"; then p=$(pid_of "$name"); echo "$name: running (pid $p)"; else echo "$name: not running"; rc=1; fi
    done
    ((rc)) || sinfo
    return $rc
}

env_line() { echo "export SLURM_CONF=$SLURM_CONF"; }

case $CMD in
    up) up ;;
    down) down ;;
    status) status ;;
    env) env_line ;;
    *) usage ;;
esac
