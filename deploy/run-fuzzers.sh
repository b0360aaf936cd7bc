#!/usr/bin/env bash
# The fuzzers beside the tests: builds the libFuzzer targets of tests/fuzz with clang (ASan and
# UBSan, in build-fuzz/), writes the seed corpora this build's encoder and writers generate
# (pmc_fuzz_seeds), then runs every target for a bounded time, as many at once as there are
# cores. Any crash, sanitizer report, leak, timeout, out-of-memory or failed check is a finding:
# the input that caused it is kept in build-fuzz/findings/<target>/ (until the next run) and
# this exits 1.
#
#   bash deploy/run-fuzzers.sh             45 s per target (CI: deploy/run-tests.sh runs this)
#   bash deploy/run-fuzzers.sh 600         the longer run: 10 minutes per target
#   bash deploy/run-fuzzers.sh --seeds     only build and (re)write the generated seed corpora
#
# The corpus a run grows is kept in build-fuzz/corpus/<target>/ and the next run goes on from
# it; the seeds kept in the repository are in tests/fuzz/corpus/<target>/. To replay one
# finding: build-fuzz/tests/fuzz/pmc_fuzz_<target> build-fuzz/findings/<target>/crash-...
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
bash deploy/install-deps.sh
seconds="${1:-${PMC_FUZZ_SECONDS:-45}}"
build="${PMC_FUZZ_BUILD_DIR:-build-fuzz}"
targets=(decode inspect mesh_readers roundtrip)

cxx="$(command -v clang++-14 || command -v clang++)"
cc="$(command -v clang-14 || command -v clang)"
CC="$cc" CXX="$cxx" cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPMC_FUZZ=ON
cmake --build "$build" -j "$(nproc)"
rm -rf "$build/seeds"
"$build/tests/fuzz/pmc_fuzz_seeds" "$build/seeds"
if [ "$seconds" = "--seeds" ]; then
    echo "run-fuzzers: seed corpora written to $build/seeds"
    exit 0
fi

symbolizer="$(command -v llvm-symbolizer-14 || command -v llvm-symbolizer || true)"
if [ -n "$symbolizer" ]; then export ASAN_SYMBOLIZER_PATH="$symbolizer"; fi
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

run_target() {
    local target="$1"
    local corpus="$build/corpus/$target" findings="$build/findings/$target"
    mkdir -p "$corpus" "$findings"
    local inputs=("$corpus" "$build/seeds/$target")
    if [ -d "tests/fuzz/corpus/$target" ]; then inputs+=("tests/fuzz/corpus/$target"); fi
    # The first directory is where new inputs go; the others are only read.
    "$build/tests/fuzz/pmc_fuzz_$target" -max_total_time="$seconds" -timeout=20 \
        -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings/" "${inputs[@]}" \
        >"$build/fuzz-$target.log" 2>&1
}

echo "run-fuzzers: ${#targets[@]} targets, $seconds s each, $(nproc) at a time"
rm -rf "$build/findings"  # what a finding is: this run's
declare -A status
running=()
for target in "${targets[@]}"; do
    run_target "$target" &
    running+=("$!:$target")
    if [ "${#running[@]}" -ge "$(nproc)" ]; then
        entry="${running[0]}"
        running=("${running[@]:1}")
        if wait "${entry%%:*}"; then status[${entry#*:}]=0; else status[${entry#*:}]=$?; fi
    fi
done
for entry in "${running[@]}"; do
    if wait "${entry%%:*}"; then status[${entry#*:}]=0; else status[${entry#*:}]=$?; fi
done

failed=0
for target in "${targets[@]}"; do
    log="$build/fuzz-$target.log"
    done_line="$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -1 || true)"
    runs="$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}' || true)"
    speed="$(grep -E '^stat::average_exec_per_sec' "$log" | awk '{print $2}' || true)"
    found="$(find "$build/findings/$target" -type f | wc -l)"
    printf 'run-fuzzers: %-13s %s runs, %s/s, %s\n' "$target" "${runs:-?}" "${speed:-?}" \
        "${done_line:-no final line}"
    if [ "${status[$target]}" -ne 0 ] || [ "$found" -ne 0 ]; then
        echo "run-fuzzers: $target FOUND SOMETHING (exit ${status[$target]}, $found inputs in $build/findings/$target):"
        grep -E 'ERROR|SUMMARY|check failed|==[0-9]+==' "$log" | head -20 || true
        failed=1
    fi
done
if [ "$failed" -ne 0 ]; then
    echo "run-fuzzers: findings above; full logs in $build/fuzz-<target>.log"
    exit 1
fi
echo "run-fuzzers: no findings"
