#!/usr/bin/env bash
# The demo topology as devices on one LAN, without Docker: every node in its own network
# namespace with a veth pair into one Linux bridge (10.77.0.0/24), real UDP between them,
# DDS vendors mixed (fusion_server Fast DDS, robot_node Cyclone DDS, the sensors half and
# half, the simulated robot on Fast DDS in the robot's namespace: the robot's driver and
# its SLAM on one computer). Optional faults: a sensor killed and restarted, fusion_server
# killed (SIGKILL) and restarted on its state, packet loss on one sensor's link.
# Ends, like deploy/demo.sh, with each sensor's estimated pose against its true pose;
# exits non-zero if a process exits uncleanly (other than those the faults kill).
#
#   deploy/netns/run.sh [options] [BUILD_DIR]        (as root: ip netns, veth, bridge, tc)
#     --out DIR             outputs (default out/netns-DATE): configs, logs/, state/, map/,
#                           poses.csv, events.log, traffic.csv, report.txt
#     --sensors N           sensors, 2..240 (default 8: the first N of deploy/lib/topology.sh;
#                           past eight, N along the robot's path, sharing one world file)
#     --kill-sensor[=ID]    SIGKILL a sensor once fusion_server has locked it, restart it 5 s
#                           later (default ID: the first sensor)
#     --kill-fusion         SIGKILL fusion_server once its state lists half the sensors
#                           locked (after the sensor fault); restart it 2 s later on the same state dir
#     --loss[=PCT]          PCT % packet loss (default 10; netem, else htb + BPF) on one sensor's link, in
#                           both directions (--loss-sensor ID; default: the first Fast DDS sensor
#                           not killed)
#     --faults              all three: --kill-sensor --kill-fusion --loss=10
#     --discovery MODE      multicast (default: SPDP multicast on the bridge) or unicast
#                           (multicast off; every node lists fusion_server's and the robot's
#                           addresses, so sensors never discover each other)
#     --domain N            DDS domain (default $SENSORNET_DOMAIN, else a free id leased in
#                           [100, 232] the way the tests lease theirs)
#     --speed F             the simulated robot's real-time factor (default
#                           $SENSORNET_DEMO_SPEED, else 6)
# Environment: SENSORNET_DEMO_PATH_M (250 m of path; past eight sensors they stand along
# it), SENSORNET_SENSOR_LOG_LEVEL (warn; bench/scale reads the sensors' info lines),
# SENSORNET_SENSOR_SCAN_INTERVAL (0: every revolution; bench/scale's slower sensors).
# Exit status: 0 every process exited cleanly; 1 one did not; 2 usage or setup error;
# 3 a fault asked for was never injected (its condition did not occur).
set -euo pipefail

usage() { sed -n '2,/^set -euo/p' "$0" | sed -e '$d' -e 's/^# \{0,1\}//'; }

ROOT=$(cd "$(dirname "$0")/../.." && pwd)
# shellcheck source=deploy/lib/topology.sh
. "$ROOT/deploy/lib/topology.sh"
. "$ROOT/deploy/lib/loss.sh"

BUILD=""
OUT=""
NSENSORS=8
KILL_SENSOR=""
KILL_FUSION=0
LOSS=0
LOSS_SENSOR=""
DISCOVERY=multicast
DOMAIN=${SENSORNET_DOMAIN:-}
FACTOR=${SENSORNET_DEMO_SPEED:-6}
while [ $# -gt 0 ]; do
  case $1 in
    --out) OUT=$2; shift ;;
    --out=*) OUT=${1#*=} ;;
    --sensors) NSENSORS=$2; shift ;;
    --sensors=*) NSENSORS=${1#*=} ;;
    --kill-sensor) KILL_SENSOR=first ;;
    --kill-sensor=*) KILL_SENSOR=${1#*=} ;;
    --kill-fusion) KILL_FUSION=1 ;;
    --loss) LOSS=10 ;;
    --loss=*) LOSS=${1#*=} ;;
    --loss-sensor) LOSS_SENSOR=$2; shift ;;
    --loss-sensor=*) LOSS_SENSOR=${1#*=} ;;
    --faults) KILL_SENSOR=${KILL_SENSOR:-first}; KILL_FUSION=1; [ "$LOSS" != 0 ] || LOSS=10 ;;
    --discovery) DISCOVERY=$2; shift ;;
    --discovery=*) DISCOVERY=${1#*=} ;;
    --domain) DOMAIN=$2; shift ;;
    --domain=*) DOMAIN=${1#*=} ;;
    --speed) FACTOR=$2; shift ;;
    --speed=*) FACTOR=${1#*=} ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "netns: unknown option $1 (--help)" >&2; exit 2 ;;
    *) [ -z "$BUILD" ] || { echo "netns: one BUILD_DIR only" >&2; exit 2; }; BUILD=$1 ;;
  esac
  shift
