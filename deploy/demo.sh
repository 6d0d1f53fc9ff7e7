#!/usr/bin/env bash
# The live multi-node demo: the whole system on one machine as separate processes over
# loopback DDS. A simulated robot drives the Intel lab (the first ~250 m of the log's path,
# 6x real time) with robot_node's FastSLAM mapping it (SENSORNET_DEMO_BACKEND=on: its back
# end, robot_node's default elsewhere); eight sensor_nodes with simulated URG-04LX lidars
# stand where intel-20 mounts them (half on Fast DDS, half on Cyclone DDS); fusion_server
# finds each sensor's pose with no initial guess and joins the maps.
# Ends with the global map (PNG, PGM + YAML) and each sensor's estimated pose against its
# true pose, and where sensornet-record wrote the recording of every topic, with the
# visualisation channels Foxglove's 3D panel draws (docs/foxglove.md). Every process
# must exit cleanly.
#   deploy/demo.sh BUILD_DIR        (make demo)
# Knobs (environment): SENSORNET_DOMAIN, SENSORNET_DEMO_SPEED (6), SENSORNET_DEMO_PATH_M (250
# m of the log's path), SENSORNET_DEMO_SENSORS (8: the first N of deploy/lib/topology.sh's eight; 9 to 240 along the path),
# SENSORNET_BRIDGE_PORT (8765: the live view's WebSocket port; 0: any free one),
# SENSORNET_DEMO_OUT (out/demo-DATE), SENSORNET_DEMO_BACKEND (off), SENSORNET_DEMO_JOINING (off;
# on: fusion_server joins the sensors into the back end's submap graph, and the back end is on),
# SENSORNET_DEMO_ROS2 (off; on: sensornet-ros2 publishes the demo as ROS 2 topics on its domain,
# docs/ros2.md), SENSORNET_DEMO_PAGE_CHECK (off; on: the bridge's browser page is loaded in
# headless Chromium while the demo runs and checked: map drawn, robot shown, every node listed;
# page.png; needs node, playwright-core in BUILD/npm and Debian's chromium),
# SENSORNET_DEMO_VENDOR (mixed; fastdds or cyclonedds: every process on that vendor),
# SENSORNET_SECURE (0; 1: DDS Security on every participant, authenticated, access-controlled
# and encrypted, with a PKI sensornet-pki makes for this topology in OUT/pki; one vendor,
# SENSORNET_DEMO_VENDOR or else fastdds, as the two vendors do not interoperate secured:
# docs/security.md).
set -euo pipefail
BUILD=${1:-build}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=lib/topology.sh
source "$ROOT/deploy/lib/topology.sh"
DATA=$(sn_find_data "$ROOT") || { echo "demo: the Intel log is missing" >&2; exit 2; }
DOMAIN=${SENSORNET_DOMAIN:-42}
FACTOR=${SENSORNET_DEMO_SPEED:-6}
PATH_M=${SENSORNET_DEMO_PATH_M:-250}
NSENSORS=${SENSORNET_DEMO_SENSORS:-8}
SENSORS=$(sn_sensors "$NSENSORS" "$DATA" "$PATH_M") || exit 2
OUT=${SENSORNET_DEMO_OUT:-"$ROOT/out/demo-$(date +%Y%m%d-%H%M%S)"}
mkdir -p "$OUT/logs" "$OUT/state" "$OUT/map"
SECURE=${SENSORNET_SECURE:-0}
[ "$SECURE" = 0 ] || [ "$SECURE" = 1 ] || { echo "demo: SENSORNET_SECURE must be 0 or 1" >&2; exit 2; }
ONE_VENDOR=${SENSORNET_DEMO_VENDOR:-}
[ "$SECURE" = 1 ] && ONE_VENDOR=${ONE_VENDOR:-fastdds}
case "$ONE_VENDOR" in "" | fastdds | cyclonedds) ;; *)
  echo "demo: SENSORNET_DEMO_VENDOR must be fastdds or cyclonedds" >&2; exit 2 ;; esac
