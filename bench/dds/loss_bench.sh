#!/usr/bin/env bash
# Delivery of a 58 kB local map over a lossy link, every vendor pair, at 0, 5, 10 and 20 %
# packet loss: the datagram limit of the path MTU (what every node now uses) against the
# vendors' own (Fast DDS: one 64 kB datagram, Cyclone: 14.7 kB ones), measured in the same
# run. Each case runs in a network namespace of its own whose loopback has Ethernet's MTU
# (1500) and drops LOSS % of the packets (netem, else HTB + BPF: deploy/lib/loss.sh), so
# both directions lose, as on a bad radio link. Needs root.
#
#   bench/dds/loss_bench.sh BUILD_DIR [MAPS]      (MAPS per case, default 10, 1 s apart)
#
# Prints one row per pair and loss: maps delivered of sent, p50/p90/max one-way latency, and
# the p50 as a ratio to the same pair's at 0 % loss.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$(cd "${1:?usage: loss_bench.sh BUILD_DIR [MAPS]}" && pwd)
MAPS=${2:-10}
BIN=$BUILD/bench/sensornet-dds-loss-bench
[ -x "$BIN" ] || { echo "loss bench: $BIN not built" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "loss bench: needs root (ip netns, tc)" >&2; exit 2; }
# shellcheck source=deploy/lib/loss.sh
. "$ROOT/deploy/lib/loss.sh"

NS=sn-loss-$$
cleanup() { ip netns del "$NS" 2> /dev/null || true; }
trap cleanup EXIT

# run_case WRITER READER LOSS MAX: "delivered N sent M p50 X p90 Y max Z (measured loss)"
run_case() {
  cleanup
  ip netns add "$NS"
  ip -n "$NS" link set lo mtu 1500 up
  LOSS=$3
  [ "$LOSS" = 0 ] || add_loss "$NS" lo
  local out
  out=$(ip netns exec "$NS" "$BIN" --writer "$1" --reader "$2" --max-message "$4" --maps "$MAPS" | tail -n 1)
  if [ "$LOSS" = 0 ]; then echo "$out (no loss)"; else echo "$out ($(loss_text "$NS" lo))"; fi
}

echo "# loss bench $(date -u +%Y-%m-%dT%H:%MZ), $MAPS maps of 58 kB per case, 1 s apart"
printf '| writer -> reader | datagrams | loss | delivered | p50 ms | p90 ms | max ms | p50 / p50 at 0 %% | measured loss |\n'
printf '|---|---|---:|---:|---:|---:|---:|---:|---|\n'
for pair in "fastdds fastdds" "fastdds cyclonedds" "cyclonedds fastdds" "cyclonedds cyclonedds"; do
  read -r w r <<< "$pair"
  for max in 0 65000; do
    label=$([ "$max" = 0 ] && echo "path MTU (1472 B)" || echo "vendor's own")
    base=""
    for loss in 0 5 10 20; do
      line=$(run_case "$w" "$r" "$loss" "$max")
      read -r _ got _ sent _ p50 _ p90 _ worst rest <<< "$line"
      [ -n "$base" ] || base=$p50
      ratio=$(awk -v a="$p50" -v b="$base" 'BEGIN { if (a < 0 || b <= 0) print "—"; else printf "%.1fx", a / b }')
      fmt() { awk -v v="$1" 'BEGIN { if (v < 0) print "—"; else printf "%.1f", v }'; }
      printf '| %s -> %s | %s | %s %% | %s/%s | %s | %s | %s | %s | %s |\n' "$w" "$r" "$label" "$loss" \
        "$got" "$sent" "$(fmt "$p50")" "$(fmt "$p90")" "$(fmt "$worst")" "$ratio" "${rest//[()]/}"
    done
  done
done
