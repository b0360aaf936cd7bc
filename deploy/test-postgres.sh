#!/usr/bin/env bash
# A throwaway PostgreSQL server for the tests (the storage suite's PostgreSQL instances).
#   test-postgres.sh start DIR   initdb's a cluster in DIR/data, starts it with its Unix socket in
#                                DIR (no TCP), and prints the base URI to export as
#                                $PMC_TEST_POSTGRES.
#   test-postgres.sh stop DIR    stops it and removes DIR.
# The server trusts every local connection as user pmc and runs with fsync off: it holds test
# data only. PostgreSQL refuses to run as root, so as root the cluster belongs to a system user,
# pmc-test (created when missing); DIR's parents must then be enterable by that user (/tmp is).
# Debian's server binaries: the newest /usr/lib/postgresql/*/bin, or $PMC_POSTGRES_BIN.
set -euo pipefail

usage() {
    echo "usage: $0 start DIR | stop DIR" >&2
    exit 2
}
[ $# -eq 2 ] || usage
command="$1"
dir="$2"

bin="${PMC_POSTGRES_BIN:-$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)}"
if [ ! -x "$bin/initdb" ] || [ ! -x "$bin/pg_ctl" ]; then
    echo "test-postgres: no PostgreSQL server binaries in '${bin}' (apt-get install postgresql," \
         "or set PMC_POSTGRES_BIN)" >&2
    exit 1
fi

owner=pmc-test
as_owner() {
    if [ "$(id -u)" -eq 0 ]; then
        runuser -u "$owner" -- "$@"
    else
        "$@"
    fi
}

case "$command" in
start)
    mkdir -p "$dir"
    dir="$(cd "$dir" && pwd)"
    if [ -e "$dir/data" ]; then
        echo "test-postgres: $dir/data exists already (stop it first)" >&2
        exit 1
    fi
    # The socket path must fit in sun_path (107 bytes).
    if [ "${#dir}" -gt 80 ]; then
        echo "test-postgres: $dir is too long for a Unix socket path; use a shorter DIR" >&2
        exit 1
    fi
    if [ "$(id -u)" -eq 0 ]; then
        id -u "$owner" >/dev/null 2>&1 ||
            useradd --system --no-create-home --home-dir /nonexistent \
                    --shell /usr/sbin/nologin "$owner"
        chown "$owner:" "$dir"
    fi
    if ! as_owner "$bin/initdb" -D "$dir/data" -U pmc --auth=trust --encoding=UTF8 \
            --locale=C --no-instructions >"$dir/initdb.log" 2>&1; then
        cat "$dir/initdb.log" >&2
        exit 1
    fi
    if ! as_owner "$bin/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w -t 60 \
            -o "-c listen_addresses='' -c unix_socket_directories='$dir' -c fsync=off \
                -c synchronous_commit=off -c full_page_writes=off" start >/dev/null; then
        cat "$dir/server.log" >&2 || true
        exit 1
    fi
    echo "postgresql://pmc@/postgres?host=$dir"
    ;;
stop)
    if [ -d "$dir/data" ]; then
        as_owner "$bin/pg_ctl" -D "$dir/data" -m fast -w stop >/dev/null || true
    fi
    rm -rf "$dir"
    ;;
*)
    usage
    ;;
esac