done
BUILD=$(cd "${BUILD:-build}" && pwd)
[[ $NSENSORS =~ ^[0-9]+$ ]] && [ "$NSENSORS" -ge 2 ] && [ "$NSENSORS" -le "$SN_MAX_SENSORS" ] ||
  { echo "netns: --sensors must be 2..$SN_MAX_SENSORS" >&2; exit 2; }
[[ $LOSS =~ ^[0-9]+(\.[0-9]+)?$ ]] || { echo "netns: --loss takes a percentage" >&2; exit 2; }
[[ $DISCOVERY == multicast || $DISCOVERY == unicast ]] || { echo "netns: --discovery multicast|unicast" >&2; exit 2; }
for b in fusion_server/fusion_server robot_node/robot_node sensor_node/sensor_node tools/sim_robot/sensornet-sim-robot tools/sensornet-world; do
  [ -x "$BUILD/$b" ] || { echo "netns: $BUILD/$b is not built" >&2; exit 2; }
done
[ "$(id -u)" -eq 0 ] || { echo "netns: needs root (ip netns, veth pairs, a bridge, tc)" >&2; exit 2; }
for tool in ip tc unshare setpriv flock; do
  command -v "$tool" > /dev/null || { echo "netns: $tool not found (iproute2, util-linux)" >&2; exit 2; }
done
DATA=$(sn_find_data "$ROOT") || exit 2
SENSORS=$(sn_sensors "$NSENSORS" "$DATA" "${SENSORNET_DEMO_PATH_M:-250}") || exit 2
IDS=$(cut -d' ' -f1 <<< "$SENSORS")
[ "$KILL_SENSOR" != first ] || KILL_SENSOR=$(sed -n 1p <<< "$IDS")
# The lossy sensor: by default the first Fast DDS one not killed (Fast DDS is the vendor whose
# large samples a lossy link used to stop: it sent a 58 kB map as one datagram).
[ -n "$LOSS_SENSOR" ] || LOSS_SENSOR=$(awk -v k="$KILL_SENSOR" '$5 == "fastdds" && $1 != k { print $1; exit }' <<< "$SENSORS")
[ -n "$LOSS_SENSOR" ] || LOSS_SENSOR=$(sed -n 2p <<< "$IDS")
for id in $KILL_SENSOR $LOSS_SENSOR; do
  grep -qx "$id" <<< "$IDS" || { echo "netns: no sensor $id among the $NSENSORS (${IDS//$'\n'/ })" >&2; exit 2; }
done
if [ -n "$KILL_SENSOR" ] && [ "$LOSS" != 0 ] && [ "$KILL_SENSOR" = "$LOSS_SENSOR" ]; then
  echo "netns: the killed and the lossy sensor must differ" >&2; exit 2
fi

