#!/usr/bin/env bash
# ctest deploy.install_layout: `cmake --install BUILD --prefix TMP` lays out the node
# binaries, configs, systemd units and the udev rule (docs/deploy.md), and
# systemd-analyze verify accepts the units (skipped when it is absent).
# usage: install_layout.sh CMAKE BUILD_DIR SOURCE_DIR
set -euo pipefail
CMAKE=$1 BUILD=$2 SOURCE=$3
PREFIX=$(mktemp -d /tmp/sensornet-install.XXXXXX)
trap 'rm -rf "$PREFIX"' EXIT

"$CMAKE" --install "$BUILD" --prefix "$PREFIX" > "$PREFIX.log" 2>&1 || { cat "$PREFIX.log"; rm -f "$PREFIX.log"; exit 1; }
rm -f "$PREFIX.log"

fail=0
expect() {  # expect file|program PATH
  local ok=false
  case $1 in
    file) [ -f "$PREFIX/$2" ] && ok=true ;;
    program) [ -f "$PREFIX/$2" ] && [ -x "$PREFIX/$2" ] && ok=true ;;
  esac
  if $ok; then echo "ok      $2"; else echo "MISSING $2 ($1)"; fail=1; fi
}
for b in sensor_node robot_node fusion_server sensornet-sim-robot sensornet-bridge sensornet-ros2 \
  sensornet-entrypoint; do
  expect program "bin/$b"
done
for c in "$SOURCE"/deploy/config/*.yaml; do
  expect file "etc/sensornet/$(basename "$c")"
done
UNITS=(sensornet-sensor@.service sensornet-robot.service sensornet-fusion.service)
for u in "${UNITS[@]}"; do expect file "lib/systemd/system/$u"; done
expect file lib/udev/rules.d/99-sensornet-hokuyo.rules
expect file lib/sysusers.d/sensornet.conf
[ $fail -eq 0 ] || exit 1

# The units run the installed binaries with the installed configs: paths are the prefix's.
for u in "${UNITS[@]}"; do
  exec_line=$(grep '^ExecStart=' "$PREFIX/lib/systemd/system/$u")
  binary=${exec_line#ExecStart=}
  binary=${binary%% *}
  if [ ! -x "$binary" ] || [[ $binary != "$PREFIX"/bin/* ]]; then echo "$u: ExecStart runs '$binary', not a binary in $PREFIX/bin" >&2; exit 1; fi
  grep -q -- "--config $PREFIX/etc/sensornet/" "$PREFIX/lib/systemd/system/$u" || { echo "$u: no --config under $PREFIX/etc/sensornet" >&2; exit 1; }
done
grep -q 'ATTRS{idVendor}=="15d1", ATTRS{idProduct}=="0000".*SYMLINK+="hokuyo".*GROUP="dialout"' \
  "$PREFIX/lib/udev/rules.d/99-sensornet-hokuyo.rules" || { echo "udev rule: no 15d1:0000 -> /dev/hokuyo, group dialout" >&2; exit 1; }

if ! command -v systemd-analyze > /dev/null; then
  echo "install_layout: systemd-analyze not found: unit verification skipped (layout checked)"
  exit 0
fi
# A template is verified through an instance: the config name sensor-sim.
VERIFY=$PREFIX/verify
mkdir -p "$VERIFY"
cp "$PREFIX/lib/systemd/system/sensornet-sensor@.service" "$VERIFY/sensornet-sensor@sensor-sim.service"
cp "$PREFIX/lib/systemd/system/sensornet-robot.service" "$PREFIX/lib/systemd/system/sensornet-fusion.service" "$VERIFY/"
# --man=no: the units name no man pages. A failure (rc != 0, e.g. a binary that is not
# executable) or any diagnostic on a unit file's line (file:line: ..., e.g. a bad value
# that systemd would ignore) fails the test.
rc=0
out=$(cd "$VERIFY" && systemd-analyze verify --man=no ./*.service 2>&1) || rc=$?
[ -z "$out" ] || echo "$out"
if [ $rc -ne 0 ] || echo "$out" | grep -qE '\.service:[0-9]+:'; then
  echo "install_layout: systemd-analyze verify rejected the units (rc $rc)" >&2
  exit 1
fi
echo "install_layout: systemd-analyze verify accepted the units"
