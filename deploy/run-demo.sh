#!/usr/bin/env bash
# The main job on a sample archive: installs the dependencies, builds pmc (release), writes
# the generated sample meshes into an archive folder, runs the archiving daemon over it once
# (pmcd --once), lists the catalog, then fetches one model with pmc-get under a byte budget,
# showing which LOD fitted. Everything lands in ./demo (or $PMC_DEMO_DIR).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
bash deploy/install-deps.sh
build="${PMC_BUILD_DIR:-build}"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPMC_BUILD_TESTS=OFF
cmake --build "$build" -j "$(nproc)"
pmc="$build/cli/pmc"
demo="${PMC_DEMO_DIR:-$root/demo}"
rm -rf "$demo"
mkdir -p "$demo/archive"
db="$demo/catalog.sqlite"
store="$demo/streams"

echo "== pmc sample: generated meshes in $demo/archive"
"$pmc" sample "$demo/archive"
ls -l "$demo/archive"

echo "== pmcd --once: archive everything under $demo/archive"
"$build/daemon/pmcd" --watch "$demo/archive" --db "$db" --store "$store" --once

echo "== pmc list"
"$pmc" list --db "$db"

echo "== pmc show bumpy_sphere"
"$pmc" show bumpy_sphere --db "$db"

echo "== pmc-get bumpy_sphere --max-bytes 3k (the finest LOD within 3,000 bytes)"
"$build/cli/pmc-get" bumpy_sphere --max-bytes 3k --db "$db" -o "$demo/bumpy_sphere-3k.off"
echo "== pmc-get bumpy_sphere --max-error 0.002 --triangulate (the coarsest LOD within 0.2% RMS)"
"$build/cli/pmc-get" bumpy_sphere --max-error 0.002 --triangulate --db "$db" \
    -o "$demo/bumpy_sphere-0.2pct.off"
echo "== pmc-get bumpy_sphere --max-bytes 1G (the whole stream: the exact mesh)"
"$build/cli/pmc-get" bumpy_sphere --max-bytes 1G --db "$db" -o "$demo/bumpy_sphere-full.obj"
echo "demo: outputs in $demo"
echo "demo: browse it with: $pmc serve --db $db --store $store  (then open http://127.0.0.1:8080/)"
