# shellcheck shell=bash
# Sourced by deploy/demo.sh and deploy/netns/run.sh: the demo topology (sensors, path,
# configs, the pose table) as functions, so that each run needs only its own `dds:` lines and
# process handling.
# Every function writes to the files it is given; none starts a process.

# Eight of intel-20's sensors along the first part of the path: id x y theta vendor seed.
# In path order, vendors alternating, so the first N of them are half on each vendor.
SN_SENSORS_ALL="s-corridor 5.22 -18.23 -2.53 fastdds 1
w-room-m -9.18 -12.97 -1.75 cyclonedds 2
n-room-e 4.62 5.48 -1.68 fastdds 3
inner-ne 5.82 -1.42 -0.09 cyclonedds 4
ne-hall 10.02 0.38 1.02 fastdds 5
e-corridor 14.07 -8.18 0.09 cyclonedds 6
e-room-n 17.68 -5.62 1.73 fastdds 7
e-room-s 18.13 -12.67 -2.05 cyclonedds 8"

# sn_lease_domain: sets DOMAIN to a DDS domain in [100, 232] leased (flock on LEASE_FD,
# dropped by the kernel however the script exits) on the same lock files the tests use, so
# parallel runs and ctest -j never share a domain.
sn_lease_domain() {
  local id
  mkdir -p /tmp/sensornet-test-domains
  chmod 1777 /tmp/sensornet-test-domains 2> /dev/null || true
  for id in $(seq 100 232); do
    exec {LEASE_FD}<> "/tmp/sensornet-test-domains/$id.lock"
    if flock -n "$LEASE_FD"; then DOMAIN=$id; return 0; fi
    exec {LEASE_FD}<&-
  done
  echo "every DDS domain in [100, 232] is leased" >&2
  return 1
}

# sn_find_data ROOT: the Intel log (the world every simulated node sees), as demo.sh finds it.
sn_find_data() {
  local data="$1/data/carmen/intel-corrected.log.gz"
  [ -f "$data" ] || { echo "the Intel log is missing ($data)" >&2; return 1; }
  echo "$data"
}

# sn_sensors N [DATA [PATH_M]]: N sensor lines: the eight of SN_SENSORS_ALL placed by hand
# (their first N), or past eight (with DATA), N along the robot's path
# (sn_sensors_along_path). N out of 1..240 (the namespace run's addresses), or past eight
# without DATA, is an error naming the range: never a silent cap.
SN_MAX_SENSORS=240
sn_sensors() {
  local max
  max=$(wc -l <<< "$SN_SENSORS_ALL")
  if ! [[ $1 =~ ^[0-9]+$ ]] || [ "$1" -lt 1 ] || [ "$1" -gt "$SN_MAX_SENSORS" ] ||
    { [ "$1" -gt "$max" ] && [ -z "${2:-}" ]; }; then
    echo "SENSORNET_DEMO_SENSORS=$1: the demo topology has 1 to $SN_MAX_SENSORS sensors (deploy/lib/topology.sh)" >&2
    return 2
  fi
  if [ "$1" -le "$max" ]; then
    head -n "$1" <<< "$SN_SENSORS_ALL"
  else
    sn_sensors_along_path "$2" "$1" "${3:-250}"
  fi
}

# sn_sensors_along_path DATA N [PATH_M [SEED]]: N sensor lines (as SN_SENSORS_ALL: id x y
# theta vendor seed) for a building with more sensors than the eight placed by hand: at N
# equal steps of arc length along the first PATH_M (250) m of the log's path, the part the
# simulated robot drives (so every one stands in free space the robot maps), each facing a
# random heading (SEED, 1), vendors alternating. Ids s001, s002, ...
sn_sensors_along_path() {
  local data=$1 n=$2 path_m=${3:-250} seed=${4:-1}
  zcat "$data" | awk -v n="$n" -v max="$path_m" -v seed="$seed" '
    /^FLASER/ && !done { k = $2; x = $(k + 3); y = $(k + 4)
      if (m > 0) { len += sqrt((x - px[m])^2 + (y - py[m])^2); if (len > max) { done = 1; next } }
      m++; px[m] = x; py[m] = y; s[m] = len }
    END { srand(seed); j = 1
      for (i = 0; i < n; i++) {
        want = (i + 0.5) * len / n
        while (j < m && s[j] < want) j++
        printf "s%03d %.2f %.2f %.2f %s %d\n", i + 1, px[j], py[j], (2 * rand() - 1) * 3.14159, \
          (i % 2 == 0 ? "fastdds" : "cyclonedds"), i + 1 } }'
}

# sn_write_sim_robot FILE DATA FACTOR DDS_LINE [PATH_M [READERS]]: the simulated robot
# driving the log's poses as waypoints (like a differential drive), up to PATH_M (250) m of
# path, at FACTOR x real time, once READERS (1) readers of its scans and odometry matched
# (robot_node; a recorder is one more: the recording then starts with the first scan).
sn_write_sim_robot() {
  local file=$1 data=$2 factor=$3 dds_line=$4 path_m=${5:-250} readers=${6:-1} waypoints first_theta
  # (awk reads to the end: an early exit would kill zcat with SIGPIPE under pipefail.)
  waypoints=$(zcat "$data" | awk -v max="$path_m" '/^FLASER/ && !done { n = $2; x = $(n + 3); y = $(n + 4);
      if (have) { d = sqrt((x - px)^2 + (y - py)^2); if (d < 0.05) next; len += d }
      if (len > max) { done = 1; next }
      printf "%s[%.3f, %.3f]", (have ? ", " : ""), x, y; px = x; py = y; have = 1 }')
  first_theta=$(zcat "$data" | awk '/^FLASER/ && !done { n = $2; print $(n + 5); done = 1 }')
  cat > "$file" <<YAML
robot_id: robot
log_level: warn
world: {carmen: $data}
path:
  waypoints: [$waypoints]
  initial_heading: $first_theta
  speed: 0.5
# The lidar spins like a real one (each beam cast at its own time); robot_node corrects the
# motion distortion.
lidar: {scan_every: 4, distortion: true}
realtime: true
realtime_factor: $factor
wait_for_reader: 30
wait_for_readers: $readers
progress_interval: 0
$dds_line
YAML
}

