#!/usr/bin/env bash
# Cross-builds sensor_node for aarch64 (a Raspberry Pi on 64-bit Debian 12 / Raspberry Pi
# OS) and runs the result under qemu-user (docs/deploy.md, "Cross-building for a Raspberry
# Pi (aarch64)").
#
#   deploy/cross/build-aarch64.sh BUILD_DIR [--no-run] [--reader HOST_SUBSCRIBER]
#
# 1. installs what is missing: crossbuild-essential-arm64, qemu-user (deploy/lib/apt.sh);
# 2. BUILD_DIR/sysroot: the arm64 .debs of sensor_node's dependencies and all they depend
#    on, resolved and downloaded by a private apt (state and cache in BUILD_DIR/apt, the
#    machine's own apt sources, arm64 only: the system's apt and dpkg are not touched, no
#    architecture is added), unpacked with dpkg -x; absolute symlinks are made relative so
#    they stay inside the sysroot. Made once per BUILD_DIR (a stamp names the package list);
# 3. BUILD_DIR/build: configures sensornet with deploy/cross/aarch64.cmake and
#    -DSENSORNET_SENSOR_ONLY=ON (no PCL, OpenCV, tests, other nodes), warnings as errors,
#    and builds sensor_node only. fastddsgen and idlc run on the build host;
# 4. checks the binary is aarch64 (file), then under qemu-aarch64 -L BUILD_DIR/sysroot:
#    `sensor_node --version`, and a bounded simulated run on each DDS vendor (loopback, a
#    free test domain, the repository's rooms-loop world, source.sim.max_scans) that must
#    exit 0 having mapped every scan and published maps. --no-run stops after the build.
#    --reader: a host build's sensornet-demo-subscriber (x86-64) on the other vendor must
#    receive the arm64 node's scans and map over loopback DDS (across CPU and vendor).
#
# Exit: 0 done, 1 failed, 77 the cross tools cannot be had (not Debian, not root and
# missing, or the archive unreachable): the ctest deploy.aarch64_sensor_node skips then.
# Environment: SENSORNET_CROSS_SCANS (default 30) scans per simulated run;
# SENSORNET_CROSS_JOBS build jobs (default: ninja's).
set -euo pipefail

usage() { echo "usage: $0 BUILD_DIR [--no-run] [--reader HOST_SUBSCRIBER]" >&2; exit 2; }
[ $# -ge 1 ] || usage
RUN=true
READER=
BUILD_DIR=$1
shift
while [ $# -gt 0 ]; do
  case $1 in
    --no-run) RUN=false ;;
    --reader) [ $# -ge 2 ] || usage; READER=$2; shift ;;
    *) usage ;;
  esac
  shift
done
[ -z "$READER" ] || [ -x "$READER" ] || { echo "build-aarch64: --reader $READER: not an executable" >&2; exit 2; }

SOURCE=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$BUILD_DIR"
BUILD_DIR=$(cd "$BUILD_DIR" && pwd)
SYSROOT=$BUILD_DIR/sysroot
APT_DIR=$BUILD_DIR/apt
CROSS_BUILD=$BUILD_DIR/build
TRIPLE=aarch64-linux-gnu
SCANS=${SENSORNET_CROSS_SCANS:-30}
START=$(date +%s)

say() { echo "build-aarch64: $*"; }
skip() { echo "build-aarch64: SKIPPED: $*"; exit 77; }
fail() { echo "build-aarch64: FAILED: $*" >&2; exit 1; }
elapsed() { echo "$(( $(date +%s) - START )) s"; }

# --- 1. the cross tools -------------------------------------------------------------------
if ! command -v dpkg-query > /dev/null || ! command -v apt-get > /dev/null; then
  skip "not a Debian system (no dpkg/apt)"
fi
# shellcheck source=deploy/lib/apt.sh
. "$SOURCE/deploy/lib/apt.sh"
TOOLS=(crossbuild-essential-arm64 qemu-user file)
if ! apt_install_missing cross-aarch64 "${TOOLS[@]}" > "$BUILD_DIR/tools.log" 2>&1; then
  cat "$BUILD_DIR/tools.log" >&2
  skip "cannot install ${TOOLS[*]}"
