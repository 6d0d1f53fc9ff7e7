#!/usr/bin/env bash
# The system at building scale: N simulated sensor_nodes, each its own process with its own
# participant (as N sensor units would be: one process hosting many participants would share
# one vendor runtime and hide the per-process cost), with the simulated robot, robot_node and
# fusion_server, all on this host's loopback. Sensors stand along the robot's path
# (sn_sensors_along_path), vendors alternating.
#
#   bench/scale/scale_bench.sh BUILD_DIR N [--discovery MODE] [--netns] [--out DIR]
#                              [--path-m M] [--speed F] [--scan-interval K]
#
#   --scan-interval K      sensors report one revolution in K + 1 (SCIP 2.0's scan interval;
#                          default 0: 10 Hz). With K = 9 (1 Hz) 200 sensors fit this 2-core
#                          machine: at 10 Hz their own mapping alone takes ~1 % of a core each.
#
# On loopback (one address, every node its own ports):
#   --discovery simple     every participant finds every other by unicast to 127.0.0.1 ports
#                          (participants_per_host = N + 8): the default
#   --discovery server     Fast DDS Discovery Server: one `fastdds discovery` server, every
#                          node a client of it, all nodes on Fast DDS
# --netns: each node in a network namespace of its own (an address of its own) on one bridge,
# as sensor units on a LAN (deploy/netns/run.sh --sensors N; root):
#   --discovery multicast  SPDP multicast on the bridge: everyone finds everyone (default)
#   --discovery unicast    multicast off; every node lists only fusion_server's and the
#                          robot's addresses as peers, so sensors never discover each other
#                          (both vendors: the scalable setting for a building)
#
# Prints and writes OUT/scale.csv (one row): N, discovery (from each sensor's participant up
# to fusion_server first hearing from it: p50 and max; and from the last sensor started to
# fusion_server knowing all), CPU (% of one core) and PSS (MB) per sensor_node, fusion_server's
# CPU and PSS, sensors whose local map fusion_server holds, sensors locked and when.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$(cd "${1:?usage: scale_bench.sh BUILD_DIR N [options]}" && pwd)
N=${2:?usage: scale_bench.sh BUILD_DIR N [options]}
shift 2
DISCOVERY=""
NETNS=0
OUT=""
PATH_M=120
FACTOR=4
SCAN_INTERVAL=0
while [ $# -gt 0 ]; do
  case $1 in
    --discovery) DISCOVERY=$2; shift ;;
    --netns) NETNS=1 ;;
    --out) OUT=$2; shift ;;
    --path-m) PATH_M=$2; shift ;;
    --speed) FACTOR=$2; shift ;;
    --scan-interval) SCAN_INTERVAL=$2; shift ;;
    *) echo "scale: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
[[ $N =~ ^[0-9]+$ ]] && [ "$N" -ge 1 ] || { echo "scale: N must be a count" >&2; exit 2; }
[[ $SCAN_INTERVAL =~ ^[0-9]$ ]] || { echo "scale: --scan-interval takes 0..9" >&2; exit 2; }
if [ "$NETNS" = 1 ]; then
  DISCOVERY=${DISCOVERY:-multicast}
  case $DISCOVERY in multicast | unicast) ;; *) echo "scale: --netns --discovery multicast|unicast" >&2; exit 2 ;; esac
else
  DISCOVERY=${DISCOVERY:-simple}
  case $DISCOVERY in simple | server) ;; *) echo "scale: --discovery simple|server" >&2; exit 2 ;; esac
fi
# shellcheck source=deploy/lib/topology.sh
. "$ROOT/deploy/lib/topology.sh"
DATA=$(sn_find_data "$ROOT")
MODE=$([ "$NETNS" = 1 ] && echo "netns-$DISCOVERY" || echo "$DISCOVERY")
OUT=${OUT:-$ROOT/out/scale-$N-$MODE-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
# A fresh run: a state left by an earlier one would be resumed.
[ -z "$(ls -A "$OUT")" ] || { echo "scale: $OUT is not empty" >&2; exit 2; }
ms() { date +%s%3N; }
# spdlog's "YYYY-MM-DD HH:MM:SS.mmm" (local time) at the start of a line, as epoch ms.
stamp_ms() { local d t _; read -r d t _ || return 0; date -d "$d $t" +%s%3N; }
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2> /dev/null || true; done; }
trap cleanup EXIT
SENSORS=$(sn_sensors_along_path "$DATA" "$N" "$PATH_M")
declare -A PID_OF=()  # sensor id -> its sensor_node's pid

