#!/usr/bin/env bash
# pmc-get's latency from a catalog of thousands of meshes (issue 5's "answers in milliseconds").
#
#   storage/bench/pmc_get_latency.sh BUILD_DIR [ROWS] [RUNS]
#
# Archives the sample meshes (pmc sample + pmc add), then fills the catalog to ROWS entries
# (default 3000) by copying those rows under bulk/NNNNN/<name>, all pointing at the same
# content-addressed streams, and times RUNS (default 200) pmc-get processes end to end (process
# start, catalog open, lookup, prefix read, decode, OFF written to /dev/null) for an exact name
# and for a unique suffix. Needs sqlite3 (the shell) for the fill. Use a Release build for the
# figure; a sanitizer build measures the sanitizer.
set -euo pipefail

build=${1:?usage: $0 BUILD_DIR [ROWS] [RUNS]}
rows=${2:-3000}
runs=${3:-200}
pmc=$build/cli/pmc
pmc_get=$build/cli/pmc-get
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
db=$work/catalog.sqlite

"$pmc" sample "$work/src" >/dev/null
"$pmc" add --db "$db" --store "$work/streams" --root "$work/src" "$work"/src/* >/dev/null
real=$(sqlite3 "$db" "SELECT count(*) FROM meshes")
copies=$(( (rows + real - 1) / real ))

sqlite3 "$db" <<SQL
BEGIN;
WITH RECURSIVE copy(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM copy WHERE i < $copies)
INSERT INTO meshes (name, source_path, source_size, source_mtime_ns, content_hash, input_format,
                    vertices, faces, degree_histogram, encoder_options, status, error,
                    stream_location, stream_bytes, draco_bytes, encode_seconds, total_seconds,
                    updated_at, draco_encode_seconds, draco_decode_seconds, stream_source_size)
SELECT printf('bulk/%05d/%s', copy.i, m.name), m.source_path, m.source_size, m.source_mtime_ns,
       m.content_hash, m.input_format, m.vertices, m.faces, m.degree_histogram,
       m.encoder_options, m.status, m.error, m.stream_location, m.stream_bytes, m.draco_bytes,
       m.encode_seconds, m.total_seconds, m.updated_at, m.draco_encode_seconds,
       m.draco_decode_seconds, m.stream_source_size
FROM meshes m, copy WHERE m.name NOT LIKE 'bulk/%';
INSERT INTO lods (mesh_id, lod_index, byte_end, vertices, faces)
SELECT c.id, l.lod_index, l.byte_end, l.vertices, l.faces
FROM meshes c JOIN meshes o ON o.name = substr(c.name, 12) JOIN lods l ON l.mesh_id = o.id
WHERE c.name LIKE 'bulk/%';
COMMIT;
SQL
total=$(sqlite3 "$db" "SELECT count(*) FROM meshes")
lods=$(sqlite3 "$db" "SELECT count(*) FROM lods")
middle=$(printf 'bulk/%05d/torus' $(( (copies + 1) / 2 )))
budget=$(sqlite3 "$db" "SELECT byte_end FROM lods JOIN meshes ON id = mesh_id
                         WHERE name = 'torus' ORDER BY lod_index DESC LIMIT 1 OFFSET 1")

# Milliseconds per run: median, 95th percentile, mean, max.
time_runs() {
    local samples=$work/samples inside=$work/inside
    : >"$samples"
    : >"$inside"
    for _ in $(seq "$runs"); do
        local start end
        start=$(date +%s%N)
        "$@" >/dev/null 2>"$work/stderr"
        end=$(date +%s%N)
        echo $(( end - start )) >>"$samples"
        # pmc-get's own figure: from after argument parsing to the mesh written.
        sed -n 's/.* in \([0-9.]*\) ms$/\1/p' "$work/stderr" >>"$inside"
    done
    summarize "process" 1e6 <"$samples"
    if [[ -s $inside ]]; then
        summarize "in-process" 1 <"$inside"
    fi
}

summarize() {
    sort -g | awk -v label="$1" -v scale="$2" '
        { t[NR] = $1 / scale; sum += t[NR] }
        END { printf "  %-10s median %.2f ms, p95 %.2f ms, mean %.2f ms, max %.2f ms (%d runs)\n",
                     label, t[int((NR + 1) / 2)], t[int(NR * 0.95)], sum / NR, t[NR], NR }'
}

echo "catalog: $total entries, $lods LOD rows ($db)"
echo "pmc-get $middle --max-bytes $budget:"
time_runs "$pmc_get" "$middle" --max-bytes "$budget" --db "$db" -o -
cat "$work/stderr"
suffix=${middle#bulk/}
echo "pmc-get $suffix (unique suffix) --max-bytes $budget:"
time_runs "$pmc_get" "$suffix" --max-bytes "$budget" --db "$db" -o -
echo "for scale, a process that does nothing (/bin/true):"
time_runs /bin/true
