#!/usr/bin/env bash
# Generated scenarios end to end (issue 13's measure of wrong locks): for each template
# scenario and seed, sensornet-scenario --generate places the sensors as a person would,
# then the scenario runs; per run it prints the sensors locked, those locked more than
# 0.3 m from the truth (summary.json's locked_wrong), and the worst of them.
#   bench/scenario/run_generated.sh BUILD_DIR [SENSORS] [SEEDS] [TEMPLATE...]
#   e.g. bench/scenario/run_generated.sh build 14 "1 2 3 4 5" deploy/scenarios/intel-20.yaml
set -euo pipefail
BUILD=$(realpath "${1:-build}")
SENSORS=${2:-14}
SEEDS=${3:-"1 2 3"}
shift $(( $# > 3 ? 3 : $# ))
cd "$(dirname "$0")/../.."
TEMPLATES=("$@")
[ ${#TEMPLATES[@]} -gt 0 ] || TEMPLATES=(deploy/scenarios/intel-20.yaml)
OUT=$(mktemp -d /tmp/sensornet-generated.XXXXXX)
total_locked=0
total_wrong=0
for t in "${TEMPLATES[@]}"; do
  name=$(basename "$t" .yaml)
  for seed in $SEEDS; do
    yaml="$OUT/$name-s$seed.yaml"
    "$BUILD/tools/scenario/sensornet-scenario" "$t" --generate "$yaml" --sensors "$SENSORS" \
      --seed "$seed" > "$OUT/$name-s$seed.placement.txt"
    /usr/bin/time -f "%e s wall" "$BUILD/tools/scenario/sensornet-scenario" "$yaml" \
      --out "$OUT/$name-s$seed" --quiet > "$OUT/$name-s$seed.txt" 2> "$OUT/$name-s$seed.time"
    s="$OUT/$name-s$seed/summary.json"
    locked=$(jq -r '.locked' "$s")
    wrong=$(jq -r '.locked_wrong' "$s")
    total_locked=$((total_locked + locked))
    total_wrong=$((total_wrong + wrong))
    jq -r --arg n "$name seed $seed" --arg t "$(tail -1 "$OUT/$name-s$seed.time")" \
      '"\($n): locked \(.locked)/\(.total), wrong (> 0.3 m) \(.locked_wrong)\([.sensors[] | select(.state=="locked" and .position_error_m > 0.3) | " \(.id) \(.position_error_m*10|floor/10) m"] | join(",")); \($t)"' "$s"
  done
done
echo "all: $total_wrong of $total_locked locks wrong (> 0.3 m); files in $OUT"
