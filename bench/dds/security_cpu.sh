#!/usr/bin/env bash
# CPU of one sensor_node at 10 Hz with DDS Security off and with encryption, each vendor, in
# one run (issue 16). The sensor is the demo's s-corridor (a simulated URG-04LX, 10 Hz, in the
# Intel log's world: deploy/lib/topology.sh sn_write_sensor), its consumer a sensornet-record
# of the same vendor (role recorder, which reads every topic), so every scan, local map and
# status is encrypted and sent. Secured Fast DDS <-> Cyclone does not interoperate
# (docs/security.md): each vendor's pair is same-vendor.
#
#   bench/dds/security_cpu.sh BUILD_DIR [SECONDS]      (SECONDS per case, default 30)
#
# Each case: the recorder, then the sensor_node; once the recorder's message count grows (the
# sensor's samples arrive), 5 s of warm-up, then the sensor_node's utime + stime
# (/proc/PID/stat) over SECONDS as % of one core, its peak RSS (VmHWM) and what the recorder
# received per second in the window. Prints one row per vendor and mode with the CPU as a
# ratio to the same vendor's off row. A leased domain (sn_lease_domain), a temporary folder.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$(cd "${1:?usage: security_cpu.sh BUILD_DIR [SECONDS]}" && pwd)
WINDOW=${2:-30}
WARMUP=5
if ! [[ $WINDOW =~ ^[0-9]+$ ]] || [ "$WINDOW" -lt 1 ]; then
  echo "security cpu: SECONDS must be a count" >&2
  exit 2
fi
for bin in sensor_node/sensor_node tools/record/sensornet-record tools/pki/sensornet-pki; do
  [ -x "$BUILD/$bin" ] || { echo "security cpu: $BUILD/$bin not built" >&2; exit 2; }
done
# shellcheck source=deploy/lib/topology.sh
. "$ROOT/deploy/lib/topology.sh"
DATA=$(sn_find_data "$ROOT")
sn_lease_domain
TMP=$(mktemp -d /tmp/sensornet-security-cpu-XXXXXX)
PIDS=()
cleanup() {
  local p
  for p in "${PIDS[@]}"; do kill "$p" 2> /dev/null || true; done
  for p in "${PIDS[@]}"; do wait "$p" 2> /dev/null || true; done
  # Fast DDS leaves its shared-memory segments behind when a process is killed.
  if command -v fastdds > /dev/null; then fastdds shm clean > /dev/null 2>&1 || true; fi
  rm -rf "$TMP"
}
trap cleanup EXIT

read -r ID X Y THETA _ SEED <<< "$(sn_sensors 1)"
printf 'deployment: sensornet-security-cpu\ndomain: %s\nprotection: encrypt\nnodes:\n  - {name: %s, role: sensor}\n  - {name: recorder, role: recorder}\n' \
  "$DOMAIN" "$ID" > "$TMP/pki.yaml"
"$BUILD/tools/pki/sensornet-pki" --log-level warn init "$TMP/pki.yaml" "$TMP/pki" > "$TMP/pki.log" 2>&1 ||
  { cat "$TMP/pki.log" >&2; echo "security cpu: sensornet-pki failed" >&2; exit 1; }

CLK=$(getconf CLK_TCK)
ticks() { awk '{ print $14 + $15 }' "/proc/$1/stat"; }
hwm_kb() { awk '/^VmHWM:/ { print $2 }' "/proc/$1/status"; }
ms() { date +%s%3N; }
# The recorder's message count in its last progress line ("record: 3.0 s, 42 messages, ...").
recorded() { { grep -o '[0-9]* messages' "$1" || echo 0; } | tail -n 1 | cut -d' ' -f1; }

# stop PID...: SIGTERM, then waits for each (a clean exit: Fast DDS frees its shared memory).
stop() {
  local p
  for p in "$@"; do kill -TERM "$p" 2> /dev/null || true; done
  for p in "$@"; do wait "$p" 2> /dev/null || true; done
}