OUT=${OUT:-$ROOT/out/netns-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$OUT/logs" "$OUT/state" "$OUT/map" "$OUT/config"
OUT=$(cd "$OUT" && pwd)
# The state dir must start empty: a resumed fusion_server is what the fusion fault tests.
[ -z "$(ls -A "$OUT/state")" ] || { echo "netns: $OUT/state is not empty" >&2; exit 2; }
: > "$OUT/events.log"
START=$(date +%s)
event() { printf '%4d s  %s\n' "$(( $(date +%s) - START ))" "$*" | tee -a "$OUT/events.log"; }

# The DDS domain: a lease (flock, dropped by the kernel however we exit) on the same lock
# files the tests use, so parallel runs and ctest -j never share a domain. The namespaces
# already keep runs apart on the wire; the domain keeps Fast DDS's shared-memory ports apart.
[ -n "$DOMAIN" ] || sn_lease_domain || exit 2

# --- the LAN ------------------------------------------------------------------------------
# Names carry a run id so parallel runs never collide: namespaces sn<RUN>-<node>. The bridge
# and the bridge ends of the veth pairs live in a namespace of their own (sn<RUN>-lan), so
# the host's namespace, its interfaces and its firewall are never touched, and deleting the
# namespaces removes every link this run made.
NAMESPACES=()
PIDS=()          # every node process started, in start order
declare -A NAME_OF=()   # pid -> node name (for messages)
declare -A FAULTED=()   # pids the faults killed: their exit status is expected
# Each run holds a lock file (flock; every node inherits it) in RUNS. A run killed so hard
# that its trap did not run (SIGKILL, a ctest timeout) leaves namespaces behind; the next run
# finds their lock free (the run and all its nodes are gone) and deletes them.
RUNS=/tmp/sensornet-netns-runs
mkdir -p "$RUNS"
# reap_run ID: delete the namespaces of a dead run (and any process left in them).
reap_run() {
  local ns p
  for ns in $(ip netns list | awk -v pre="sn$1-" 'index($1, pre) == 1 { print $1 }'); do
    for p in $(ip netns pids "$ns" 2> /dev/null); do kill -KILL "$p" 2> /dev/null || true; done
    ip netns del "$ns" 2> /dev/null || true
  done
}
for lock in "$RUNS"/*.lock; do
  [ -e "$lock" ] || continue
  exec {REAP_FD}<> "$lock"
  if flock -n "$REAP_FD"; then
    echo "netns: removing the namespaces of an earlier run that did not clean up ($(basename "$lock" .lock))"
    reap_run "$(basename "$lock" .lock)"
    rm -f "$lock"
  fi
  exec {REAP_FD}<&-
done
LAN=""
for _ in $(seq 1 20); do
  RUN=$(printf '%04x' $(( (RANDOM << 1 ^ $$) & 0xffff )))
  exec {RUN_FD}<> "$RUNS/$RUN.lock"
  flock -n "$RUN_FD" || { exec {RUN_FD}<&-; continue; }
  # ip netns add is the atomic claim of the name: it fails if it exists.
  if ip netns add "sn$RUN-lan" 2> /dev/null; then LAN=sn$RUN-lan; NAMESPACES+=("$LAN"); break; fi
  exec {RUN_FD}<&-
done
[ -n "$LAN" ] || { echo "netns: cannot create a namespace (ip netns add sn$RUN-lan)" >&2; exit 2; }
BRIDGE=br-$RUN

# shellcheck disable=SC2317  # (it runs from the trap)
cleanup() {
  local rc=$? p ns
  set +e
  trap - EXIT INT TERM
  # Our nodes first (SIGTERM, then SIGKILL what is left after 10 s): every one runs in a
  # namespace of this run, so `ip netns pids` of those namespaces finds only our processes.
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2> /dev/null; done
  for _ in $(seq 1 100); do
    local alive=0
    for p in "${PIDS[@]}"; do kill -0 "$p" 2> /dev/null && alive=1; done
    [ "$alive" -eq 0 ] && break
    sleep 0.1
  done
  for ns in "${NAMESPACES[@]}"; do
    for p in $(ip netns pids "$ns" 2> /dev/null); do kill -KILL "$p" 2> /dev/null; done
  done
  # Deleting a namespace destroys its veth ends (and so their peers) and the bridge.
  for ns in "${NAMESPACES[@]}"; do ip netns del "$ns" 2> /dev/null; done
  rm -f "$RUNS/$RUN.lock"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

ip -n "$LAN" link set lo up
# Snooping off: the bridge floods multicast (SPDP discovery) to every port, as a plain switch
# does, instead of depending on IGMP membership that nothing here queries.
ip -n "$LAN" link add "$BRIDGE" type bridge mcast_snooping 0
ip -n "$LAN" link set "$BRIDGE" up

# add_host NAME ADDRESS PORT: a namespace sn<RUN>-NAME with lo up and eth0 at ADDRESS/24,
# its veth peer PORT enslaved to the bridge.
add_host() {
  local ns=sn$RUN-$1 addr=$2 port=$3
  ip netns add "$ns"
  NAMESPACES+=("$ns")
  ip -n "$ns" link set lo up
  ip link add eth0 netns "$ns" type veth peer name "$port" netns "$LAN"
  ip -n "$LAN" link set "$port" master "$BRIDGE" up
  ip -n "$ns" addr add "$addr/24" dev eth0
  ip -n "$ns" link set eth0 up
  # No default gateway on this LAN: multicast needs a route of its own.
  ip -n "$ns" route add 224.0.0.0/4 dev eth0
}
FUSION_ADDR=10.77.0.2
ROBOT_ADDR=10.77.0.3
add_host fusion $FUSION_ADDR fusion
add_host robot $ROBOT_ADDR robot
declare -A ADDR_OF=() PORT_OF=()
i=0
for id in $IDS; do
  i=$((i + 1))
  ADDR_OF[$id]=10.77.0.$((10 + i))
  PORT_OF[$id]=s$i
  add_host "$id" "${ADDR_OF[$id]}" "s$i"
done

# Traffic each sensor sends to fusion_server, counted where it leaves the bridge for
# fusion's link (after any loss on the sensor's own link): an HTB qdisc on that port with one
# class per sensor, chosen by source address (u32), the rest in class 1:1. Nothing is shaped
# (every class may use 10 Gbit/s); `tc -s class` gives the bytes and packets of each. It
# shows the data flow per sensor, and that the restarted sensor's data arrives again.
tc -n "$LAN" qdisc add dev fusion root handle 1: htb default 1
htb_class "$LAN" fusion 1:1
i=0
for id in $IDS; do
  i=$((i + 1))
  htb_class "$LAN" fusion "1:$((10 + i))"
  tc -n "$LAN" filter add dev fusion parent 1: protocol ip prio 1 u32 \
    match ip src "${ADDR_OF[$id]}/32" flowid "1:$((10 + i))"
done
# to_fusion ID: "bytes packets" from sensor ID to fusion_server so far.
to_fusion() {
  local n=${PORT_OF[$1]#s}
  tc -n "$LAN" -s class show dev fusion classid "1:$((10 + n))" |
    awk '/Sent/ { print $2, $4; exit }'
}

if [ "$LOSS" != 0 ]; then
  # Both directions of the link: the sensor's egress, and the bridge port's egress to it.
  add_loss "sn$RUN-$LOSS_SENSOR" eth0
  add_loss "$LAN" "${PORT_OF[$LOSS_SENSOR]}"
fi

# --- configs ------------------------------------------------------------------------------
# loopback: false: real UDP on eth0. Multicast discovery needs no peer lists; unicast lists
# fusion_server's and the robot's addresses everywhere (as the compose variant does): each
# sensor announces itself to the core, which learns the sensors from that, and sensors never
# discover each other (discovery is O(N), not O(N^2)). A host here runs at most two
# participants (the robot's: robot_node and the simulated robot), so announcements probe
# the ports of 4 per peer, not the default 32.
PEERS="[]"
MULTICAST=true
[ "$DISCOVERY" = multicast ] || { PEERS="[$FUSION_ADDR, $ROBOT_ADDR]"; MULTICAST=false; }
dds() {
  printf 'dds: {vendor: %s, domain: %s, loopback: false, peers: %s, multicast: %s, participants_per_host: 4}\n' \
    "$1" "$DOMAIN" "$PEERS" "$MULTICAST"
}
C=$OUT/config
sn_write_sim_robot "$C/sim-robot.yaml" "$DATA" "$FACTOR" "$(dds fastdds)" "${SENSORNET_DEMO_PATH_M:-250}"
# Past the eight placed by hand, a building's worth: the world built once, not by each sensor.
WORLD=$DATA
[ "$NSENSORS" -le 8 ] || WORLD=$(sn_build_world "$BUILD" "$DATA" "$OUT/world") || exit 2
sn_write_robot "$C/robot.yaml" "$(dds cyclonedds)"
sn_write_fusion "$C/fusion.yaml" "$OUT/state" "$OUT/map" "$(dds fastdds)"
while read -r id x y t vendor seed; do
  # info for the killed sensor: its log then says when each instance ran and stopped.
  level=${SENSORNET_SENSOR_LOG_LEVEL:-warn}
  [ "$id" != "$KILL_SENSOR" ] || level=info
  sn_write_sensor "$C/$id.yaml" "$id" "$x" "$y" "$t" "$seed" "$WORLD" "$(dds "$vendor")" "$level" \
    "${SENSORNET_SENSOR_SCAN_INTERVAL:-0}"
done <<< "$SENSORS"

# --- processes ----------------------------------------------------------------------------
# start NAME HOST LOG BINARY ARGS...: BINARY in namespace sn<RUN>-HOST, in the background;
# sets LAST_PID. Each process also gets a private /dev/shm, as on a host of its own: Fast DDS
# then never mixes shared memory across "hosts", and a SIGKILLed node leaves no segment in
# the machine's /dev/shm. setpriv --pdeathsig: a node dies with this script, however the
# script ends (even SIGKILL, e.g. a ctest timeout), so no node outlives its network.
# (ip netns exec, unshare, sh and setpriv all exec: the pid is the node's.)
start() {
  local name=$1 host=$2 log=$3
  shift 3
  ip netns exec "sn$RUN-$host" unshare --mount sh -c \
    'mount -t tmpfs -o size=64m,mode=1777 sensornet-shm /dev/shm &&
     exec setpriv --pdeathsig KILL -- "$@"' sh "$@" \
    > "$log" 2>&1 &
  LAST_PID=$!
  PIDS+=("$LAST_PID")
  NAME_OF[$LAST_PID]=$name
}
# kill_faulted PID: SIGKILL (a crash, a pulled plug) and reap; its status is expected.
kill_faulted() {
  FAULTED[$1]=1
  kill -KILL "$1" 2> /dev/null || true
  wait "$1" 2> /dev/null || true
}
start_fusion() {
  start fusion_server fusion "$OUT/logs/$1" "$BUILD/fusion_server/fusion_server" --config "$C/fusion.yaml"
  FUSION=$LAST_PID
  FUSION_LOG=$OUT/logs/$1
}
declare -A SENSOR_PID=()
start_sensor() {
  start "$1" "$1" "$OUT/logs/$2" "$BUILD/sensor_node/sensor_node" --config "$C/$1.yaml"
  SENSOR_PID[$1]=$LAST_PID
}

vendors=$(awk '{ n[$5]++ } END { printf "%d fastdds, %d cyclonedds", n["fastdds"], n["cyclonedds"] }' <<< "$SENSORS")
echo "netns: run $RUN, domain $DOMAIN, $DISCOVERY discovery, bridge $BRIDGE in namespace $LAN, outputs in $OUT"
echo "netns: fusion_server (fastdds) $FUSION_ADDR, robot_node (cyclonedds) + sim robot (fastdds) $ROBOT_ADDR, $NSENSORS sensor_nodes ($vendors) 10.77.0.11-$((10 + NSENSORS))"
faults=()
[ -z "$KILL_SENSOR" ] || faults+=("kill and restart $KILL_SENSOR")
[ $KILL_FUSION -eq 0 ] || faults+=("SIGKILL and restart fusion_server")
[ "$LOSS" = 0 ] || faults+=("$LOSS % loss on $LOSS_SENSOR's link")
FAULTS_TEXT=none
if [ ${#faults[@]} -gt 0 ]; then
  FAULTS_TEXT=$(printf '%s, ' "${faults[@]}")
  FAULTS_TEXT=${FAULTS_TEXT%, }
  echo "netns: faults: $FAULTS_TEXT"
fi

start_fusion fusion_server.log
start robot_node robot "$OUT/logs/robot_node.log" "$BUILD/robot_node/robot_node" --config "$C/robot.yaml"
ROBOT=$LAST_PID
for id in $IDS; do start_sensor "$id" "$id.log"; done
start sim-robot robot "$OUT/logs/sim-robot.log" "$BUILD/tools/sim_robot/sensornet-sim-robot" --config "$C/sim-robot.yaml"
SIM=$LAST_PID
event "started: fusion_server, robot_node, $NSENSORS sensor_nodes, sim robot"

# Sensors the current fusion_server has logged as locked (refinements and resumed locks log
# again; a restarted server logs its resumed ones).
locked_in_log() {
  { grep ": locked at" "$FUSION_LOG" 2> /dev/null || true; } |
    sed -E 's/.* ([^ ]+): locked at.*/\1/' | sort -u | wc -l
}
locked_in_state() {
  { grep -c "state: locked" "$OUT/state/state.yaml" 2> /dev/null || true; } | head -n 1
}

