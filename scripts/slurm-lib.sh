# Shell helpers shared by slurm-up.sh and slurm-down.sh (sourced; set NAME first).
# shellcheck shell=bash

STATE=/run/robe-slurm # one line per service slurm-up.sh started, for slurm-down.sh

say() { printf '==> %s\n' "$*"; }
run() {
    printf '    $ %s\n' "$*"
    "$@"
}
die() {
    printf '%s: error: %s\n' "$NAME" "$*" >&2
    exit 1
}

# The process whose pid a daemon's pidfile names, if that process is alive and is that daemon.
pid_of() { # pidfile name
    local pid
    [ -s "$1" ] || return 1
    pid=$(cat "$1")
    [ -r "/proc/$pid/comm" ] && [ "$(cat "/proc/$pid/comm")" = "$2" ] || return 1
    echo "$pid"
}

stop_daemon() { # pidfile name
    local pid
    if ! pid=$(pid_of "$1" "$2"); then
        say "$2 is not running"
        return 0
    fi
    say "stopping $2 (pid $pid)"
    run kill -TERM "$pid"
    for _ in $(seq 60); do
        kill -0 "$pid" 2>/dev/null || return 0
        sleep 0.5
    done
    die "$2 (pid $pid) did not stop within 30 s"
}
