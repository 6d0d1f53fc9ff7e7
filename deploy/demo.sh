#!/usr/bin/env bash
# The live multi-node demo: the whole system on one machine as separate processes over
# loopback DDS. A simulated robot drives the Intel lab (the first ~250 m of the log's path,
# 6x real time) with robot_node's FastSLAM mapping it; eight sensor_nodes with simulated
# URG-04LX lidars stand where intel-20 mounts them (half on Fast DDS, half on Cyclone
# DDS); fusion_server finds each sensor's pose with no initial guess and joins the maps.
# Ends with the global map (PNG, PGM + YAML) and each sensor's estimated pose against its
# true pose, and where sensornet-record wrote the recording of every topic. Every process
# must exit cleanly.
#   deploy/demo.sh BUILD_DIR        (make demo)
# Knobs (environment): SENSORNET_DOMAIN, SENSORNET_DEMO_SPEED (6), SENSORNET_DEMO_PATH_M (250
# m of the log's path), SENSORNET_DEMO_SENSORS (8: the first N of the list below),
# SENSORNET_DEMO_OUT (out/demo-DATE).
set -euo pipefail
BUILD=${1:-build}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DATA="$ROOT/../shared/data/carmen/intel-corrected.log.gz"
[ -f "$DATA" ] || DATA=/work/shared/data/carmen/intel-corrected.log.gz
[ -f "$DATA" ] || { echo "demo: the Intel log is missing (../shared/data/carmen)" >&2; exit 2; }
DOMAIN=${SENSORNET_DOMAIN:-42}
FACTOR=${SENSORNET_DEMO_SPEED:-6}
PATH_M=${SENSORNET_DEMO_PATH_M:-250}
NSENSORS=${SENSORNET_DEMO_SENSORS:-8}
OUT=${SENSORNET_DEMO_OUT:-"$ROOT/out/demo-$(date +%Y%m%d-%H%M%S)"}
mkdir -p "$OUT/logs" "$OUT/state" "$OUT/map"

# Eight of intel-20's sensors along the first part of the path: id x y theta vendor seed.
SENSORS="s-corridor 5.22 -18.23 -2.53 fastdds 1
w-room-m -9.18 -12.97 -1.75 cyclonedds 2
n-room-e 4.62 5.48 -1.68 fastdds 3
inner-ne 5.82 -1.42 -0.09 cyclonedds 4
ne-hall 10.02 0.38 1.02 fastdds 5
e-corridor 14.07 -8.18 0.09 cyclonedds 6
e-room-n 17.68 -5.62 1.73 fastdds 7
e-room-s 18.13 -12.67 -2.05 cyclonedds 8"
SENSORS=$(head -n "$NSENSORS" <<< "$SENSORS")

dds() { printf 'dds: {vendor: %s, domain: %s, loopback: true}\n' "$1" "$DOMAIN"; }

# The log's poses as waypoints (driven like a differential drive), up to PATH_M of path.
# (awk reads to the end: an early exit would kill zcat with SIGPIPE under pipefail.)
WAYPOINTS=$(zcat "$DATA" | awk -v max="$PATH_M" '/^FLASER/ && !done { n = $2; x = $(n + 3); y = $(n + 4);
    if (have) { d = sqrt((x - px)^2 + (y - py)^2); if (d < 0.05) next; len += d }
    if (len > max) { done = 1; next }
    printf "%s[%.3f, %.3f]", (have ? ", " : ""), x, y; px = x; py = y; have = 1 }')
FIRST_THETA=$(zcat "$DATA" | awk '/^FLASER/ && !done { n = $2; print $(n + 5); done = 1 }')

cat > "$OUT/sim-robot.yaml" <<YAML
robot_id: robot
log_level: warn
world: {carmen: $DATA}
path:
  waypoints: [$WAYPOINTS]
  initial_heading: $FIRST_THETA
  speed: 0.5
# The lidar spins like a real one (each beam cast at its own time); robot_node corrects the
# motion distortion.
lidar: {scan_every: 4, distortion: true}
realtime: true
realtime_factor: $FACTOR
wait_for_reader: 30
wait_for_readers: 2   # robot_node and the recorder: the recording starts with the first scan
progress_interval: 0
$(dds fastdds)
YAML
cat > "$OUT/robot.yaml" <<YAML
log_level: warn
$(dds cyclonedds)
YAML
cat > "$OUT/fusion.yaml" <<YAML
log_level: info
server: {robot_id: robot, state_dir: $OUT/state, output_dir: $OUT/map, save_period_s: 5.0}
$(dds fastdds)
YAML
while read -r id x y t vendor seed; do
  cat > "$OUT/$id.yaml" <<YAML
