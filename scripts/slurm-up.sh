#!/usr/bin/env bash
# Bring up a one-node Slurm cluster on this machine from Debian's packages: munged, MariaDB,
# slurmdbd (accounting, which `sacct` and so the Snakemake executor plugin need), slurmctld
# and slurmd, all on localhost, the Slurm daemons as root, one partition. Idempotent: a second
# run finds what is already up and leaves it (a daemon whose config changed is restarted).
# Prints what it does. Config files go to /etc/slurm, rendered from scripts/slurm/*.in.
#
#   sudo scripts/slurm-up.sh            # then: sinfo; srun hostname
#   scripts/slurm-down.sh               # stops what this started
#
# Names (environment): ROBE_SLURM_CLUSTER (robe), ROBE_SLURM_PARTITION (local),
# ROBE_SLURM_ACCOUNT (robe). Debian 12 (bookworm, Slurm 22.05); needs no systemd.
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
TEMPLATES=$HERE/slurm
CLUSTER=${ROBE_SLURM_CLUSTER:-robe}
PARTITION=${ROBE_SLURM_PARTITION:-local}
ACCOUNT=${ROBE_SLURM_ACCOUNT:-robe}
DATABASE=slurm_acct_db
DBUSER=slurm
ETC=/etc/slurm
PACKAGES=(slurm-wlm slurmdbd munge mariadb-server)

NAME=slurm-up
# shellcheck source=scripts/slurm-lib.sh
source "$HERE/slurm-lib.sh"

[ "$(id -u)" = 0 ] || die "must run as root (it installs packages and starts daemons)"

wait_for() { # seconds description command...
    local seconds=$1 what=$2
    shift 2
    for _ in $(seq $((seconds * 2))); do
        "$@" >/dev/null 2>&1 && return 0
        sleep 0.5
    done
    die "timed out after ${seconds} s waiting for $what"
}

record_started() {
    mkdir -p "$STATE"
    grep -qx "$1" "$STATE/started" 2>/dev/null || echo "$1" >>"$STATE/started"
}

# Write $2 (rendered text) to $1 with mode $3 if it differs; succeed only if it changed.
install_if_changed() { # path content mode
    local tmp
    tmp=$(mktemp)
    printf '%s\n' "$2" >"$tmp"
    if [ -f "$1" ] && cmp -s "$tmp" "$1"; then
        rm -f "$tmp"
        say "$1 is up to date"
        return 1
    fi
    say "writing $1"
    install -m "$3" "$tmp" "$1"
    rm -f "$tmp"
}

# --- 1. packages ------------------------------------------------------------------------
missing=()
for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
    say "installing ${missing[*]} from Debian's archive"
    # Keep the packages' maintainer scripts from starting daemons: this script starts them.
    made_policy=0
    if [ ! -e /usr/sbin/policy-rc.d ]; then
        printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d
        chmod 755 /usr/sbin/policy-rc.d
        made_policy=1
    fi
    run apt-get update -q
    DEBIAN_FRONTEND=noninteractive run apt-get install -y -q --no-install-recommends "${missing[@]}"
    [ "$made_policy" = 0 ] || rm -f /usr/sbin/policy-rc.d
else
    say "packages installed: ${PACKAGES[*]} ($(dpkg-query -W -f='${Version}' slurm-wlm))"
fi

HOST=$(hostname -s)
getent hosts "$HOST" >/dev/null || die "host name $HOST does not resolve (add it to /etc/hosts)"

# --- 2. munge (authentication between Slurm's commands and daemons) -----------------------
if [ ! -s /etc/munge/munge.key ]; then
    say "creating the munge key"
    run mungekey --create --keyfile=/etc/munge/munge.key
    run chown munge:munge /etc/munge/munge.key
    run chmod 0400 /etc/munge/munge.key
fi
if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    say "munged is running"
else
    say "starting munged"
    run /etc/init.d/munge start
    record_started munge
    wait_for 20 munged sh -c 'munge -n | unmunge'
fi

# --- 3. MariaDB and the accounting database ------------------------------------------------
if mariadb-admin ping >/dev/null 2>&1; then
    say "MariaDB is running"
else
    say "starting MariaDB (listens on 127.0.0.1 only: Debian's default bind-address)"
    run /etc/init.d/mariadb start
    record_started mariadb
    wait_for 60 MariaDB mariadb-admin ping
fi
mkdir -p "$ETC"
DBPASS=""
if [ -f "$ETC/slurmdbd.conf" ]; then
    DBPASS=$(sed -n 's/^StoragePass=//p' "$ETC/slurmdbd.conf")
fi
if [ -z "$DBPASS" ]; then
    DBPASS=$(od -An -N16 -tx1 /dev/urandom | tr -d ' \n')
fi
say "database $DATABASE and its user '$DBUSER'@'localhost' (password in $ETC/slurmdbd.conf)"
printf '    $ mariadb -e "CREATE DATABASE IF NOT EXISTS %s; CREATE USER IF NOT EXISTS ...; GRANT ..."\n' \
    "$DATABASE"
mariadb <<SQL
CREATE DATABASE IF NOT EXISTS $DATABASE;
CREATE USER IF NOT EXISTS '$DBUSER'@'localhost' IDENTIFIED BY '$DBPASS';
ALTER USER '$DBUSER'@'localhost' IDENTIFIED BY '$DBPASS';
GRANT ALL ON $DATABASE.* TO '$DBUSER'@'localhost';
FLUSH PRIVILEGES;
SQL

