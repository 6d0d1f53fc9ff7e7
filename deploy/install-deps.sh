#!/usr/bin/env bash
# Installs every Debian 12 package sensornet needs to build, test and run.
# Idempotent and non-interactive: when everything is present it only runs dpkg-query.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git ca-certificates ccache
  # DDS: Fast DDS 2.9 (+ fastddsgen on OpenJDK) and Cyclone DDS 0.10 (C API, idlc, ddsperf)
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless
  cyclonedds-dev cyclonedds-tools
  # common libraries
  libeigen3-dev libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libzstd-dev liblz4-dev zlib1g-dev
  # pose graph optimisation (common/pose_graph, Ceres 2.1; not on the sensor-only Pi build)
  libceres-dev
  # registration baseline (fusion_server's alternate ICP backend)
  libpcl-dev
  # sensornet-pki runs the openssl tool (keys, certificates, S/MIME signing) at run time
  openssl
  # map files (tools only; sensor_node does not link it)
  libopencv-dev
  # the Foxglove bridge (tools/bridge: Boost.Beast and Asio, headers only)
  libboost-dev
  # the bridge's WebSocket library measured against its peers (bench/ws_libs)
  libwebsocketpp-dev libwebsockets-dev
  # tests and benchmarks (clang-format: the format check, ctest repo.format; chromium: the
  # bridge's browser page in headless Chromium, ctest BridgePage.*)
  libgtest-dev libgmock-dev libbenchmark-dev clang-format chromium
  # network tests
  iproute2
  # validating deploy/docker-compose.yml (`docker-compose config`, ctest deploy.compose_config)
  docker-compose
)

. "$(dirname "$0")/lib/apt.sh"
apt_install_missing install-deps "${PACKAGES[@]}"
