#!/usr/bin/env bash
# Installs everything pmc needs to build and test on Debian 12. Idempotent: packages already
# present are left alone, so running it twice is cheap.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libtbb-dev libopenmesh-dev libsqlite3-dev libspdlog-dev libgtest-dev libdraco-dev
  libcli11-dev libxxhash-dev sqlite3
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "install-deps: installing ${missing[*]}"
$sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
$sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
