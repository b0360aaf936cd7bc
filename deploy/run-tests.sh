#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds pmc with AddressSanitizer + UBSan, and runs every
# test suite, then the fuzzers for a bounded time each (deploy/run-fuzzers.sh, $PMC_FUZZ_SECONDS
# seconds a target, 45 by default; 0 skips them). The corpus tests use ../shared/corpus and
# ../shared/corpus-attributes when they exist (or $PMC_CORPUS_DIR, $PMC_CORPUS_ATTRIBUTES_DIR)
# and skip, saying so, without them. The catalog tests run on SQLite and on PostgreSQL (see
# below).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
bash deploy/install-deps.sh
build="${PMC_BUILD_DIR:-build-test}"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPMC_SANITIZE=ON
cmake --build "$build" -j "$(nproc)"
if [ -z "${PMC_CORPUS_DIR:-}" ] && [ -d "$root/../shared/corpus" ]; then
  export PMC_CORPUS_DIR="$(cd "$root/../shared/corpus" && pwd)"
fi
if [ -z "${PMC_CORPUS_ATTRIBUTES_DIR:-}" ] && [ -d "$root/../shared/corpus-attributes" ]; then
  export PMC_CORPUS_ATTRIBUTES_DIR="$(cd "$root/../shared/corpus-attributes" && pwd)"
fi
echo "run-tests: corpus: ${PMC_CORPUS_DIR:-<none>}"
echo "run-tests: attribute corpus: ${PMC_CORPUS_ATTRIBUTES_DIR:-<none>}"
# The storage suite runs each catalog test on PostgreSQL too: against $PMC_TEST_POSTGRES when it
# is set, else against a throwaway server (deploy/test-postgres.sh) removed when this script ends.
if [ -z "${PMC_TEST_POSTGRES:-}" ]; then
  pg_dir="$(mktemp -d /tmp/pmc-pg.XXXXXX)"
  trap 'bash "$root/deploy/test-postgres.sh" stop "$pg_dir"' EXIT
  PMC_TEST_POSTGRES="$(bash deploy/test-postgres.sh start "$pg_dir")"
  export PMC_TEST_POSTGRES
fi
echo "run-tests: PostgreSQL: $PMC_TEST_POSTGRES"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 1200
if [ -x deploy/check-unit.sh ]; then bash deploy/check-unit.sh; fi
fuzz_seconds="${PMC_FUZZ_SECONDS:-45}"
if [ "$fuzz_seconds" != "0" ]; then
    bash deploy/run-fuzzers.sh "$fuzz_seconds"
else
    echo "run-tests: fuzzers skipped (PMC_FUZZ_SECONDS=0)"
fi