# --- the run, with the faults as a small state machine polled every second -------------------
# sensor fault: 0 waiting for its first lock, 1 down, 2 restarted; fusion fault: 0 waiting for
# half the sensors locked in state.yaml (after the sensor fault, so that the two are apart),
# 1 down, 2 restarted.
SENSOR_FAULT=0
FUSION_FAULT=0
HALF=$(( (NSENSORS + 1) / 2 ))
unexpected=""
last_progress=$START
while kill -0 "$SIM" 2> /dev/null; do
  sleep 1
  now=$(date +%s)
  if [ -n "$KILL_SENSOR" ]; then
    case $SENSOR_FAULT in
      0) if grep -q " $KILL_SENSOR: locked at" "$FUSION_LOG" 2> /dev/null; then
           kill_faulted "${SENSOR_PID[$KILL_SENSOR]}"
           SENSOR_DOWN=$now
           SENSOR_FAULT=1
           event "fault: $KILL_SENSOR locked; SIGKILL sensor_node $KILL_SENSOR"
         fi ;;
      1) if [ $((now - SENSOR_DOWN)) -ge 5 ]; then
           read -r RESTART_BYTES RESTART_PACKETS <<< "$(to_fusion "$KILL_SENSOR")"
           start_sensor "$KILL_SENSOR" "$KILL_SENSOR.2.log"
           SENSOR_FAULT=2
           SENSOR_UP=$now
           event "fault: sensor_node $KILL_SENSOR restarted (logs/$KILL_SENSOR.2.log)"
         fi ;;
    esac
  fi
  if [ $KILL_FUSION -eq 1 ] && { [ -z "$KILL_SENSOR" ] || [ $SENSOR_FAULT -eq 2 ]; }; then
    case $FUSION_FAULT in
      0) FUSION_STATE_LOCKED=$(locked_in_state)
         if [ "$FUSION_STATE_LOCKED" -ge $HALF ]; then
           kill_faulted "$FUSION"
           FUSION_DOWN=$now
           FUSION_FAULT=1
           event "fault: state.yaml lists $FUSION_STATE_LOCKED locked; SIGKILL fusion_server"
         fi ;;
      1) if [ $((now - FUSION_DOWN)) -ge 2 ]; then
           start_fusion fusion_server.2.log
           FUSION_FAULT=2
           event "fault: fusion_server restarted on the same state dir (logs/fusion_server.2.log)"
         fi ;;
    esac
  fi
  # A node that dies on its own is reported at once (and fails the run at the end).
  for p in "${PIDS[@]}"; do
    if [ -n "${FAULTED[$p]:-}" ] || [ "$p" = "$SIM" ]; then continue; fi
    if ! kill -0 "$p" 2> /dev/null && [[ " $unexpected " != *" $p "* ]]; then
      unexpected="$unexpected $p"
      event "error: ${NAME_OF[$p]} exited on its own (see its log)"
    fi
  done
  if [ $((now - last_progress)) -ge 5 ]; then
    last_progress=$now
    printf 'netns: %3d s, sensors locked: %s/%d\n' "$((now - START))" "$(locked_in_log)" "$NSENSORS"
  fi