node_id: $id
log_level: warn
$(dds "$vendor")
source:
  type: sim
  sim:
    world: {carmen: $DATA}
    pose: [$x, $y, $t]
    seed: $seed
    realtime: true
YAML
done <<< "$SENSORS"

PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
echo "demo: domain $DOMAIN, outputs in $OUT"
# The recorder first, so it sees every topic from its first sample.
"$BUILD/tools/record/sensornet-record" -o "$OUT/recording.mcap" --dds cyclonedds --domain "$DOMAIN" \
  --loopback --quiet > "$OUT/logs/record.log" 2>&1 &
RECORD=$!; PIDS+=("$RECORD")
"$BUILD/fusion_server/fusion_server" --config "$OUT/fusion.yaml" > "$OUT/logs/fusion_server.log" 2>&1 &
FUSION=$!; PIDS+=("$FUSION")
"$BUILD/robot_node/robot_node" --config "$OUT/robot.yaml" > "$OUT/logs/robot_node.log" 2>&1 &
ROBOT=$!; PIDS+=("$ROBOT")
SENSOR_PIDS=()
while read -r id x y t vendor seed; do
  "$BUILD/sensor_node/sensor_node" --config "$OUT/$id.yaml" > "$OUT/logs/$id.log" 2>&1 &
  SENSOR_PIDS+=($!); PIDS+=($!)
done <<< "$SENSORS"
echo "demo: sensornet-record, fusion_server (fastdds), robot_node (cyclonedds), $NSENSORS sensor_nodes (fastdds and cyclonedds) started"
"$BUILD/robot_node/sim/sensornet-sim-robot" --config "$OUT/sim-robot.yaml" > "$OUT/logs/sim-robot.log" 2>&1 &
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
done
wait "$SIM" || { echo "demo: the simulated robot failed (logs/sim-robot.log)" >&2; exit 1; }
# The robot is done; the last maps reach fusion_server within a few seconds.
for _ in $(seq 1 10); do
  [ "$(locked)" -ge "$NSENSORS" ] && break
  sleep 2
done
status=0
for p in "${SENSOR_PIDS[@]}" "$ROBOT" "$FUSION"; do kill -TERM "$p" 2>/dev/null || true; done
for p in "${SENSOR_PIDS[@]}" "$ROBOT" "$FUSION"; do wait "$p" || status=1; done
# The recorder last: it holds the final estimates and maps the others published on the way out.
kill -TERM "$RECORD" 2>/dev/null || true
wait "$RECORD" || status=1
trap - EXIT
[ $status -eq 0 ] || echo "demo: a process did not exit cleanly (see $OUT/logs)" >&2

echo
echo "Sensor poses: fusion_server's estimate against the true pose"
printf '%-12s %-10s %22s %22s %9s %9s\n' sensor state "true (x, y, deg)" "estimate (x, y, deg)" "error_mm" "head_deg"
while read -r id x y t vendor seed; do
  awk -v id="$id" -v tx="$x" -v ty="$y" -v tt="$t" '
    function wrap(a) { while (a > 180) a -= 360; while (a <= -180) a += 360; return a }
    /^  - / { cur = "" } / id: / { cur = $NF } cur == id && / state: / { state = $NF }
    cur == id && / pose: / { gsub(/[\[\],]/, " "); ex = $2; ey = $3; et = $4 }
    END {
      if (state == "") state = "unknown";
      if (ex == "") { printf "%-12s %-10s (%6.2f, %6.2f, %6.1f) %22s %9s %9s\n", id, state, tx, ty, tt * 57.2958, "-", "-", "-"; exit }
      printf "%-12s %-10s (%6.2f, %6.2f, %6.1f) (%6.2f, %6.2f, %6.1f) %9.1f %9.2f\n", id, state, tx, ty, tt * 57.2958,
        ex, ey, et * 57.2958, 1000 * sqrt((ex - tx)^2 + (ey - ty)^2), wrap((et - tt) * 57.2958) < 0 ? -wrap((et - tt) * 57.2958) : wrap((et - tt) * 57.2958) }' "$OUT/state/state.yaml"
done <<< "$SENSORS"
echo
echo "global map: $OUT/map/global.png (and global.pgm + global.yaml, map_server)"
echo "state (resumable): $OUT/state; logs: $OUT/logs"
echo "recording: $OUT/recording.mcap ($(grep -o 'recorded [0-9]* messages on [0-9]* topics' "$OUT/logs/record.log" || echo 'see logs/record.log'))"
echo "  inspect: $BUILD/tools/mcap/sensornet-info $OUT/recording.mcap"
echo "  replay:  $BUILD/tools/record/sensornet-replay $OUT/recording.mcap --dds fastdds --domain $DOMAIN --loopback"
exit $status
