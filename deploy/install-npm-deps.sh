#!/usr/bin/env bash
# Installs the npm packages of the independent MCAP reader check (tests/mcap/js: @mcap/core and
# its zstd/lz4 decompressors) into DEST (default: build/npm) with `npm ci` from the committed
# package-lock.json. Idempotent: does nothing when DEST already holds that lock's packages.
#   deploy/install-npm-deps.sh [--optional] [DEST]
# Without node/npm, as root, it first installs Debian's nodejs and npm. --optional (used by the
# test setup): never runs apt; a missing node/npm or a failed install is a warning and exit 0,
# and the @mcap/core tests then skip and say why.
set -euo pipefail

optional=0
if [[ "${1:-}" == "--optional" ]]; then
  optional=1
  shift
fi
here="$(cd "$(dirname "$0")" && pwd)"
src="$here/../tests/mcap/js"
dest="${1:-$here/../build/npm}"

give_up() {
  echo "install-npm-deps: $1" >&2
  if [[ $optional == 1 ]]; then
    echo "install-npm-deps: continuing without it: the @mcap/core reader check will be skipped" >&2
    exit 0
  fi
  exit 1
}

if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  # Without --optional (run by hand or by CI as root), Debian's nodejs and npm are installed;
  # the test setup never runs apt.
  if [[ $optional == 0 && "$(id -u)" == 0 ]]; then
    . "$here/lib/apt.sh"
    apt_install_missing install-npm-deps nodejs npm
  fi
  command -v node >/dev/null 2>&1 || give_up "node not found (Debian: apt-get install nodejs npm)"
  command -v npm >/dev/null 2>&1 || give_up "npm not found (Debian: apt-get install npm)"
fi

mkdir -p "$dest"
stamp="$dest/node_modules/.sensornet-package-lock.json"
if [[ -d "$dest/node_modules/@mcap/core" ]] && cmp -s "$src/package-lock.json" "$stamp"; then
  echo "install-npm-deps: $dest is up to date"
  exit 0
fi
cp "$src/package.json" "$src/package-lock.json" "$dest/"
if ! (cd "$dest" && npm ci --no-audit --no-fund --loglevel=error); then
  give_up "npm ci failed in $dest (is the npm registry reachable?)"
fi
cp "$src/package-lock.json" "$stamp"
echo "install-npm-deps: installed $(cd "$dest" && npm ls --depth=0 --parseable 2>/dev/null | tail -n +2 | xargs -n1 basename | tr '\n' ' ')into $dest"
