#!/usr/bin/env bash
# The smoke demo (until the full system lands): a publisher node on $SENSORNET_DDS
# (default fastdds) and a subscriber node on the other vendor exchange scans, a map
# and status over loopback DDS, and print what was received.
set -euo pipefail
BUILD=${1:-build}
PUB_VENDOR=${SENSORNET_DDS:-fastdds}
case "$PUB_VENDOR" in
  fastdds) SUB_VENDOR=cyclonedds ;;
  cyclonedds) SUB_VENDOR=fastdds ;;
  *) echo "demo: SENSORNET_DDS must be fastdds or cyclonedds, not '$PUB_VENDOR'" >&2; exit 2 ;;
esac
DOMAIN=${SENSORNET_DOMAIN:-42}

echo "demo: publisher on $PUB_VENDOR, subscriber on $SUB_VENDOR, DDS domain $DOMAIN (loopback)"
"$BUILD/tools/sensornet-demo-subscriber" --dds "$SUB_VENDOR" --domain "$DOMAIN" --loopback --scans 25 &
SUB=$!
trap 'kill $SUB 2>/dev/null || true' EXIT
"$BUILD/tools/sensornet-demo-publisher" --dds "$PUB_VENDOR" --domain "$DOMAIN" --loopback --scans 30
wait $SUB
trap - EXIT
echo "demo: done: both nodes exited cleanly"
