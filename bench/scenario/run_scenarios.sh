#!/usr/bin/env bash
# Scenarios (i) and (ii) of the fusion_server issue, end to end through sensornet-scenario,
# with the baselines measured in the same run: for (i) the original system's method
# (point-to-point ICP of the local map from the guess, on the same final maps), for both
# the robot map's own error (FastSLAM's ATE against the truth, unaligned: a sensor placed
# in the robot's map cannot be closer to the truth than the map is), and, with
# --against-world, the registration alone against the true world.
#   bench/scenario/run_scenarios.sh BUILD_DIR [--against-world]
set -euo pipefail
BUILD=${1:-build}
AGAINST_WORLD=${2:-}
cd "$(dirname "$0")/../.."
OUT=$(mktemp -d /tmp/sensornet-scenarios.XXXXXX)
run() {  # name file [run overrides]
  local name=$1 file=$2 extra=${3:-}
  local yaml="$OUT/$name.yaml"
  # The scenario with absolute paths (so it may live elsewhere) and optional run overrides.
  local dir
  dir=$(cd "$(dirname "$file")" && pwd)
  sed -E "s@^( +)(carmen|yaml|image): ([^/ ][^ ]*)@\\1\\2: $dir/\\3@" "$file" > "$yaml"
  if [ -n "$extra" ]; then
    sed -i '/^run:/,$d' "$yaml"
    printf "run:\n%s\n" "$extra" >> "$yaml"
  fi
  /usr/bin/time -f "%e s wall, %U s user, %M KB max RSS" \
    "$BUILD/tools/scenario/sensornet-scenario" "$yaml" --out "$OUT/$name" --quiet > "$OUT/$name.txt" 2> "$OUT/$name.time"
  local s="$OUT/$name/summary.json"
  echo "-- $name ($(tail -1 "$OUT/$name.time"))"
  cat "$OUT/$name.txt"
  jq -r '"locked \(.locked)/\(.total), wrong (>0.3 m) \(.locked_wrong); position error mean \(.position_error_m.mean*1000|floor) mm, max \(.position_error_m.max*1000|floor) mm; heading mean \(.heading_error_deg.mean*100|floor/100) deg, max \(.heading_error_deg.max*100|floor/100) deg"' "$s"
  jq -r '"within 50 mm and 1 deg: \([.sensors[] | select(.state=="locked" and .position_error_m<=0.05 and .heading_error_deg<=1)] | length) of \(.total)"' "$s"
  jq -r '"robot map (FastSLAM) ATE: \(.robot.ate_rmse_m*1000|floor) mm aligned, \(.robot.unaligned_rmse_m*1000|floor) mm unaligned (baseline: the map the sensors are placed in)"' "$s"
  jq -r 'if .baseline_point_to_point_icp.position_error_m then "original method (point-to-point ICP from the guess): mean \(.baseline_point_to_point_icp.position_error_m.mean*1000|floor) mm, max \(.baseline_point_to_point_icp.position_error_m.max*1000|floor) mm -> ours is \(.baseline_point_to_point_icp.position_error_m.mean / .position_error_m.mean * 10 | floor / 10)x better on the mean" else empty end' "$s"
  jq -r '"registration (search + ICP + refinement), \(.timings.registration_ms.count) runs: median \(.timings.registration_ms.median*10|floor/10) ms, mean \(.timings.registration_ms.mean*10|floor/10) ms, p95 \(.timings.registration_ms.p95*10|floor/10) ms (target 20 ms: median \(.timings.registration_ms.median/20*100|floor/100)x)"' "$s"
}
run rooms-loop deploy/scenarios/rooms-loop.yaml
run intel-20 deploy/scenarios/intel-20.yaml
if [ "$AGAINST_WORLD" = "--against-world" ]; then
  run rooms-loop-vs-world deploy/scenarios/rooms-loop.yaml "  register_against_world: true"
  run intel-20-vs-world deploy/scenarios/intel-20.yaml "  register_against_world: true"
fi
echo "outputs in $OUT"
