#!/usr/bin/env bash
# Generated scenarios end to end (issue 13's measure of wrong locks): for each template
# scenario and seed, sensornet-scenario --generate places the sensors as a person would,
# then the scenario runs; per run it prints the sensors locked, those locked wrong (more
# than 0.3 m or 5 deg from the truth), how many are within 50 mm and 1 deg, the error,
# the time to lock and the registration time (summary.json; each attempt is in the run's
# registrations.jsonl).
#   bench/scenario/run_generated.sh BUILD_DIR [SENSORS] [SEEDS] [TEMPLATE...]
#   e.g. bench/scenario/run_generated.sh build 14 "1 2 3 4 5" deploy/scenarios/intel-20.yaml
# GENERATE_FLAGS is passed to each --generate (e.g. "--jamb-share 0.25"), SCENARIO_FLAGS to
# each run, e.g. SCENARIO_FLAGS=--joint-graph: the robot maps with
# its back end and, at the end, the locked sensors go into its graph (fusion/joint_graph.hpp);
# each line then also gives the figures out of that graph and the robot's ATE with and
# without it.
set -euo pipefail
BUILD=$(realpath "${1:-build}")
SENSORS=${2:-14}
SEEDS=${3:-"1 2 3"}
shift $(( $# > 3 ? 3 : $# ))
cd "$(dirname "$0")/../.."
TEMPLATES=("$@")
[ ${#TEMPLATES[@]} -gt 0 ] || TEMPLATES=(deploy/scenarios/intel-20.yaml)
OUT=$(mktemp -d /tmp/sensornet-generated.XXXXXX)
# One line per run: sensors locked; locked wrong (> 0.3 m or > 5 deg from the truth, issue
# 13's rule) and which; locked within 50 mm and 1 deg; mean and max position error of the
# locked; median time to the first lock; median registration time.
REPORT="$OUT/report.jq"
cat > "$REPORT" <<'JQ'
def median: sort | if length == 0 then null else .[length / 2 | floor] end;
def r(k): if . == null then "-" else (. * k | round) / k end;
[.sensors[] | select(.state == "locked")] as $l
| [$l[] | select(.position_error_m > 0.3 or .heading_error_deg > 5)] as $w
| "\($n): locked \($l | length)/\(.total), wrong \($w | length)"
  + ([$w[] | " \(.id) \(.position_error_m | r(10)) m"] | join(","))
  + ", within 50 mm/1 deg \([$l[] | select(.position_error_m <= 0.05 and .heading_error_deg <= 1)] | length)"
  + ", error mean \(if ($l | length) > 0 then ([$l[].position_error_m] | add / length * 1000 | r(1)) else "-" end) mm"
  + " max \([$l[].position_error_m] | max | if . == null then null else . * 1000 end | r(1)) mm"
  + ", median lock \([$l[].locked_after_s] | median | r(1)) s"
  + ", registration median \(.timings.registration_ms.median | r(10)) ms"
  + ", robot ATE \(.robot.ate_rmse_m * 1000 | r(1)) mm"
  + (if .joint == null then "" else
      "; joint graph: wrong \(.joint.locked_wrong), within 50 mm/1 deg \(.joint.locked_within_50mm_1deg)"
      + ", error mean \(.joint.position_error_m.mean | if . == null then null else . * 1000 end | r(1)) mm"
      + " max \(.joint.position_error_m.max | if . == null then null else . * 1000 end | r(1)) mm"
      + ", robot ATE \(.joint.robot.ate_rmse_m * 1000 | r(1)) mm, \(.joint.sensor_edges) edges" end)
  + "; \($t)"
JQ
total_locked=0
total_wrong=0
for t in "${TEMPLATES[@]}"; do
  name=$(basename "$t" .yaml)
  for seed in $SEEDS; do
    yaml="$OUT/$name-s$seed.yaml"
    "$BUILD/tools/scenario/sensornet-scenario" "$t" --generate "$yaml" --sensors "$SENSORS" \
      --seed "$seed" ${GENERATE_FLAGS:-} > "$OUT/$name-s$seed.placement.txt"
    # shellcheck disable=SC2086
    /usr/bin/time -f "%e s wall" "$BUILD/tools/scenario/sensornet-scenario" "$yaml" ${SCENARIO_FLAGS:-} \
      --out "$OUT/$name-s$seed" --quiet > "$OUT/$name-s$seed.txt" 2> "$OUT/$name-s$seed.time"
    s="$OUT/$name-s$seed/summary.json"
    locked=$(jq -r '.locked' "$s")
    wrong=$(jq -r '[.sensors[] | select(.state == "locked" and (.position_error_m > 0.3 or .heading_error_deg > 5))] | length' "$s")
    total_locked=$((total_locked + locked))
    total_wrong=$((total_wrong + wrong))
    jq -r --arg n "$name seed $seed" --arg t "$(tail -1 "$OUT/$name-s$seed.time")" -f "$REPORT" "$s"
  done
done
echo "all: $total_wrong of $total_locked locks wrong (> 0.3 m or > 5 deg); files in $OUT"