# The vendor of a process: its own in the mixed demo, else the one vendor.
vendor() { echo "${ONE_VENDOR:-$1}"; }
if [ "$SECURE" = 1 ]; then
  # One identity per process, each with its role's permissions (docs/security.md).
  {
    printf 'deployment: sensornet-demo\ndomain: %s\nprotection: encrypt\nnodes:\n' "$DOMAIN"
    while read -r id _; do printf '  - {name: %s, role: sensor}\n' "$id"; done <<< "$SENSORS"
    printf '  - {name: %s, role: %s}\n' robot robot driver driver fusion fusion recorder recorder \
      bridge bridge ros2 ros2 replayer replayer
  } > "$OUT/pki.yaml"
  "$BUILD/tools/pki/sensornet-pki" --log-level warn init "$OUT/pki.yaml" "$OUT/pki" \
    > "$OUT/logs/pki.log" 2>&1 || { cat "$OUT/logs/pki.log" >&2; echo "demo: sensornet-pki failed" >&2; exit 1; }
  echo "demo: DDS Security on ($ONE_VENDOR): sensornet-pki made the PKI of $(grep -c 'name:' "$OUT/pki.yaml") identities in $OUT/pki"
fi
# A process's security: its identity's folder, in its YAML (sec_yaml) or on its command line.
sec_yaml() { [ "$SECURE" = 1 ] && printf ', security: {folder: %s}' "$OUT/pki/nodes/$1"; true; }
sec_flag() { [ "$SECURE" = 1 ] && printf -- '--security\n%s\n' "$OUT/pki/nodes/$1"; true; }
# Unicast discovery on one host probes a port pair per participant: the sensors, and room for
# the robot, its driver, fusion_server, the recorder, the bridge and tools.
PER_HOST=$(( NSENSORS + 16 > 32 ? NSENSORS + 16 : 32 ))
# dds VENDOR NODE: the `dds:` line of NODE's YAML.
dds() {
  printf 'dds: {vendor: %s, domain: %s, loopback: true, participants_per_host: %s%s}\n' \
    "$(vendor "$1")" "$DOMAIN" "$PER_HOST" "$(sec_yaml "$2")"
}
JOINING=${SENSORNET_DEMO_JOINING:-off}
BACKEND=${SENSORNET_DEMO_BACKEND:-$JOINING}  # the joining needs the back end's graph
[ "$JOINING" = on ] && [ "$BACKEND" != on ] &&
  { echo "demo: SENSORNET_DEMO_JOINING=on needs the back end (SENSORNET_DEMO_BACKEND=on)" >&2; exit 2; }
sn_write_robot "$OUT/robot.yaml" "$(dds cyclonedds robot)" "$BACKEND"
sn_write_fusion "$OUT/fusion.yaml" "$OUT/state" "$OUT/map" "$(dds fastdds fusion)" "$JOINING"
while read -r id x y t v seed; do
  sn_write_sensor "$OUT/$id.yaml" "$id" "$x" "$y" "$t" "$seed" "$DATA" "$(dds "$v" "$id")"
done <<< "$SENSORS"

PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
echo "demo: domain $DOMAIN, outputs in $OUT"
# The recorder first, so it sees every topic from its first sample.
mapfile -t SEC < <(sec_flag recorder)
"$BUILD/tools/record/sensornet-record" -o "$OUT/recording.mcap" --dds "$(vendor cyclonedds)" --domain "$DOMAIN" \
  --loopback --participants-per-host "$PER_HOST" "${SEC[@]}" --quiet --viz > "$OUT/logs/record.log" 2>&1 &
RECORD=$!; PIDS+=("$RECORD")
# The live view: Foxglove / Lichtblick connect to the bridge (docs/foxglove.md). A port in use
# (another demo) costs the live view only: the demo goes on without it.
BRIDGE_PORT=${SENSORNET_BRIDGE_PORT:-8765}
mapfile -t SEC < <(sec_flag bridge)
"$BUILD/tools/bridge/sensornet-bridge" --dds "$(vendor fastdds)" --domain "$DOMAIN" --loopback \
  --participants-per-host "$PER_HOST" "${SEC[@]}" \
  --port "$BRIDGE_PORT" > "$OUT/logs/bridge.out" 2> "$OUT/logs/bridge.log" &