if [ "$NETNS" = 1 ]; then
  # deploy/netns/run.sh runs the same topology, one namespace per node; its layout is
  # OUT/logs/NAME.log and OUT/config/NAME.yaml.
  LOGS=$OUT/logs
  FUSION_LOG=$LOGS/fusion_server.log
  T_FIRST=$(ms)
  SENSORNET_SENSOR_LOG_LEVEL=info SENSORNET_DEMO_PATH_M=$PATH_M SENSORNET_SENSOR_SCAN_INTERVAL=$SCAN_INTERVAL \
    "$ROOT/deploy/netns/run.sh" --sensors "$N" --speed "$FACTOR" --discovery "$DISCOVERY" \
    --out "$OUT" "$BUILD" \
    > "$OUT/run.log" 2>&1 &
  RUN_PID=$!; PIDS+=("$RUN_PID")
  # Its sensors, once all started (run.sh starts them before the robot).
  deadline=$(( $(date +%s) + 300 ))
  while [ "$(pgrep -fc "sensor_node --config $OUT/config/" || true)" -lt "$N" ] &&
    [ "$(date +%s)" -lt "$deadline" ]; do sleep 0.5; done
  T_LAST=$(ms)
  while read -r id _; do
    PID_OF[$id]=$(pgrep -n -f "sensor_node --config $OUT/config/$id.yaml" || true)
  done <<< "$SENSORS"
  FUSION=$(pgrep -n -f "fusion_server --config $OUT/config/fusion.yaml" || true)
else
  mkdir -p "$OUT/logs" "$OUT/state" "$OUT/map"
  LOGS=$OUT/logs
  FUSION_LOG=$LOGS/fusion_server.log
  sn_lease_domain
  PER_HOST=$((N + 8))
  SERVER_PORT=$((20000 + DOMAIN))
  # No shared memory: sensor units are hosts of their own, and UDP is what they would use
  # (Fast DDS 2.9's shared-memory ports also abort a participant, "Interprocess mutex timeout
  # when locking", when ~100 starved processes of one host contend for them).
  dds() {
    if [ "$DISCOVERY" = server ]; then
      printf 'dds: {vendor: fastdds, domain: %s, loopback: true, shared_memory: false, discovery_server: "127.0.0.1:%s"}\n' \
        "$DOMAIN" "$SERVER_PORT"
    else
      printf 'dds: {vendor: %s, domain: %s, loopback: true, shared_memory: false, participants_per_host: %s}\n' \
        "$1" "$DOMAIN" "$PER_HOST"
    fi
  }
  sn_write_sim_robot "$OUT/sim-robot.yaml" "$DATA" "$FACTOR" "$(dds fastdds)" "$PATH_M"
  sn_write_robot "$OUT/robot.yaml" "$(dds cyclonedds)"
  sn_write_fusion "$OUT/fusion.yaml" "$OUT/state" "$OUT/map" "$(dds fastdds)"
  # One world file for all (each sensor building its own from the log: ~0.1 s of CPU each).
  WORLD=$(sn_build_world "$BUILD" "$DATA" "$OUT/world")
  while read -r id x y t vendor seed; do
    sn_write_sensor "$OUT/$id.yaml" "$id" "$x" "$y" "$t" "$seed" "$WORLD" "$(dds "$vendor")" info "$SCAN_INTERVAL"
  done <<< "$SENSORS"
  if [ "$DISCOVERY" = server ]; then
    # The server itself (the `fastdds discovery` wrapper does not pass SIGTERM on).
    fast-discovery-server -i 0 -l 127.0.0.1 -p "$SERVER_PORT" > "$LOGS/discovery_server.log" 2>&1 &
    PIDS+=($!)
  fi
  "$BUILD/fusion_server/fusion_server" --config "$OUT/fusion.yaml" > "$FUSION_LOG" 2>&1 &
  FUSION=$!; PIDS+=("$FUSION")
  "$BUILD/robot_node/robot_node" --config "$OUT/robot.yaml" > "$LOGS/robot_node.log" 2>&1 &
  ROBOT=$!; PIDS+=("$ROBOT")
  T_FIRST=$(ms)
  while read -r id _; do
    "$BUILD/sensor_node/sensor_node" --config "$OUT/$id.yaml" > "$LOGS/$id.log" 2>&1 &
    PID_OF[$id]=$!; PIDS+=($!)
  done <<< "$SENSORS"
  T_LAST=$(ms)