# sn_write_robot FILE DDS_LINE [BACKEND]: robot_node, live. BACKEND on: its default SLAM,
# the back end; off (the default here): FastSLAM alone. Off for the demo and the netns run
# because their replays must give the live run's estimates (record.demo_replay): with the
# back end, one CI run's replays agreed with each other to the bit but one sensor ended
# 54 mm from the live run's (the test allows 50) and the global maps 99.02 % alike (99 %
# asked): the live back end's map sequence is not yet what a replay reproduces.
sn_write_robot() {
  local enabled=false
  [ "${3:-off}" = on ] && enabled=true
  printf 'log_level: warn\n%s\nbackend: {enabled: %s}\n' "$2" "$enabled" > "$1"
}

# sn_write_fusion FILE STATE_DIR MAP_DIR DDS_LINE [JOINING]: fusion_server, state saved every
# 5 s. JOINING on: the map joining with the robot's back end (fusion.joining).
sn_write_fusion() {
  local joining=false
  [ "${5:-off}" = on ] && joining=true
  cat > "$1" <<YAML
log_level: info
server: {robot_id: robot, state_dir: $2, output_dir: $3, save_period_s: 5.0}
fusion: {joining: {enabled: $joining}}
$4
YAML
}

# sn_write_sensor FILE ID X Y THETA SEED WORLD DDS_LINE [LOG_LEVEL [SCAN_INTERVAL]]: a
# simulated URG-04LX (SCAN_INTERVAL: revolutions skipped between scans, 0..9; default 0).
# WORLD: a corrected CARMEN log (the sensor builds the world from it) or a map's YAML
# (sn_build_world's, built once for many sensors).
sn_write_sensor() {
  local world="{carmen: $7}"
  [[ $7 != *.yaml ]] || world="{yaml: $7}"
  cat > "$1" <<YAML
node_id: $2
log_level: ${9:-warn}
$8
source:
  type: sim
  sim:
    world: $world
    pose: [$3, $4, $5]
    seed: $6
    realtime: true
    scan_interval: ${10:-0}
YAML
}

# sn_build_world BUILD_DIR DATA DIR: the world of the log DATA, built once as DIR/world.yaml
# (+ PGM) at the resolution a sensor would build it at; prints the YAML's path. For many
# sensors on one machine: each building its own from the log costs ~0.1 s of CPU at start.
sn_build_world() {
  mkdir -p "$3"
  "$1/tools/sensornet-world" --carmen "$2" --out "$3" --name world --log-level warn \
    > "$3/world.log" 2>&1 || { cat "$3/world.log" >&2; return 1; }
  echo "$3/world.yaml"
}

# sn_pose_table STATE_YAML SENSOR_LINES CSV: prints fusion_server's estimate of each sensor
# (the map joining's pose where it gave one, as published) against its true pose (as demo.sh does) and writes the same as CSV
# (id,state,true_x,true_y,true_theta,est_x,est_y,est_theta,error_m,heading_error_deg).
sn_pose_table() {
  local state=$1 sensors=$2 csv=$3
  [ -f "$state" ] || state=/dev/null  # no state written: every sensor shows as unknown
  echo "id,state,true_x,true_y,true_theta,est_x,est_y,est_theta,error_m,heading_error_deg" > "$csv"
  printf '%-12s %-10s %22s %22s %9s %9s\n' sensor state "true (x, y, deg)" "estimate (x, y, deg)" "error_mm" "head_deg"
  local id x y t _vendor _seed
  while read -r id x y t _vendor _seed; do
    awk -v id="$id" -v tx="$x" -v ty="$y" -v tt="$t" -v csv="$csv" '
      function wrap(a) { while (a > 180) a -= 360; while (a <= -180) a += 360; return a }
      function abs(a) { return a < 0 ? -a : a }
      /^  - / { cur = "" } / id: / { cur = $NF } cur == id && / state: / { state = $NF }
      cur == id && / pose: / { gsub(/[\[\],]/, " "); ex = $2; ey = $3; et = $4 }
      cur == id && / joint_pose: / { gsub(/[\[\],]/, " "); jx = $2; jy = $3; jt = $4 }
      END {
        if (jx != "") { ex = jx; ey = jy; et = jt }  # published at its joint pose
        if (state == "") state = "unknown";
        if (ex == "") {
          printf "%-12s %-10s (%6.2f, %6.2f, %6.1f) %22s %9s %9s\n", id, state, tx, ty, tt * 57.2958, "-", "-", "-"
          printf "%s,%s,%s,%s,%s,,,,,\n", id, state, tx, ty, tt >> csv
          exit
        }
        err = sqrt((ex - tx)^2 + (ey - ty)^2); head = abs(wrap((et - tt) * 57.2958))
        printf "%-12s %-10s (%6.2f, %6.2f, %6.1f) (%6.2f, %6.2f, %6.1f) %9.1f %9.2f\n", id, state,
          tx, ty, tt * 57.2958, ex, ey, et * 57.2958, 1000 * err, head
        printf "%s,%s,%s,%s,%s,%.4f,%.4f,%.4f,%.4f,%.3f\n", id, state, tx, ty, tt, ex, ey, et, err, head >> csv
      }' "$state"
  done <<< "$sensors"
}
