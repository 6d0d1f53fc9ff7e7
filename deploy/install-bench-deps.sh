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

. "$(dirname "$0")/lib/apt.sh"
apt_install_missing install-bench-deps "${PACKAGES[@]}"