fi
echo "scale: $N sensor_nodes started in $((T_LAST - T_FIRST)) ms ($MODE discovery, outputs in $OUT)"

heard_count() {  # 0 until the log exists (grep -c prints nothing for a missing file)
  local n
  n=$(grep -c " sensor [^ ]*: first heard" "$FUSION_LOG" 2> /dev/null || true)
  echo "${n:-0}"
}
if [ "$NETNS" = 0 ]; then
  # Discovery: until fusion_server has heard from every sensor (or 300 s), then the robot.
  deadline=$(( $(date +%s) + 300 ))
  while [ "$(heard_count)" -lt "$N" ] && [ "$(date +%s)" -lt "$deadline" ]; do sleep 0.5; done
  echo "scale: fusion_server heard $(heard_count)/$N sensors"
  "$BUILD/tools/sim_robot/sensornet-sim-robot" --config "$OUT/sim-robot.yaml" > "$LOGS/sim-robot.log" 2>&1 &
  SIM=$!; PIDS+=("$SIM")
fi
# (run.sh starts its robot with the sensors: the measurements below run while it drives.)
T_ROBOT=$(ms)

# CPU and memory in steady state: CPU over a 20 s window while the robot drives.
CLK=$(getconf CLK_TCK)
ticks() { awk '{ print $14 + $15 }' "/proc/$1/stat" 2> /dev/null || echo 0; }
pss_kb() { awk '/^Pss:/ { print $2 }' "/proc/$1/smaps_rollup" 2> /dev/null || echo 0; }
sleep 10
declare -A T0=()
for id in "${!PID_OF[@]}"; do T0[$id]=$(ticks "${PID_OF[$id]}"); done
F0=$(ticks "$FUSION")
W0=$(ms)
sleep 20
W1=$(ms)
cpu_sum=0; pss_sum=0
for id in "${!PID_OF[@]}"; do
  cpu_sum=$((cpu_sum + $(ticks "${PID_OF[$id]}") - T0[$id]))
  pss_sum=$((pss_sum + $(pss_kb "${PID_OF[$id]}")))
done
F1=$(ticks "$FUSION")
FUSION_PSS=$(pss_kb "$FUSION")
LOAD=$(cut -d' ' -f1 /proc/loadavg)
window_s=$(awk -v a="$W0" -v b="$W1" 'BEGIN { print (b - a) / 1000 }')
SENSOR_CPU=$(awk -v t="$cpu_sum" -v n="$N" -v c="$CLK" -v w="$window_s" 'BEGIN { printf "%.2f", 100 * t / c / w / n }')
SENSOR_PSS=$(awk -v k="$pss_sum" -v n="$N" 'BEGIN { printf "%.1f", k / 1024 / n }')
FUSION_CPU=$(awk -v t="$((F1 - F0))" -v c="$CLK" -v w="$window_s" 'BEGIN { printf "%.1f", 100 * t / c / w }')
FUSION_MB=$(awk -v k="$FUSION_PSS" 'BEGIN { printf "%.1f", k / 1024 }')
echo "scale: per sensor_node ${SENSOR_CPU} % of a core, ${SENSOR_PSS} MB PSS; fusion_server ${FUSION_CPU} %, ${FUSION_MB} MB (load ${LOAD})"

locked() { { grep ": locked at" "$FUSION_LOG" 2> /dev/null || true; } |
  sed -E 's/.* ([^ ]+): locked at.*/\1/' | sort -u | wc -l; }
status=0
if [ "$NETNS" = 1 ]; then
  wait "$RUN_PID" || status=1
  STATE=$OUT/state