# run_case VENDOR MODE: prints "CPU_PCT RSS_MB MSG_PER_S" or "failed: WHY". Not in a
# subshell (its processes must be in PIDS for the trap): redirect its output.
run_case() {
  local vendor=$1 mode=$2 sec_yaml="" sec_flag=() log=$TMP/$1-$2
  if [ "$mode" = encrypt ]; then
    sec_yaml=", security: {folder: $TMP/pki/nodes/$ID}"
    sec_flag=(--security "$TMP/pki/nodes/recorder")
  fi
  sn_write_sensor "$log.yaml" "$ID" "$X" "$Y" "$THETA" "$SEED" "$DATA" \
    "dds: {vendor: $vendor, domain: $DOMAIN, loopback: true$sec_yaml}"
  "$BUILD/tools/record/sensornet-record" -o "$log.mcap" --dds "$vendor" --domain "$DOMAIN" \
    --loopback "${sec_flag[@]}" --progress 1 > "$log.record.log" 2>&1 &
  local record=$!
  PIDS+=("$record")
  "$BUILD/sensor_node/sensor_node" --config "$log.yaml" > "$log.sensor.log" 2>&1 &
  local sensor=$!
  PIDS+=("$sensor")
  # The sensor's samples reach the recorder: its count grows from one progress line to a later.
  local deadline=$(($(date +%s) + 60)) first="" now
  while :; do
    sleep 1
    kill -0 "$sensor" 2> /dev/null ||
      { echo "failed: sensor_node exited ($log.sensor.log)"; stop "$record"; return; }
    kill -0 "$record" 2> /dev/null ||
      { echo "failed: sensornet-record exited ($log.record.log)"; stop "$sensor"; return; }
    now=$(recorded "$log.record.log")
    if [ -z "$first" ]; then
      [ "$now" -gt 0 ] && first=$now
    elif [ "$now" -gt "$first" ]; then
      break
    fi
    [ "$(date +%s)" -lt "$deadline" ] ||
      { echo "failed: no sample reached the recorder in 60 s"; stop "$sensor" "$record"; return; }
  done
  sleep "$WARMUP"
  local t0 w0 m0 t1 w1 m1 hwm
  t0=$(ticks "$sensor"); w0=$(ms); m0=$(recorded "$log.record.log")
  sleep "$WINDOW"
  t1=$(ticks "$sensor"); w1=$(ms); m1=$(recorded "$log.record.log")
  hwm=$(hwm_kb "$sensor")
  kill -TERM "$sensor" 2> /dev/null || true
  wait "$sensor" || echo "security cpu: sensor_node $vendor $mode ended with an error ($log.sensor.log)" >&2
  kill -TERM "$record" 2> /dev/null || true
  wait "$record" || echo "security cpu: sensornet-record $vendor $mode ended with an error ($log.record.log)" >&2
  awk -v t="$((t1 - t0))" -v c="$CLK" -v w="$((w1 - w0))" -v k="$hwm" -v m="$((m1 - m0))" \
    'BEGIN { printf "%.2f %.1f %.1f\n", 100 * t / c / (w / 1000), k / 1024, m / (w / 1000) }'
}

echo "# sensor_node CPU with DDS Security $(date -u +%Y-%m-%dT%H:%MZ): $ID (simulated URG-04LX, 10 Hz), ${WINDOW} s per case after ${WARMUP} s of warm-up, domain $DOMAIN, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-11s %-8s %18s %8s %8s %16s\n' vendor mode "CPU % of one core" "/ off" "RSS MB" "recorded msg/s"
for vendor in fastdds cyclonedds; do
  off=""
  for mode in off encrypt; do
    run_case "$vendor" "$mode" > "$TMP/result"
    result=$(cat "$TMP/result")
    if [[ $result == failed* ]]; then
      printf '%-11s %-8s %s\n' "$vendor" "$mode" "$result"
      continue
    fi
    read -r cpu rss rate <<< "$result"
    [ "$mode" = off ] && off=$cpu
    ratio=$(awk -v a="$cpu" -v b="$off" 'BEGIN { if (b == "" || b <= 0) print "-"; else printf "%.2fx", a / b }')
    printf '%-11s %-8s %18s %8s %8s %16s\n' "$vendor" "$mode" "$cpu" "$ratio" "$rss" "$rate"
  done
done
