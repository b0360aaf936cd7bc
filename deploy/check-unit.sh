#!/usr/bin/env bash
# Checks the systemd units with systemd-analyze verify where systemd-analyze exists (CI calls
# this; it skips with a message elsewhere). The units name /usr/bin/pmcd and /usr/bin/pmc, which
# need not be installed here: a copy of each unit pointing at a stand-in executable is verified
# instead, so only the unit's own syntax and settings are judged.
# A template unit (NAME@.service) is verified as an instance of it, NAME@check.service.
# Usage: deploy/check-unit.sh [UNIT...]
#   (default: deploy/pmcd.service deploy/pmcd@.service deploy/pmc-serve.service)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ "$#" -eq 0 ]; then
    set -- "$here/pmcd.service" "$here/pmcd@.service" "$here/pmc-serve.service"
fi

if ! command -v systemd-analyze >/dev/null 2>&1; then
    echo "check-unit: systemd-analyze not found; skipping the check of $*"
    exit 0
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
printf '#!/bin/sh\nexit 0\n' >"$work/stand-in"
chmod +x "$work/stand-in"

for unit in "$@"; do
    name="$(basename "$unit")"
    copy="$work/${name/@./@check.}"
    sed -e "s|/usr/bin/pmcd|$work/stand-in|" -e "s|/usr/bin/pmc |$work/stand-in |" "$unit" >"$copy"
    # verify prints problems but exits 0 for some of them: fail on any output that is not about
    # the host lacking something unrelated to the unit (no systemd running in a container).
    output="$(systemd-analyze verify --man=no "$copy" 2>&1)" || {
        echo "$output"
        echo "check-unit: systemd-analyze verify failed for $unit"
        exit 1
    }
    problems="$(printf '%s\n' "$output" | grep -v -e '^$' \
        -e 'Failed to connect to bus' -e 'System has not been booted with systemd' \
        -e 'Cannot find unit for' -e 'multi-user.target' -e 'local-fs.target' \
        -e 'network.target' -e 'network-online.target' -e 'remote-fs.target' || true)"
    if [ -n "$problems" ]; then
        echo "$problems"
        echo "check-unit: systemd-analyze verify reported problems in $unit"
        exit 1
    fi
    echo "check-unit: $unit verified"
done