else
  wait "$SIM" || echo "scale: the simulated robot failed ($LOGS/sim-robot.log)" >&2
  for _ in $(seq 1 15); do [ "$(locked)" -ge "$N" ] && break; sleep 2; done
  for p in "${PID_OF[@]}" "$ROBOT" "$FUSION"; do kill -TERM "$p" 2> /dev/null || true; done
  for p in "${PID_OF[@]}" "$ROBOT" "$FUSION"; do wait "$p" || status=1; done
  STATE=$OUT/state
fi

# Discovery per sensor, from its participant and fusion_server's both up ("running on",
# "registering against"; a sensor up before fusion_server waits for its next announcement:
# up to 3 s on either vendor) to two events in fusion_server's log: its first status taken
# on the vendor's thread ("ID: discovered": DDS discovery itself), and the first sample its
# registration logic processes ("sensor ID: first heard": later when its steps are long).
# discovery_times KIND PATTERN: writes OUT/KIND.txt (ms per sensor heard); prints "count p50 max
# all_after_last_start" (- where none). PATTERN has @ for the sensor id.
FUSION_UP=$(grep -m1 ": registering against" "$FUSION_LOG" 2> /dev/null | stamp_ms || true)
discovery_times() {
  local kind=$1 pattern=$2 id up at last=""
  : > "$OUT/$kind.txt"
  while read -r id _; do
    up=$(grep -m1 ": running on" "$LOGS/$id.log" 2> /dev/null | stamp_ms || true)
    [ -z "$FUSION_UP" ] || [ -z "$up" ] || [ "$up" -ge "$FUSION_UP" ] || up=$FUSION_UP
    at=$({ grep -m1 -F "${pattern//@/$id}" "$FUSION_LOG" || true; } | stamp_ms || true)
    [ -n "$at" ] || continue
    [ -z "$up" ] || echo "$((at - up))" >> "$OUT/$kind.txt"
    [ -n "$last" ] && [ "$last" -ge "$at" ] || last=$at
  done <<< "$SENSORS"
  sort -n "$OUT/$kind.txt" | awk -v n="$N" -v last="$last" -v t="$T_LAST" '{ v[NR] = $1 } END {
    if (NR == 0) { print "0 - - -"; exit }
    printf "%d %d %d %s\n", NR, v[int((NR + 1) / 2)], v[NR], (NR == n ? last - t : "-") }'
}
read -r HEARD D_P50 D_MAX ALL_AFTER < <(discovery_times heard " sensor @: first heard")
read -r FOUND F_P50 F_MAX F_ALL_AFTER < <(discovery_times discovered "] @: discovered (")
# The newest generation of fusion_server's persisted state: the maps it holds now.
GEN=$(ls -d "$STATE"/maps/gen-* 2> /dev/null | sort -V | tail -n 1)
MAPS=$(ls "${GEN:-/nonexistent}" 2> /dev/null | grep -c '^s[0-9]*\.yaml$' || true)
LOCKED=$(locked)
LAST_LOCK=$({ grep ": locked at" "$FUSION_LOG" || true; } | tail -n 1 | stamp_ms || true)
LOCK_S=$([ -n "$LAST_LOCK" ] && awk -v a="$T_ROBOT" -v b="$LAST_LOCK" 'BEGIN { printf "%.1f", (b - a) / 1000 }' || echo -)
echo "n,mode,heard,sensor_discovery_p50_ms,sensor_discovery_max_ms,all_heard_after_last_start_ms,sensor_cpu_pct,sensor_pss_mb,fusion_cpu_pct,fusion_pss_mb,load,maps_held,locked,last_lock_after_robot_start_s,clean_exit,scan_hz,discovered,dds_discovery_p50_ms,dds_discovery_max_ms,all_discovered_after_last_start_ms" > "$OUT/scale.csv"
echo "$N,$MODE,$HEARD,$D_P50,$D_MAX,$ALL_AFTER,$SENSOR_CPU,$SENSOR_PSS,$FUSION_CPU,$FUSION_MB,$LOAD,$MAPS,$LOCKED,$LOCK_S,$([ $status = 0 ] && echo yes || echo no),$(awk -v k="$SCAN_INTERVAL" 'BEGIN { print 10 / (1 + k) }'),$FOUND,$F_P50,$F_MAX,$F_ALL_AFTER" >> "$OUT/scale.csv"
cat "$OUT/scale.csv"
