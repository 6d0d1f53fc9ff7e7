#!/usr/bin/env bash
# ctest deploy.netns: deploy/netns/run.sh with every fault on (a sensor SIGKILLed and
# restarted, fusion_server SIGKILLed and restarted on its state dir, 10 % packet loss on
# another sensor's link: a Fast DDS one, whose 58 kB local maps now cross it as RTPS
# fragments below the MTU), then checks from its outputs that:
#   - discovery and data flow worked: fusion_server named every sensor, each sensor's data
#     reached fusion's link (traffic.csv) and its map is in the persisted state, and the
#     robot's map arrived (fusion_server locked sensors before the restart);
#   - the faults happened: events.log, the measured loss on the lossy link;
#   - fusion_server resumed from its state after the restart ("resumed N sensors", the
#     persisted locks republished);
#   - the restarted sensor came back: its second instance ran, and its data reached
#     fusion's link again;
#   - at the end every sensor is locked within TOL_M metres and TOL_DEG degrees of its true
#     pose (measured: 28-175 mm, <= 1.1 deg; docs/deploy.md);
#   - every process exited cleanly (run.sh's status) and no namespace of the run is left.
# Skipped (77) when network namespaces cannot be created here (not root, no CAP_SYS_ADMIN /
# CAP_NET_ADMIN, e.g. an unprivileged container): checked by trying `ip netns add`.
# usage: netns_run.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
SOURCE=$1
BUILD=$2
TOL_M=0.30
TOL_DEG=2.0

# shellcheck source=checks.sh
. "$(dirname "$0")/checks.sh"
require_netns deploy.netns

OUT=$(mktemp -d "$BUILD/tests/deploy/netns.XXXXXX" 2> /dev/null || mktemp -d /tmp/sensornet-netns-test.XXXXXX)

echo "deploy.netns: deploy/netns/run.sh --faults --out $OUT"
rc=0
"$SOURCE/deploy/netns/run.sh" --faults --out "$OUT" "$BUILD" 2>&1 | tee "$OUT/run.log" || rc=${PIPESTATUS[0]}
check "run.sh exited 0 (every process clean, every fault injected; status $rc)" [ "$rc" -eq 0 ]
RUN=$(sed -n 's/^netns: run \([0-9a-f]*\),.*/\1/p' "$OUT/run.log")
LOGS=$OUT/logs
EVENTS=$OUT/events.log
ids=$(awk -F, 'NR > 1 { print $1 }' "$OUT/poses.csv" 2> /dev/null || true)
n=$(echo "$ids" | grep -c . || true)
check "the pose table lists 8 sensors" [ "$n" -eq 8 ]

# Discovery and data flow.
for id in $ids; do
  check "fusion_server learnt $id" grep -q " $id: " "$LOGS/fusion_server.log"
  check "$id's map is in the persisted state" sh -c 'ls "$1"/state/maps/gen-*/"$2".yaml > /dev/null 2>&1' - "$OUT" "$id"
  bytes=$(awk -F, -v id="$id" '$1 == id { print $2 }' "$OUT/traffic.csv")
  # A sensor's scans alone are ~30 kB/s: over a ~2 min run, megabytes.
  check "$id sent data to fusion_server ($bytes bytes)" [ "${bytes:-0}" -gt 1000000 ]
done
check "the robot map arrived (a sensor locked before the fusion restart)" \
  grep -q ": locked at .*\[\(first\|growth\|periodic\|motion\|coverage\|confirm\)" "$LOGS/fusion_server.log"
check "the global map was written" [ -s "$OUT/map/global.png" ]

# The faults happened.
killed=$(sed -n 's/.*fault: \([^ ]*\) locked; SIGKILL sensor_node.*/\1/p' "$EVENTS")
check "a sensor was killed ($killed)" [ -n "$killed" ]
check "it was restarted" grep -q "fault: sensor_node $killed restarted" "$EVENTS"
check "fusion_server was SIGKILLed" grep -q "fault: state.yaml lists [0-9]* locked; SIGKILL fusion_server" "$EVENTS"
check "fusion_server was restarted" grep -q "fault: fusion_server restarted on the same state dir" "$EVENTS"
loss_ok() {  # both directions of the lossy link lost 5-15 % of their packets
  sed -n 's/.*loss (.*) on .*: from it .*(\([0-9.]*\) %); to it .*(\([0-9.]*\) %)$/\1 \2/p' "$EVENTS" |
    awk 'NF == 2 && $1 >= 5 && $1 <= 15 && $2 >= 5 && $2 <= 15 { ok = 1 } END { exit !ok }'
}
check "packet loss was in effect ($(grep -o 'loss (.*' "$EVENTS" || echo none))" loss_ok
lossy=$(sed -n "s/.*loss (.*) on \([^ ]*\)'s link.*/\1/p" "$EVENTS")
check "the lossy sensor (${lossy:-none}) is a Fast DDS one" grep -q "vendor: fastdds" "$OUT/config/${lossy:-none}.yaml"
# Its local map crossed the 10 % loss (before the fragments fit the MTU, it never did: the
# sensor stayed unregistered): fusion_server persisted it, and it locks below like the others.
check "the lossy sensor's local map reached fusion_server" sh -c 'ls "$1"/state/maps/gen-*/"$2".yaml > /dev/null 2>&1' - "$OUT" "${lossy:-none}"

# fusion_server resumed from its state.
locked_before=$(sed -n 's/.*fault: state.yaml lists \([0-9]*\) locked; SIGKILL fusion_server/\1/p' "$EVENTS")
resumed=$(sed -n 's/.*resumed \([0-9]*\) sensors from .*/\1/p' "$LOGS/fusion_server.2.log" 2> /dev/null || true)
check "the restarted fusion_server resumed ${resumed:-no} sensors (state listed ${locked_before:-?} locked)" \
  [ "${resumed:-0}" -ge "${locked_before:-1}" ]
republished=$(grep -c "\[resumed from the state\]" "$LOGS/fusion_server.2.log" 2> /dev/null || true)
check "it republished $republished persisted locks at once (>= ${locked_before:-?})" \
  [ "${republished:-0}" -ge "${locked_before:-1}" ]

# The restarted sensor came back.
check "$killed's second instance ran" grep -q "$killed: running on" "$LOGS/$killed.2.log"
after=$(awk -F, -v id="$killed.after_restart" '$1 == id { print $2 }' "$OUT/traffic.csv")
check "$killed's data reached fusion_server after its restart (${after:-0} bytes)" [ "${after:-0}" -gt 500000 ]

# Final estimates.
while IFS=, read -r id state _ _ _ _ _ _ err head; do
  check "$id locked, $(awk -v e="${err:-nan}" 'BEGIN { printf "%.0f mm", 1000 * e }') and ${head:-?} deg off (<= $TOL_M m, $TOL_DEG deg)" \
    awk -v s="$state" -v e="$err" -v h="$head" -v te=$TOL_M -v th=$TOL_DEG \
      'BEGIN { exit !(s == "locked" && e != "" && e + 0 <= te && h + 0 <= th) }'
done < <(tail -n +2 "$OUT/poses.csv")

# Cleanup: nothing of the run is left.
check "run id found in run.sh's output" [ -n "$RUN" ]
check "no namespace of run ${RUN:-?} is left" bash -c "! ip netns list | grep -q '^sn${RUN:-none}-'"

if [ $fail -ne 0 ]; then
  echo "deploy.netns: FAILED; outputs kept in $OUT" >&2
  exit 1
fi
rm -rf "$OUT"
echo "deploy.netns: passed"
