#!/usr/bin/env bash
# Catalog size per mesh and name lookup time at scale (docs/scaling.md).
#   deploy/bench-catalog.sh BUILD_DIR MESH_FILE COUNT [postgresql://URI-of-an-empty-database]
# Archives MESH_FILE with pmc add (a real entry), then copies its row COUNT times with new names
# (campaign/siteNNN/scanNNNNNN) and 30 LOD rows each, in SQL, into a SQLite catalog in a scratch
# directory, or into the PostgreSQL database given. Prints the catalog's bytes per mesh, then
# pmc-get's time for an exact name and for a suffix of one (median of 5).
set -euo pipefail
build="$(cd "$1" && pwd)"
mesh="$2"
count="$3"
uri="${4:-}"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
db="${uri:-$scratch/catalog.sqlite}"
"$build/cli/pmc" add --db "$db" --store "$scratch/streams" --no-draco-baseline --root "$(dirname "$mesh")" "$mesh" >/dev/null
name="$(basename "${mesh%.*}")"

# Both dialects accept these statements (generate_series is PostgreSQL's, the CTE SQLite's).
columns="name, source_path, source_size, source_mtime_ns, content_hash, input_format, vertices, faces, degree_histogram, encoder_options, status, error, stream_location, stream_bytes, draco_bytes, encode_seconds, total_seconds, updated_at, draco_encode_seconds, draco_decode_seconds, stream_source_size, not_kept"
copy="SELECT 'campaign/site' || (i / 1000) || '/scan' || i, '/mnt/meshes/campaign/site' || (i / 1000) || '/scan' || i || '.ply', source_size, source_mtime_ns, content_hash, input_format, vertices, faces, degree_histogram, encoder_options, status, error, stream_location, stream_bytes, draco_bytes, encode_seconds, total_seconds, updated_at, draco_encode_seconds, draco_decode_seconds, stream_source_size, not_kept FROM meshes, n WHERE meshes.name = '$name'"
lods="INSERT INTO lods (mesh_id, lod_index, byte_end, vertices, faces, rms, hausdorff) SELECT m.id, k, 90 + k * 800, 3 + k * 300, 2 + k * 600, 0.27 / (k + 1), 0.47 / (k + 1) FROM meshes m, l WHERE m.name LIKE 'campaign/%'"
if [ -n "$uri" ]; then
    psql -q -v ON_ERROR_STOP=1 "$uri" <<SQL
INSERT INTO meshes ($columns) $(echo "$copy" | sed 's/FROM meshes, n/FROM meshes, generate_series(1, '"$count"') AS n(i)/');
$(echo "$lods" | sed 's/FROM meshes m, l/FROM meshes m, generate_series(0, 29) AS l(k)/');
VACUUM ANALYZE;
SQL
    bytes=$(psql -At "$uri" -c "SELECT pg_database_size(current_database())")
else
    sqlite3 "$db" <<SQL
WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < $count)
INSERT INTO meshes ($columns) $copy;
WITH RECURSIVE l(k) AS (SELECT 0 UNION ALL SELECT k + 1 FROM l WHERE k < 29) $lods;
VACUUM;
SQL
    bytes=$(stat -c %s "$db")
fi
echo "catalog: $bytes bytes for $count copies: $((bytes / count)) bytes a mesh (30 LODs each)"

median_get() {  # query
    local times=() t0 t1
    for _ in 1 2 3 4 5; do
        t0=$(date +%s%N)
        "$build/cli/pmc-get" "$1" --db "$db" --max-bytes 1k -o "$scratch/out.obj" >/dev/null 2>&1 || true
        t1=$(date +%s%N)
        times+=($(((t1 - t0) / 1000000)))
    done
    printf '%s\n' "${times[@]}" | sort -n | sed -n 3p
}
echo "pmc-get exact name: $(median_get "campaign/site$((count / 2000))/scan$((count / 2))") ms (median of 5)"
echo "pmc-get suffix of a name: $(median_get "scan$((count / 2))") ms (median of 5)"
