#!/usr/bin/env bash
# Installs everything pmc needs to build and test on Debian 12. Idempotent: packages already
# present are left alone, so running it twice is cheap.
#   Debian packages: the toolchain and libraries; Boost (Beast, for pmc serve); emscripten (the
#   viewer's WebAssembly decoder); chromium (the viewer's browser test); node and npm where no
#   node is installed yet (a node from elsewhere is kept: Debian's would replace it).
#   npm: tests/viewer's packages (playwright-core, which drives the system's chromium), exactly
#   as its package-lock.json records them.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"

packages=(
  build-essential cmake ninja-build pkg-config
  libtbb-dev libopenmesh-dev libsqlite3-dev libspdlog-dev libgtest-dev libdraco-dev
  libcli11-dev libxxhash-dev sqlite3 libboost-dev
  # The catalog's PostgreSQL backend (libpq) and the server its tests start
  # (deploy/test-postgres.sh).
  libpq-dev postgresql
  emscripten chromium
  # The fuzzers (deploy/run-fuzzers.sh): clang, its libFuzzer and sanitizer runtimes, and the
  # symbolizer that makes their reports readable.
  clang-14 libclang-rt-14-dev llvm-14
)
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
else
  echo "install-deps: installing ${missing[*]}"
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# A copy of the lock file in node_modules records what the last `npm ci` installed.
viewer_tests="$root/tests/viewer"
stamp="$viewer_tests/node_modules/.installed-package-lock.json"
if ! cmp -s "$viewer_tests/package-lock.json" "$stamp"; then
  echo "install-deps: npm ci in tests/viewer"
  (cd "$viewer_tests" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$viewer_tests/package-lock.json" "$stamp"
else
  echo "install-deps: tests/viewer's npm packages already installed"
fi
