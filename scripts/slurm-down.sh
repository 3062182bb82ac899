#!/usr/bin/env bash
# Stop the one-node Slurm cluster of scripts/slurm-up.sh: cancel what is still queued or
# running, stop slurmd, slurmctld and slurmdbd, then munged and MariaDB if slurm-up.sh was
# the one that started them. Idempotent; prints what it does. Keeps the packages, /etc/slurm,
# the job state and the accounting database, so slurm-up.sh brings the same cluster back.
set -euo pipefail

NAME=slurm-down
# shellcheck source=scripts/slurm-lib.sh
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/slurm-lib.sh"

[ "$(id -u)" = 0 ] || die "must run as root"

if pid_of /run/slurmctld.pid slurmctld >/dev/null; then
    jobs=$(squeue -h -o %i 2>/dev/null | tr '\n' ' ')
    if [ -n "${jobs// /}" ]; then
        say "cancelling jobs still queued or running: $jobs"
        # shellcheck disable=SC2086
        run scancel $jobs
        for _ in $(seq 60); do
            [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
            sleep 0.5
        done
    fi
fi
stop_daemon /run/slurmd.pid slurmd
stop_daemon /run/slurmctld.pid slurmctld
stop_daemon /run/slurmdbd.pid slurmdbd

started=$(cat "$STATE/started" 2>/dev/null || true)
if grep -qx mariadb <<<"$started"; then
    say "stopping MariaDB (slurm-up.sh started it)"
    run /etc/init.d/mariadb stop
fi
if grep -qx munge <<<"$started"; then
    say "stopping munged (slurm-up.sh started it)"
    run /etc/init.d/munge stop
fi
for service in mariadb munge; do
    grep -qx "$service" <<<"$started" || say "$service: not started by slurm-up.sh, left as it is"
done
rm -f "$STATE/started"
say "the cluster is down"