done
status=0
rc=0; wait "$SIM" || rc=$?
[ $rc -eq 0 ] || { event "error: the simulated robot exited with status $rc (logs/sim-robot.log)"; status=1; }
event "the simulated robot finished its path"
# The robot is done; the last maps reach fusion_server within a few seconds.
for _ in $(seq 1 30); do
  [ "$(locked_in_log)" -ge "$NSENSORS" ] && break
  sleep 1
done
inject_status=0
[ -z "$KILL_SENSOR" ] || [ $SENSOR_FAULT -eq 2 ] || { event "error: $KILL_SENSOR never locked: not killed"; inject_status=3; }
[ $KILL_FUSION -eq 0 ] || [ $FUSION_FAULT -eq 2 ] || { event "error: fewer than $HALF locked in state.yaml: fusion_server not killed"; inject_status=3; }
if [ -n "$KILL_SENSOR" ] && [ $SENSOR_FAULT -eq 2 ]; then
  read -r end_bytes end_packets <<< "$(to_fusion "$KILL_SENSOR")"
  end_time=$(date +%s)
fi

# Stop in layers, each waited for: the sensors (each waits up to 2 s for its final map to be
# acknowledged, so its readers must still be up), then robot_node, then fusion_server (it
# saves its state and maps at SIGTERM). stop_all PID...: SIGTERM, wait, record failures.
stop_all() {
  local p rc
  for p in "$@"; do kill -TERM "$p" 2> /dev/null || true; done
  for p in "$@"; do
    rc=0
    wait "$p" || rc=$?
    [ $rc -eq 0 ] || { status=1; event "error: ${NAME_OF[$p]} (pid $p) exited with status $rc"; }
  done
}
live_sensors=()
for id in $IDS; do
  [ -n "${FAULTED[${SENSOR_PID[$id]}]:-}" ] || live_sensors+=("${SENSOR_PID[$id]}")
