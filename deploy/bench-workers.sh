#!/usr/bin/env bash
# Measures several pmcd workers sharing one catalog against one worker alone (#20's target: the
# workers' wall time within 1.15x of the lone worker's CPU time divided by the cores).
#   deploy/bench-workers.sh BUILD_DIR MESH_DIR [FILES [WORKERS [DB]]]
# Copies the meshes of MESH_DIR (.off .obj .ply) into a scratch tree until it holds FILES files
# (default 200), then archives it twice with pmcd --once --threads 1 --no-draco-baseline: once by
# one worker (its wall and CPU time), once by WORKERS workers at once (default 3; their wall
# time). DB is the catalog of the second run: a SQLite file in the scratch directory by default,
# or a postgresql:// URI of an empty database. Prints the figures and the ratio.
set -euo pipefail
build="$(cd "$1" && pwd)"
meshes="$(cd "$2" && pwd)"
files="${3:-200}"
workers="${4:-3}"
db="${5:-}"
pmcd="$build/daemon/pmcd"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT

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

run_one() {  # label db store workers
    local label="$1" catalog="$2" store="$3" count="$4" start end
    start=$(date +%s.%N)
    local pids=()
    for ((w = 0; w < count; w++)); do
        PMC_WORKER_HOST="bench$w" "$pmcd" --watch "$scratch/tree" --db "$catalog" --store "$store" \
            --threads 1 --no-draco-baseline --once --settle-ms 0 >"$scratch/$label.$w.log" 2>&1 &
        pids+=("$!")
    done
    local status=0
    for p in "${pids[@]}"; do wait "$p" || status=1; done
    end=$(date +%s.%N)
    [ "$status" -eq 0 ] || { echo "bench-workers: a $label worker failed" >&2; tail -5 "$scratch/$label".*.log >&2; exit 1; }
    awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }'
}

cores=$(nproc)
# One worker, timed by the shell's times: user + system CPU of the child.
one_db="$scratch/one.sqlite"
TIMEFORMAT='%R %U %S'
read -r one_wall one_user one_sys < <( { time "$pmcd" --watch "$scratch/tree" --db "$one_db" \
    --store "$scratch/one-streams" --threads 1 --no-draco-baseline --once --settle-ms 0 \
    >"$scratch/one.log" 2>&1; } 2>&1 )
one_cpu=$(awk -v a="$one_user" -v b="$one_sys" 'BEGIN { printf "%.2f", a + b }')
many_db="${db:-$scratch/many.sqlite}"
many_wall=$(run_one many "$many_db" "$scratch/many-streams" "$workers")
archived=$(cat "$scratch"/many.*.log | grep -c 'archived copy' || true)
ideal=$(awk -v a="$one_cpu" -v c="$cores" 'BEGIN { printf "%.2f", a / c }')
ratio=$(awk -v a="$many_wall" -v b="$ideal" 'BEGIN { printf "%.3f", a / b }')
echo "files $files, cores $cores"
echo "one worker: wall ${one_wall} s, CPU ${one_cpu} s (user $one_user, system $one_sys)"
echo "$workers workers: wall ${many_wall} s, $archived archive lines (each file once: $files)"
echo "ratio: wall / (one worker's CPU / cores) = $many_wall / $ideal = $ratio"