BRIDGE=$!; PIDS+=("$BRIDGE")
ROS2=""
if [ "${SENSORNET_DEMO_ROS2:-off}" = on ]; then
  mapfile -t SEC < <(sec_flag ros2)
  "$BUILD/tools/ros2/sensornet-ros2" --dds "$(vendor cyclonedds)" --domain "$DOMAIN" --loopback \
    --participants-per-host "$PER_HOST" "${SEC[@]}" \
    > "$OUT/logs/ros2.out" 2> "$OUT/logs/ros2.log" &
  ROS2=$!; PIDS+=("$ROS2")
  echo "demo: sensornet-ros2 publishes the demo as ROS 2 topics on domain $DOMAIN (ROS_DOMAIN_ID=$DOMAIN; docs/ros2.md)"
fi
"$BUILD/fusion_server/fusion_server" --config "$OUT/fusion.yaml" > "$OUT/logs/fusion_server.log" 2>&1 &
FUSION=$!; PIDS+=("$FUSION")
"$BUILD/robot_node/robot_node" --config "$OUT/robot.yaml" > "$OUT/logs/robot_node.log" 2>&1 &
ROBOT=$!; PIDS+=("$ROBOT")
SENSOR_PIDS=()
while read -r id _; do
  "$BUILD/sensor_node/sensor_node" --config "$OUT/$id.yaml" > "$OUT/logs/$id.log" 2>&1 &
  SENSOR_PIDS+=($!); PIDS+=($!)
done <<< "$SENSORS"
echo "demo: sensornet-record, sensornet-bridge, fusion_server ($(vendor fastdds)), robot_node ($(vendor cyclonedds)), $NSENSORS sensor_nodes (${ONE_VENDOR:-fastdds and cyclonedds}) started"
bridge_url() { sed -n 's/^bridge: \(ws:[^ ]*\)$/\1/p' "$OUT/logs/bridge.out" 2>/dev/null | head -n 1; }
BRIDGE_SHOWN=0
PAGE_CHECK=""
# What the page must list: fusion_server and every sensor (the robot is checked as drawn).
page_expect() {
  local nodes='"fusion_server"'
  while read -r id _; do nodes+=", \"$id\""; done <<< "$SENSORS"
  printf '{"nodes": [%s], "occupied": [], "free": [], "robot": true}\n' "$nodes"
}
# The robot drives once every reader of its scans and odometry has acknowledged its first
# odometry sample: robot_node, the recorder, the bridge if it is up (a port in use ends it),
# sensornet-ros2 if on. Transient-local history would give a late reader the samples it
# missed, but only the last 200 (a third of a second of odometry at 6x), and the recording
# must hold the path from its first sample.
READERS=2
kill -0 "$BRIDGE" 2>/dev/null && READERS=$((READERS + 1))
[ -n "$ROS2" ] && READERS=$((READERS + 1))
sn_write_sim_robot "$OUT/sim-robot.yaml" "$DATA" "$FACTOR" "$(dds fastdds driver)" "$PATH_M" "$READERS"
"$BUILD/tools/sim_robot/sensornet-sim-robot" --config "$OUT/sim-robot.yaml" > "$OUT/logs/sim-robot.log" 2>&1 &
SIM=$!; PIDS+=("$SIM")
START=$(date +%s)
# Sensors fusion_server has logged as locked at least once (refinements log again).
locked() {
  { grep ": locked at" "$OUT/logs/fusion_server.log" 2>/dev/null || true; } |
    sed -E 's/.* ([^ ]+): locked at.*/\1/' | sort -u | wc -l
}
while kill -0 "$SIM" 2>/dev/null; do
  sleep 5
  printf 'demo: %3d s, sensors locked: %s/%s\n' "$(( $(date +%s) - START ))" "$(locked)" "$NSENSORS"
  if [ $BRIDGE_SHOWN -eq 0 ]; then
    if [ -n "$(bridge_url)" ]; then
      echo "demo: live in Foxglove / Lichtblick: Open connection -> Foxglove WebSocket -> $(bridge_url) (layout: deploy/foxglove/sensornet.json)"
      page_url="http://$(bridge_url | sed 's|^ws://||')/"
      echo "demo: live in a browser: $page_url"
      BRIDGE_SHOWN=1
      if [ "${SENSORNET_DEMO_PAGE_CHECK:-off}" = on ]; then
        page_expect > "$OUT/page_expect.json"
        node "$ROOT/tests/bridge/js/page_check.cjs" --url "$page_url" \
          --expect "$OUT/page_expect.json" --screenshot "$OUT/page.png" --npm-dir "$BUILD/npm" \
          --timeout-s 120 > "$OUT/logs/page_check.log" 2>&1 &
        PAGE_CHECK=$!; PIDS+=("$PAGE_CHECK")
      fi
    elif ! kill -0 "$BRIDGE" 2>/dev/null; then
      echo "demo: sensornet-bridge did not start (logs/bridge.log): no live view" >&2
      BRIDGE_SHOWN=1
    fi
  fi
