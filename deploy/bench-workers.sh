#!/usr/bin/env bash
# Measures several pmcd workers sharing one catalog against one worker alone (#20's target: the
# workers' wall time within 1.15x of the lone worker's CPU time divided by the cores).
#   deploy/bench-workers.sh BUILD_DIR MESH_DIR [FILES [WORKERS [DB]]]
# Copies the meshes of MESH_DIR (.off .obj .ply) into a scratch tree until it holds FILES files
# (default 200), then archives it in rounds ($PMC_BENCH_ROUNDS, default 3) with pmcd --once
# --threads 1 --no-draco-baseline: by one worker, then by WORKERS workers at once (default 3).
# Each round prints both runs' wall and CPU times and two ratios: the group's wall time to the
# lone worker's CPU time over the cores (the target), and to the group's own CPU time over the
# cores. DB is the group's catalog: a SQLite file in the scratch directory by default, or a
# postgresql:// URI of an empty database (one round only). $PMC_BENCH_KEEP keeps the scratch
# directory and its logs.
set -euo pipefail
build="$(cd "$1" && pwd)"
meshes="$(cd "$2" && pwd)"
files="${3:-200}"
workers="${4:-3}"
db="${5:-}"
pmcd="$build/daemon/pmcd"
scratch="$(mktemp -d)"
trap "[ -n \"${PMC_BENCH_KEEP:-}\" ] || rm -rf \"$scratch\"" EXIT

mapfile -t sources < <(find "$meshes" -maxdepth 1 -type f \( -iname '*.off' -o -iname '*.obj' -o -iname '*.ply' \) | sort)
[ "${#sources[@]}" -gt 0 ] || { echo "bench-workers: no mesh in $meshes" >&2; exit 1; }
n=0
while [ "$n" -lt "$files" ]; do
    for f in "${sources[@]}"; do
        [ "$n" -lt "$files" ] || break
        dir="$scratch/tree/copy$((n / ${#sources[@]}))"
        mkdir -p "$dir"
        cp "$f" "$dir/"
        n=$((n + 1))
    done
done

# One run of `count` workers at once on catalog `db` with a store of their own; prints "wall cpu"
# in seconds, cpu being the sum of the workers' user and system time (bash's `time` of each).
run_workers() {  # label db count
    local label="$1" catalog="$2" count="$3" start end
    start=$(date +%s.%N)
    local pids=()
    for ((w = 0; w < count; w++)); do
        PMC_WORKER_HOST="bench$w" LOG="$scratch/$label.$w.log" bash -c \
            'TIMEFORMAT="%U %S"; { time "$@" >"$LOG" 2>&1; } 2>"$LOG.time"' _ \
            "$pmcd" --watch "$scratch/tree" --db "$catalog" --store "$scratch/$label-streams" \
            --threads 1 --no-draco-baseline --once --settle-ms 0 &
        pids+=("$!")
    done
    local status=0
    # Exit status 2 is "done, some meshes failed" (a corpus may hold bad files on purpose).
    for p in "${pids[@]}"; do
        wait "$p" && continue
        [ "$?" -eq 2 ] || status=1
    done
    end=$(date +%s.%N)
    if [ "$status" -ne 0 ]; then
        echo "bench-workers: a $label worker failed" >&2
        tail -n 5 "$scratch/$label".*.log >&2
        exit 1
    fi
    local cpu
    cpu=$(cat "$scratch/$label".*.log.time | awk '{ cpu += $1 + $2 } END { printf "%.2f", cpu }')
    awk -v a="$start" -v b="$end" -v c="$cpu" 'BEGIN { printf "%.2f %s\n", b - a, c }'
}

# This machine's speed drifts between runs (a shared host): the lone worker and the group are
# run in turns, ROUNDS times ($PMC_BENCH_ROUNDS, default 3), each ratio from neighbouring runs.
cores=$(nproc)
rounds="${PMC_BENCH_ROUNDS:-3}"
echo "files $files, cores $cores, $workers workers against one, $rounds rounds"
for ((r = 1; r <= rounds; r++)); do
    if [ -n "$db" ] && [ "$r" -gt 1 ]; then
        echo "bench-workers: a catalog URI serves one round only (it must start empty)" >&2
        break
    fi
    read -r one_wall one_cpu < <(run_workers one$r "$scratch/one$r.sqlite" 1)
    many_db="${db:-$scratch/many$r.sqlite}"
    read -r many_wall many_cpu < <(run_workers many$r "$many_db" "$workers")
    lines=$(cat "$scratch"/many$r.*.log | grep -c -E '\] (archived|failed) ' || true)
    awk -v r="$r" -v ow="$one_wall" -v oc="$one_cpu" -v mw="$many_wall" -v mc="$many_cpu" \
        -v c="$cores" -v n="$lines" -v f="$files" 'BEGIN {
        printf "round %d: one worker wall %.2f s, CPU %.2f s; group wall %.2f s, CPU %.2f s, %d of %d files archived or failed once\n", r, ow, oc, mw, mc, n, f
        printf "round %d: group wall / (one worker CPU / cores) = %.3f; group wall / (group CPU / cores) = %.3f\n", r, mw / (oc / c), mw / (mc / c) }'
done
