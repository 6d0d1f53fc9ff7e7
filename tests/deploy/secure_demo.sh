#!/usr/bin/env bash
# ctest deploy.secure_demo.VENDOR: `SENSORNET_SECURE=1 make demo` (deploy/demo.sh), shortened
# to the first 110 m of the path and its first two sensors (as record.demo_replay), every
# process on VENDOR with its own identity from the PKI the demo makes, while two
# unauthenticated participants of the same vendor sit on the same domain: a sensor_node
# publishing as "intruder" where the first sensor stands, and a sensornet-record. Checks that:
#   - the demo made the PKI (`sensornet-pki check` passes on it) and exited 0;
#   - every sensor locked within TOL_M metres and TOL_DEG degrees of its true pose;
#   - the recording (the recorder's identity may read every topic) holds the sensors' scans
#     and the robot's map;
#   - fusion_server never heard of the intruder, and the unauthenticated recorder got
#     nothing of the deployment's (its only messages are the intruder's own).
# usage: secure_demo.sh SOURCE_DIR BUILD_DIR VENDOR
set -euo pipefail
SOURCE=$1
BUILD=$2
VENDOR=$3
TOL_M=0.30
TOL_DEG=2.0
# shellcheck source=../../deploy/lib/topology.sh
source "$SOURCE/deploy/lib/topology.sh"
sn_lease_domain
DATA=$(sn_find_data "$SOURCE")
OUT=$(mktemp -d "$BUILD/tests/deploy/secure-demo-$VENDOR.XXXXXX")
# shellcheck source=checks.sh
. "$(dirname "$0")/checks.sh"

PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2> /dev/null || true; done; }
trap cleanup EXIT
# The intruders start first: everything they could get, they would get from the start.
read -r _ x y t _ <<< "$(sn_sensors 1 "$DATA" 110)"
sn_write_sensor "$OUT/intruder.yaml" intruder "$x" "$y" "$t" 9 "$DATA" \
  "dds: {vendor: $VENDOR, domain: $DOMAIN, loopback: true}"
"$BUILD/sensor_node/sensor_node" --config "$OUT/intruder.yaml" > "$OUT/intruder.log" 2>&1 &
INTRUDER=$!
PIDS+=("$INTRUDER")
"$BUILD/tools/record/sensornet-record" -o "$OUT/intruder.mcap" --dds "$VENDOR" --domain "$DOMAIN" \
  --loopback --quiet --viz > "$OUT/intruder-record.log" 2>&1 &
EAVESDROPPER=$!
PIDS+=("$EAVESDROPPER")

rc=0
SENSORNET_SECURE=1 SENSORNET_DEMO_VENDOR=$VENDOR SENSORNET_DOMAIN=$DOMAIN \
  SENSORNET_DEMO_SENSORS=2 SENSORNET_DEMO_PATH_M=110 SENSORNET_BRIDGE_PORT=0 \
  SENSORNET_DEMO_OUT="$OUT/demo" "$SOURCE/deploy/demo.sh" "$BUILD" 2>&1 | tee "$OUT/demo.log" ||
  rc=${PIPESTATUS[0]}
kill -TERM "$INTRUDER" "$EAVESDROPPER"
wait "$INTRUDER" || true
eavesdropper_rc=0
wait "$EAVESDROPPER" || eavesdropper_rc=$?
trap - EXIT

check "the demo exited 0 (status $rc)" [ "$rc" -eq 0 ]
check "the demo ran secured on $VENDOR" grep -q "DDS Security on ($VENDOR)" "$OUT/demo.log"
check "sensornet-pki check passes on the demo's PKI" \
  "$BUILD/tools/pki/sensornet-pki" --log-level warn check "$OUT/demo/pki"
n=$(awk -F, 'NR > 1' "$OUT/demo/poses.csv" | wc -l)
check "the pose table lists 2 sensors" [ "$n" -eq 2 ]
while IFS=, read -r id state _ _ _ _ _ _ err head; do
  check "$id locked ($state), $err m and $head deg from its true pose" \
    awk -v s="$state" -v e="$err" -v h="$head" -v m="$TOL_M" -v d="$TOL_DEG" \
    'BEGIN { exit !(s == "locked" && e + 0 <= m && (h < 0 ? -h : h) <= d) }'
done < <(awk 'NR > 1' "$OUT/demo/poses.csv")
info=$("$BUILD/tools/info/sensornet-info" "$OUT/demo/recording.mcap")
count() { awk -v t="$2" '$1 == t { print $4; exit }' <<< "$1"; }
scans=$(count "$info" sensornet/sensor/scan)
maps=$(count "$info" sensornet/robot/map)
check "the recording holds the sensors' scans (${scans:-0})" [ "${scans:-0}" -gt 100 ]
check "the recording holds the robot's maps (${maps:-0})" [ "${maps:-0}" -gt 10 ]
check "fusion_server never named the intruder" \
  bash -c '! grep -q intruder "$1"' - "$OUT/demo/logs/fusion_server.log"
check "the unauthenticated recorder exited 0 (status $eavesdropper_rc)" [ "$eavesdropper_rc" -eq 0 ]
# Channels with messages: the raw topics, and the visualisation's per-sensor ones.
heard=$("$BUILD/tools/info/sensornet-info" "$OUT/intruder.mcap" | awk '$4 > 0 && $5 == "msgs" { print $1 }')
foreign=$(grep -E '^sensornet/(robot|fusion)/|^/sensors/' <<< "$heard" | grep -v '^/sensors/intruder/' || true)
check "the unauthenticated recorder got nothing of the deployment's (${foreign:-nothing})" [ -z "$foreign" ]
check "the unauthenticated recorder heard the intruder's scans, so it was listening" \
  grep -q '^/sensors/intruder/scan$' <<< "$heard"
if [ $fail -eq 0 ]; then rm -rf "$OUT"; else echo "outputs kept in $OUT" >&2; fi
exit $fail