fi
tail -n 1 "$BUILD_DIR/tools.log"
for t in "$TRIPLE-g++" qemu-aarch64 file; do
  command -v "$t" > /dev/null || skip "$t not found after installing ${TOOLS[*]}"
done
# Host tools of the normal build (deploy/install-deps.sh): the generators run here.
for t in cmake ninja fastddsgen idlc; do
  command -v "$t" > /dev/null || fail "$t not found: run deploy/install-deps.sh first"
done

# --- 2. the sysroot -----------------------------------------------------------------------
# sensor_node's link line (sensor_node/CMakeLists.txt and the common/ libraries it links):
# Fast DDS and Cyclone DDS, yaml-cpp, spdlog + fmt, CLI11 (headers), zlib (CARMEN .gz
# logs); the C/C++ runtime to run it. apt adds what these depend on (OpenSSL, tinyxml2,
# foonathan-memory, asio, iceoryx, libc6-dev, ...). Same Debian release as the host, so the
# host's fastddsgen/idlc match the arm64 libraries.
PACKAGES=(
  libc6 libstdc++6 libgcc-s1
  libfastrtps-dev libfastcdr-dev cyclonedds-dev
  libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev zlib1g-dev
)
STAMP=$SYSROOT/.sensornet-sysroot
WANT="arm64 ${PACKAGES[*]} v3"