done
wait "$SIM" || { echo "demo: the simulated robot failed (logs/sim-robot.log)" >&2; exit 1; }
# The robot is done; the last maps reach fusion_server within a few seconds.
for _ in $(seq 1 10); do
  [ "$(locked)" -ge "$NSENSORS" ] && break
  sleep 2
done
status=0
# The page check ends on its own (all seen, or its give-up bound) while everything still runs.
if [ -n "$PAGE_CHECK" ]; then
  page_status=0
  wait "$PAGE_CHECK" || page_status=$?
  echo "demo: page check: exit $page_status: $(tail -n 1 "$OUT/logs/page_check.log") (screenshot $OUT/page.png)"
fi
for p in "${SENSOR_PIDS[@]}" "$ROBOT" "$FUSION"; do kill -TERM "$p" 2>/dev/null || true; done
for p in "${SENSOR_PIDS[@]}" "$ROBOT" "$FUSION"; do wait "$p" || status=1; done
# The bridge: a clean stop when it ran; one that could not listen was reported above.
if kill -TERM "$BRIDGE" 2>/dev/null; then wait "$BRIDGE" || status=1; else wait "$BRIDGE" || true; fi
if [ -n "$ROS2" ]; then
  kill -TERM "$ROS2" 2>/dev/null || true
  wait "$ROS2" || status=1
  echo "demo: $(tail -n 1 "$OUT/logs/ros2.out")"
fi
# The recorder last: it holds the final estimates and maps the others published on the way out.
kill -TERM "$RECORD" 2>/dev/null || true
wait "$RECORD" || status=1
trap - EXIT
[ $status -eq 0 ] || echo "demo: a process did not exit cleanly (see $OUT/logs)" >&2

echo
echo "Sensor poses: fusion_server's estimate against the true pose"
sn_pose_table "$OUT/state/state.yaml" "$SENSORS" "$OUT/poses.csv"
echo
echo "global map: $OUT/map/global.png (and global.pgm + global.yaml, map_server)"
echo "state (resumable): $OUT/state; logs: $OUT/logs"
echo "recording: $OUT/recording.mcap ($(grep -o 'recorded [0-9]* messages on [0-9]* topics' "$OUT/logs/record.log" || echo 'see logs/record.log'))"
echo "  inspect: $BUILD/tools/info/sensornet-info $OUT/recording.mcap"
echo "  replay:  $BUILD/tools/record/sensornet-replay $OUT/recording.mcap --dds $(vendor fastdds) --domain $DOMAIN --loopback$([ "$SECURE" = 1 ] && echo " --security $OUT/pki/nodes/replayer")"
echo "  Foxglove / Lichtblick: open it with the layout $ROOT/deploy/foxglove/sensornet.json"
exit $status
