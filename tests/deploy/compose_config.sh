#!/usr/bin/env bash
# ctest deploy.compose_config: `docker-compose -f deploy/docker-compose.yml config`
# accepts the compose file (as CI does), and every config it passes to a node exists in
# deploy/config/ (mounted at /opt/sensornet/etc/sensornet). Skipped (77) without
# docker-compose (Debian package docker-compose, deploy/install-deps.sh).
# usage: compose_config.sh SOURCE_DIR
set -euo pipefail
SOURCE=$1
COMPOSE=$SOURCE/deploy/docker-compose.yml
if ! command -v docker-compose > /dev/null; then
  echo "compose_config: SKIPPED: docker-compose not found (apt-get install docker-compose, or deploy/install-deps.sh)"
  exit 77
fi
out=$(docker-compose -f "$COMPOSE" config 2>&1) || { echo "$out"; echo "compose_config: docker-compose config rejected $COMPOSE" >&2; exit 1; }
echo "compose_config: docker-compose config accepted $COMPOSE"

services=$(docker-compose -f "$COMPOSE" config --services)
echo "services: ${services//$'\n'/ }"
for s in fusion robot sim-robot; do
  echo "$services" | grep -qx "$s" || { echo "compose_config: no service $s" >&2; exit 1; }
done
[ "$(echo "$services" | grep -c '^sensor-')" -ge 2 ] || { echo "compose_config: fewer than 2 sensor services" >&2; exit 1; }

# Configs named in the resolved file exist in deploy/config/, and use real UDP.
fail=0
vendors=""
for c in $(echo "$out" | grep -o '/opt/sensornet/etc/sensornet/[A-Za-z0-9_./-]*\.yaml' | sort -u); do
  f=$SOURCE/deploy/config/${c#/opt/sensornet/etc/sensornet/}
  if [ ! -f "$f" ]; then echo "compose_config: $c: no $f" >&2; fail=1; continue; fi
  grep -qE '^  loopback: false' "$f" || { echo "compose_config: $f: dds.loopback is not false (containers talk over the bridge)" >&2; fail=1; }
  vendors="$vendors $(sed -n 's/^  vendor: \([a-z]*\).*/\1/p' "$f")"
  echo "ok $c"
done
for v in fastdds cyclonedds; do
  [[ " $vendors " == *" $v "* ]] || { echo "compose_config: no node on $v" >&2; fail=1; }
done
exit $fail