make_sysroot() {
  rm -rf "$SYSROOT" "$APT_DIR"
  mkdir -p "$APT_DIR/lists/partial" "$APT_DIR/cache/archives/partial"
  : > "$APT_DIR/status"
  # The machine's sources and apt.conf.d (mirror, proxy) as they are; a private state,
  # cache and an empty dpkg status, so apt resolves the whole dependency closure and
  # downloads it without touching the system's package database; none of the system's
  # update hooks (they clean or refresh the system's caches).
  cat > "$APT_DIR/apt.conf" << EOF
APT::Architecture "arm64";
#clear APT::Architectures;
APT::Architectures { "arm64"; };
Dir::State::Lists "$APT_DIR/lists";
Dir::State::status "$APT_DIR/status";
Dir::State::extended_states "$APT_DIR/extended_states";
Dir::Cache "$APT_DIR/cache";
Dir::Cache::archives "$APT_DIR/cache/archives";
Debug::NoLocking "true";
Acquire::Languages "none";
APT::Install-Recommends "false";
#clear APT::Update::Post-Invoke;
#clear APT::Update::Post-Invoke-Success;
#clear DPkg::Post-Invoke;
EOF
  local apt_opts=(-c "$APT_DIR/apt.conf")
  say "sysroot: arm64 package lists"
  apt-get -q "${apt_opts[@]}" update > "$APT_DIR/update.log" 2>&1 \
    || { cat "$APT_DIR/update.log" >&2; skip "apt-get update for arm64 failed (archive unreachable?)"; }
  say "sysroot: downloading ${PACKAGES[*]} and their dependencies"
  DEBIAN_FRONTEND=noninteractive apt-get -q -y "${apt_opts[@]}" install --download-only \
    "${PACKAGES[@]}" > "$APT_DIR/download.log" 2>&1 \
    || { cat "$APT_DIR/download.log" >&2; fail "downloading the arm64 packages failed"; }
  local debs=("$APT_DIR"/cache/archives/*.deb)
  [ -e "${debs[0]}" ] || fail "no .deb downloaded (see $APT_DIR/download.log)"
  say "sysroot: unpacking ${#debs[@]} packages ($(du -sh "$APT_DIR/cache/archives" | cut -f1))"
  mkdir -p "$SYSROOT"
  for d in "${debs[@]}"; do dpkg -x "$d" "$SYSROOT"; done
  # libfoo.so -> /lib/aarch64-linux-gnu/libfoo.so.1 would point at the build host's /lib:
  # make every absolute link relative, inside the sysroot.
  local link target n=0
  while IFS= read -r -d '' link; do
    target=$(readlink "$link")
    ln -sfn "$(realpath -ms --relative-to="$(dirname "$link")" "$SYSROOT$target")" "$link"
    n=$((n + 1))
  done < <(find "$SYSROOT" -type l -lname '/*' -print0)
  say "sysroot: $n absolute symlinks made relative"
  # Some CMake package files name their files absolutely (Fast DDS's exports say
  # _IMPORT_PREFIX "/usr" and IMPORTED_LOCATION "/usr/lib/..."): root them in the sysroot.
  local cmake_dirs=() f
  for f in "$SYSROOT"/usr/lib/"$TRIPLE"/cmake "$SYSROOT"/usr/lib/cmake "$SYSROOT"/usr/share/cmake; do
    [ -d "$f" ] && cmake_dirs+=("$f")
  done
  n=0
  while IFS= read -r -d '' f; do
    # shellcheck disable=SC2016 # a literal ${CMAKE_SYSROOT}, expanded by CMake
    sed -i 's|\([";]\)/usr\([/"]\)|\1${CMAKE_SYSROOT}/usr\2|g' "$f"
    n=$((n + 1))
  done < <(grep -rlZ --include='*.cmake' -E '[";]/usr[/"]' "${cmake_dirs[@]}")
  say "sysroot: $n CMake package files rooted in the sysroot"
  [ -e "$SYSROOT/lib/ld-linux-aarch64.so.1" ] || fail "sysroot has no lib/ld-linux-aarch64.so.1"
  # The .debs are not needed any more (the lists are kept for a look at what was chosen).
  rm -f "$APT_DIR"/cache/archives/*.deb "$APT_DIR"/cache/*.bin
  echo "$WANT" > "$STAMP"
}

if [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$WANT" ]; then
  say "sysroot: $SYSROOT (cached)"
else
  make_sysroot
  say "sysroot: $SYSROOT ($(du -sh "$SYSROOT" | cut -f1), $(elapsed))"
fi

# --- 3. the cross build -------------------------------------------------------------------
if [ ! -f "$CROSS_BUILD/CMakeCache.txt" ] || [ "$STAMP" -nt "$CROSS_BUILD/CMakeCache.txt" ]; then
  rm -rf "$CROSS_BUILD"
  say "configuring $CROSS_BUILD"
  cmake -S "$SOURCE" -B "$CROSS_BUILD" -G Ninja \
    -DCMAKE_TOOLCHAIN_FILE="$SOURCE/deploy/cross/aarch64.cmake" \
    -DSENSORNET_SYSROOT="$SYSROOT" -DSENSORNET_SENSOR_ONLY=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSENSORNET_WERROR=ON \
    > "$BUILD_DIR/configure.log" 2>&1 || { cat "$BUILD_DIR/configure.log" >&2; fail "configure"; }
fi
say "building sensor_node"
jobs=()
[ -z "${SENSORNET_CROSS_JOBS:-}" ] || jobs=(-j "$SENSORNET_CROSS_JOBS")
cmake --build "$CROSS_BUILD" --target sensor_node "${jobs[@]}" > "$BUILD_DIR/build.log" 2>&1 \
  || { tail -n 60 "$BUILD_DIR/build.log" >&2; fail "build (log: $BUILD_DIR/build.log)"; }
BIN=$CROSS_BUILD/sensor_node/sensor_node
say "built $BIN ($(elapsed))"

# --- 4. is it aarch64, does it run --------------------------------------------------------
kind=$(file -b "$BIN")
echo "file: $kind"
[[ $kind == *"ARM aarch64"* ]] || fail "$BIN is not an aarch64 binary"
$RUN || { say "done, not run (--no-run), $(elapsed)"; exit 0; }

QEMU=(qemu-aarch64 -L "$SYSROOT")
version=$("${QEMU[@]}" "$BIN" --version 2>&1) || fail "qemu-aarch64 $BIN --version: $version"
echo "qemu-aarch64 sensor_node --version: $version"
expected=$(sed -n 's/^project(sensornet VERSION \([0-9.]*\).*/\1/p' "$SOURCE/CMakeLists.txt")
[ "$version" = "sensornet $expected" ] || fail "--version said '$version', expected 'sensornet $expected'"

# A DDS domain no other test holds (the same lock files as tools/testing/src/test_domain.cpp).
LOCKS=/tmp/sensornet-test-domains
mkdir -p "$LOCKS"
DOMAIN=
for id in $(seq 100 232); do
  exec {lock_fd}> "$LOCKS/$id.lock" || continue
  if flock -n "$lock_fd"; then DOMAIN=$id; break; fi
  exec {lock_fd}>&-
done
[ -n "$DOMAIN" ] || fail "every test domain in [100, 232] is in use"

RUN_DIR=$BUILD_DIR/run
mkdir -p "$RUN_DIR"
# qemu-user lacks setsockopt(IP_MULTICAST_IF), without which Fast DDS sends nothing: the
# simulated runs preload a shim that answers it (deploy/cross/qemu-multicast-if.c).
SHIM=$RUN_DIR/libqemu-multicast-if.so
SHIM_SRC=$SOURCE/deploy/cross/qemu-multicast-if.c
if [ ! -f "$SHIM" ] || [ "$SHIM_SRC" -nt "$SHIM" ]; then
  "$TRIPLE-gcc" --sysroot="$SYSROOT" -O2 -Wall -Wextra -Werror -shared -fPIC -o "$SHIM" "$SHIM_SRC" \
    || fail "building $SHIM"
fi
QEMU+=(-E "LD_PRELOAD=$SHIM")
# No Fast DDS shared memory under qemu-user: one CI run of 2026-12-25 aborted in Boost.Interprocess
# (mem_algo_common.hpp assert_alignment) mapping the segment, and passed when run again;
# the native tests cover the shared-memory transport, this run covers the arm64 build.
reader_pid=
trap '[ -z "$reader_pid" ] || kill "$reader_pid" 2> /dev/null || true' EXIT
for vendor in fastdds cyclonedds; do
  config=$RUN_DIR/sensor-$vendor.yaml
  log=$RUN_DIR/sensor-$vendor.log
  # The repository's rooms-loop world (a map_server map), room s0 of its scenario.
  cat > "$config" << EOF
node_id: arm64-$vendor
log_level: info
dds: {vendor: $vendor, domain: $DOMAIN, loopback: true, shared_memory: false}
source:
  type: sim
  sim:
    world: {yaml: $SOURCE/deploy/scenarios/worlds/rooms-loop.yaml}
    model: urg04lx
    pose: [0.0, -0.5, -0.35]
    realtime: true
    max_scans: $SCANS
EOF
  reader_pid=
  if [ -n "$READER" ]; then
    other=$([ $vendor = fastdds ] && echo cyclonedds || echo fastdds)
    "$READER" --dds "$other" --domain "$DOMAIN" --loopback --scans 10 --timeout 60 \
      > "$RUN_DIR/reader-$vendor.log" 2>&1 &
    reader_pid=$!
  fi
  t0=$(date +%s.%N)
  rc=0
  timeout 120 "${QEMU[@]}" "$BIN" --config "$config" > "$log" 2>&1 || rc=$?
  t1=$(date +%s.%N)
  sed 's/^/  /' "$log"
  [ $rc -eq 0 ] || fail "simulated run on $vendor exited $rc"
  if [ -n "$reader_pid" ]; then
    reader_rc=0
    wait "$reader_pid" || reader_rc=$?
    reader_pid=
    sed 's/^/  host reader: /' "$RUN_DIR/reader-$vendor.log"
    [ $reader_rc -eq 0 ] || fail "the host's $other reader did not get 10 scans and a map from the arm64 $vendor node"
  fi
  line=$(grep -o "stopped after [0-9]* scans, [0-9]* maps published" "$log") \
    || fail "no 'stopped after N scans, M maps published' line on $vendor"
  scans=$(echo "$line" | awk '{print $3}')
  maps=$(echo "$line" | awk '{print $5}')
  [ "$scans" -eq "$SCANS" ] || fail "$vendor: $scans scans mapped, expected $SCANS"
  [ "$maps" -ge 2 ] || fail "$vendor: $maps maps published, expected at least 2"
  printf 'build-aarch64: %s under qemu: exit 0, %s scans, %s maps in %.1f s (domain %s)\n' \
    "$vendor" "$scans" "$maps" "$(awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}')" "$DOMAIN"
done
say "done in $(elapsed)"
