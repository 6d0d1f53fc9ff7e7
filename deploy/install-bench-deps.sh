#!/usr/bin/env bash
# Installs the optional Debian 12 packages that the benchmarks need beyond
# deploy/install-deps.sh: MRPT (for the SLAM comparison against rbpf-slam,
# bench/slam/) and GNU time (wall time, CPU time and peak RSS of each run).
# Idempotent and non-interactive: when everything is present it only runs dpkg-query.
set -euo pipefail

PACKAGES=(
  # SLAM comparison: MRPT 2.5 libraries (sensornet-carmen2rawlog) and apps (rbpf-slam)
  libmrpt-dev mrpt-apps
  # the shipped rbpf-slam configs (share/mrpt/config_files; only a Recommends of mrpt-apps)
  mrpt-common
  # reading sensornet-eval --json reports
  jq
  # /usr/bin/time -v: wall, user+sys CPU time and peak RSS of each run
  time
  # gzip'ed CARMEN logs
  gzip
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-bench-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-bench-deps: missing packages (${missing[*]}); run as root" >&2
  exit 1
fi

echo "install-bench-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-bench-deps: done"
