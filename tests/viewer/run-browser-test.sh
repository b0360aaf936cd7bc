#!/usr/bin/env bash
# The viewer's browser test (viewer.test.mjs under node's test runner), as ctest runs it:
#   run-browser-test.sh PMC_BINARY VIEWER_DIR [SCREENSHOT.png]
# Exits 77 (ctest: skipped), saying why, where Chromium, node, playwright-core (installed by
# deploy/install-deps.sh) or the WebAssembly decoder is missing.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
pmc="$1"
viewer="$2"
skip() {
    echo "viewer browser test SKIPPED: $*"
    exit 77
}
chromium="${PMC_CHROMIUM:-/usr/bin/chromium}"
[ -x "$chromium" ] || skip "no Chromium at $chromium (apt-get install chromium)"
command -v node >/dev/null || skip "no node (apt-get install nodejs)"
[ -d "$here/node_modules/playwright-core" ] ||
    skip "playwright-core is not installed (npm ci --prefix tests/viewer)"
[ -f "$viewer/pmc_decoder.wasm" ] ||
    skip "$viewer/pmc_decoder.wasm was not built (emscripten missing at configure time)"
export PMC_BINARY="$pmc" PMC_SCREENSHOT="${3:-}"
cd "$here"
exec node --test --test-reporter=spec viewer.test.mjs