# --- 4. config files ------------------------------------------------------------------------
# The node as slurmd sees it (CPUs, sockets, cores, threads), with 5% of its memory held
# back and the rest rounded down to 512 MB, so that a small drift in what the kernel reports
# neither drains the node nor changes slurm.conf.
NODE=$(slurmd -C | head -n 1 | sed 's/^NodeName=[^ ]* //')
MEMORY=$(sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' <<<"$NODE")
NODE=${NODE/RealMemory=$MEMORY/RealMemory=$((MEMORY * 95 / 100 / 512 * 512))}
render() {
    sed -e "s|@CLUSTER@|$CLUSTER|g" -e "s|@HOST@|$HOST|g" -e "s|@NODE@|$NODE|g" \
        -e "s|@PARTITION@|$PARTITION|g" -e "s|@DATABASE@|$DATABASE|g" \
        -e "s|@DBUSER@|$DBUSER|g" -e "s|@DBPASS@|$DBPASS|g" "$1"
}
slurm_conf_changed=0
dbd_conf_changed=0
install_if_changed "$ETC/slurm.conf" "$(render "$TEMPLATES/slurm.conf.in")" 0644 &&
    slurm_conf_changed=1
install_if_changed "$ETC/slurmdbd.conf" "$(render "$TEMPLATES/slurmdbd.conf.in")" 0600 &&
    dbd_conf_changed=1
install -d -m 0755 /var/lib/slurm/slurmctld /var/lib/slurm/slurmd /var/log/slurm

# --- 5. slurmdbd ---------------------------------------------------------------------------
if [ "$dbd_conf_changed" = 1 ]; then stop_daemon /run/slurmdbd.pid slurmdbd; fi
if pid=$(pid_of /run/slurmdbd.pid slurmdbd); then
    say "slurmdbd is running (pid $pid)"
else
    say "starting slurmdbd"
    run slurmdbd
    wait_for 60 "slurmdbd to answer sacctmgr" sacctmgr -n list cluster
fi

# --- 6. the cluster, its account and root's association, in the accounting database ---------
if sacctmgr -n -P list cluster format=cluster | grep -qx "$CLUSTER"; then
    say "cluster $CLUSTER is registered in accounting"
else
    run sacctmgr -i add cluster "$CLUSTER"
fi
if sacctmgr -n -P list account "$ACCOUNT" format=account | grep -qx "$ACCOUNT"; then
    say "account $ACCOUNT exists"
else
    run sacctmgr -i add account "$ACCOUNT" Cluster="$CLUSTER" Description="local test account" \
        Organization=local
fi
if sacctmgr -n -P list association cluster="$CLUSTER" account="$ACCOUNT" user=root \
    format=user | grep -qx root; then
    say "user root may use account $ACCOUNT"
else
    run sacctmgr -i add user root Account="$ACCOUNT" Cluster="$CLUSTER"
fi
if [ "$(sacctmgr -n -P list user root format=defaultaccount)" != "$ACCOUNT" ]; then
    run sacctmgr -i modify user root set DefaultAccount="$ACCOUNT"
fi

# --- 7. slurmctld and slurmd ---------------------------------------------------------------
if [ "$slurm_conf_changed" = 1 ]; then
    stop_daemon /run/slurmd.pid slurmd
    stop_daemon /run/slurmctld.pid slurmctld
fi
if pid=$(pid_of /run/slurmctld.pid slurmctld); then
    say "slurmctld is running (pid $pid)"
else
    say "starting slurmctld"
    run slurmctld
    wait_for 60 "slurmctld to answer" scontrol ping
fi
if pid=$(pid_of /run/slurmd.pid slurmd); then
    say "slurmd is running (pid $pid)"
else
    say "starting slurmd"
    run slurmd
fi

node_state() { sinfo -h -n "$HOST" -o %T 2>/dev/null | head -n 1; }
for _ in $(seq 60); do
    case "$(node_state)" in
    idle* | mixed* | allocated* | completing*) break ;;
    down* | drain*)
        say "node $HOST is $(node_state): resuming it"
        run scontrol update nodename="$HOST" state=resume || true
        ;;
    esac
    sleep 1
done
case "$(node_state)" in
idle* | mixed* | allocated* | completing*) ;;
*) die "node $HOST is '$(node_state)', not idle: see /var/log/slurm/slurmd.log" ;;
esac

# --- 8. a job through sbatch, its end seen by sacct (what the executor plugin relies on) -----
say "checking: one batch job, its COMPLETED state read back with sacct"
jobid=$(sbatch --parsable -p "$PARTITION" -A "$ACCOUNT" -t 1 --mem 10 -J slurm-up-check \
    -o /dev/null --wrap true)
printf '    $ sbatch ... --wrap true  -> job %s\n' "$jobid"
state=""
for _ in $(seq 60); do
    state=$(sacct -X -n -P -j "$jobid" -o State 2>/dev/null | head -n 1)
    [ "$state" = COMPLETED ] && break
    sleep 1
done
[ "$state" = COMPLETED ] || die "job $jobid is '$state' in sacct after 60 s, not COMPLETED"
printf '    $ sacct -X -n -P -j %s -o State  -> %s\n' "$jobid" "$state"

say "the cluster is up"
run sinfo
printf '\nSubmit with partition %s and account %s, e.g.\n' "$PARTITION" "$ACCOUNT"
printf '  snakemake --profile profiles/slurm --default-resources slurm_partition=%s slurm_account=%s ...\n' \
    "$PARTITION" "$ACCOUNT"
