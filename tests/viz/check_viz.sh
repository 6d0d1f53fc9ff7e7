#!/usr/bin/env bash
# The offline chain's recordings (the scenario, robot_node's and fusion_server's) through
# sensornet-viz, then every visualisation message decoded with the npm packages Foxglove itself
# uses and checked against the raw message it was made from (js/check_viz.cjs).
#   check_viz.sh SENSORNET_VIZ NPM_DIR OFFLINE_DIR OUT_DIR
# Exit 77 (ctest: skipped) when node or the npm packages are missing.
set -euo pipefail
viz=$1 npm=$2 offline=$3 out=$4
here=$(cd "$(dirname "$0")" && pwd)
command -v node > /dev/null || { echo "check_viz: node not found: skipped"; exit 77; }
mkdir -p "$out"
"$viz" "$offline/rooms.mcap" "$offline/robot_a/robot.mcap" "$offline/fusion_a/fusion.mcap" \
  -o "$out/viz.mcap" --quiet
exec node "$here/js/check_viz.cjs" "$npm" "$out/viz.mcap"
