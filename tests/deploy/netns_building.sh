#!/usr/bin/env bash
# ctest deploy.netns_building: a building's worth of sensors the scalable way,
# deploy/netns/run.sh --sensors 24 --discovery unicast (each sensor in a network namespace of
# its own, multicast off, only fusion_server's and the robot's addresses as peers), and checks:
#   - fusion_server discovered every sensor ("ID: discovered") and holds every sensor's local
#     map in its persisted state (nothing a reliable topic promised was dropped);
#   - no sensor ever exchanged a packet with another sensor: while the run is up, every
#     sensor namespace's neighbour table holds the two servers' addresses and no other (a
#     unicast datagram to another sensor would have had to resolve its address first);
#   - every sensor fusion_server locked is within TOL_M metres and TOL_DEG degrees of its
#     true pose, and at least half are locked (sensors the robot passes last see the map
#     only as the run ends: bench/scale locks 44-45 of 50);
#   - every process exited cleanly.
# Skipped (77) where network namespaces cannot be created (not root).
# usage: netns_building.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
SOURCE=$1
BUILD=$2
N=24
TOL_M=0.30
TOL_DEG=2.0

# shellcheck source=checks.sh
. "$(dirname "$0")/checks.sh"
require_netns deploy.netns_building

OUT=$(mktemp -d "$BUILD/tests/deploy/netns-building.XXXXXX" 2> /dev/null || mktemp -d /tmp/sensornet-netns-building.XXXXXX)

echo "deploy.netns_building: deploy/netns/run.sh --sensors $N --discovery unicast --out $OUT"
SENSORNET_DEMO_PATH_M=120 "$SOURCE/deploy/netns/run.sh" --sensors "$N" --discovery unicast \
  --out "$OUT" "$BUILD" > "$OUT/run.log" 2>&1 &
RUN_PID=$!
FUSION_LOG=$OUT/logs/fusion_server.log
# (0 until fusion_server's log exists: grep -c prints nothing for a missing file.)
discovered() {
  local n
  n=$(grep -c "] s[0-9]*: discovered (" "$FUSION_LOG" 2> /dev/null || true)
  echo "${n:-0}"
}
# The neighbour tables, once fusion_server has discovered every sensor (or the run ended).
while kill -0 "$RUN_PID" 2> /dev/null && [ "$(discovered)" -lt "$N" ]; do sleep 1; done
RUN=$(sed -n 's/^netns: run \([0-9a-f]*\),.*/\1/p' "$OUT/run.log")
strangers=""
seen=0
for ns in $(ip netns list | awk -v pre="sn${RUN:-none}-s" 'index($1, pre) == 1 { print $1 }'); do
  seen=$((seen + 1))
  others=$(ip -n "$ns" neigh show dev eth0 2> /dev/null |
    awk '$1 != "10.77.0.2" && $1 != "10.77.0.3" { print $1 }' | tr '\n' ' ')
  [ -z "$others" ] || strangers="$strangers ${ns#sn"$RUN"-}: $others;"
done
rc=0
wait "$RUN_PID" || rc=$?
cat "$OUT/run.log"
check "run.sh exited 0 (every process clean; status $rc)" [ "$rc" -eq 0 ]
check "fusion_server discovered all $N sensors ($(discovered))" [ "$(discovered)" -eq "$N" ]
check "the neighbour tables of all $N sensor namespaces were read ($seen)" [ "$seen" -eq "$N" ]
check "no sensor resolved another sensor's address (${strangers:-none})" [ -z "$strangers" ]
ids=$(awk -F, 'NR > 1 { print $1 }' "$OUT/poses.csv" 2> /dev/null || true)
check "the pose table lists $N sensors" [ "$(echo "$ids" | grep -c .)" -eq "$N" ]
missing=""
for id in $ids; do
  ls "$OUT"/state/maps/gen-*/"$id".yaml > /dev/null 2>&1 || missing="$missing $id"
done
check "every sensor's local map is in fusion_server's persisted state (missing:${missing:- none})" [ -z "$missing" ]
locked=0
while IFS=, read -r id state _ _ _ _ _ _ err head; do
  [ "$state" = locked ] || continue
  locked=$((locked + 1))
  check "$id locked $(awk -v e="$err" 'BEGIN { printf "%.0f mm", 1000 * e }') and $head deg off (<= $TOL_M m, $TOL_DEG deg)" \
    awk -v e="$err" -v h="$head" -v te=$TOL_M -v th=$TOL_DEG 'BEGIN { exit !(e != "" && e + 0 <= te && h + 0 <= th) }'
done < <(tail -n +2 "$OUT/poses.csv")
check "at least half of the $N sensors locked ($locked)" [ $((2 * locked)) -ge "$N" ]

if [ $fail -ne 0 ]; then
  echo "deploy.netns_building: FAILED; outputs kept in $OUT" >&2
  exit 1
fi
rm -rf "$OUT"
echo "deploy.netns_building: passed"