done
stop_all "${live_sensors[@]}"
stop_all "$ROBOT"
stop_all "$FUSION"
PIDS=()
event "all nodes stopped"

# --- report -------------------------------------------------------------------------------
echo "sensor,bytes_to_fusion,packets_to_fusion" > "$OUT/traffic.csv"
for id in $IDS; do
  read -r b p <<< "$(to_fusion "$id")"
  echo "$id,$b,$p" >> "$OUT/traffic.csv"
done
if [ -n "$KILL_SENSOR" ] && [ $SENSOR_FAULT -eq 2 ]; then
  echo "$KILL_SENSOR.after_restart,$((end_bytes - RESTART_BYTES)),$((end_packets - RESTART_PACKETS))" >> "$OUT/traffic.csv"
  event "$KILL_SENSOR after its restart: $((end_bytes - RESTART_BYTES)) bytes in $((end_packets - RESTART_PACKETS)) packets to fusion_server over $((end_time - SENSOR_UP)) s"
fi
if [ "$LOSS" != 0 ]; then
  event "loss ($LOSS_METHOD) on $LOSS_SENSOR's link: from it $(loss_text "sn$RUN-$LOSS_SENSOR" eth0); to it $(loss_text "$LAN" "${PORT_OF[$LOSS_SENSOR]}")"
fi
{
  echo
  echo "Sensor poses: fusion_server's estimate against the true pose"
  sn_pose_table "$OUT/state/state.yaml" "$SENSORS" "$OUT/poses.csv"
  echo
  echo "run time: $(( $(date +%s) - START )) s; faults: $FAULTS_TEXT"
  echo "global map: $OUT/map/global.png (and global.pgm + global.yaml, map_server)"
  echo "state (resumable): $OUT/state; logs: $OUT/logs; events: $OUT/events.log"
} | tee "$OUT/report.txt"
[ $status -eq 0 ] || { echo "netns: a process did not exit cleanly (see $OUT/logs, $OUT/events.log)" >&2; exit 1; }
exit $inject_status
