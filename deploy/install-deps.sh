#!/usr/bin/env bash
# Installs every Debian 12 package sensornet needs to build, test and run.
# Idempotent and non-interactive: when everything is present it only runs dpkg-query.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git ca-certificates
  # DDS: Fast DDS 2.9 (+ fastddsgen on OpenJDK) and Cyclone DDS 0.10 (C API, idlc, ddsperf)
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless
  cyclonedds-dev cyclonedds-tools
  # common libraries
  libeigen3-dev libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libzstd-dev liblz4-dev zlib1g-dev
  # map files (tools only; sensor_node does not link it)
  libopencv-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # network tests
  iproute2
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages (${missing[*]}); run as root" >&2
  exit 1
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
