#!/usr/bin/env bash
# A clone works on its own: copies the tracked tree (with the working tree's changes) to
# WORK/sensornet, where nothing is beside it, configures it as `make` does, builds a
# benchmark that reads the repository's data/ and runs its quick check, and asks the demo's
# topology where its world data is. Usage: self_contained.sh REPO WORK
set -euo pipefail
repo=$1 work=$2
rm -rf "$work"
mkdir -p "$work/sensornet"
copy=$work/sensornet
(cd "$repo" && git ls-files -z --cached --others --exclude-standard |
  tar --null --ignore-failed-read -T - -cf - 2> /dev/null) | tar -C "$copy" -xf -
[ ! -e "$work/shared" ] || { echo "self_contained: $work/shared exists" >&2; exit 1; }

# The demo finds its world in the copy's data/.
# shellcheck source=../../deploy/lib/topology.sh
. "$copy/deploy/lib/topology.sh"
data=$(sn_find_data "$copy")
case "$data" in "$copy"/data/*) ;; *) echo "self_contained: the demo's data is $data" >&2; exit 1 ;; esac

cmake -S "$copy" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSENSORNET_WERROR=ON \
  > "$work/configure.log" 2>&1 || { cat "$work/configure.log"; exit 1; }
grep -q "SENSORNET_DATA_DIR:.*=$copy/data\$" "$work/build/CMakeCache.txt" 2> /dev/null ||
  grep -q "$copy/data" "$work/build/build.ninja" ||
  { echo "self_contained: the build does not read $copy/data" >&2; exit 1; }
cmake --build "$work/build" --target sensornet-global-search-bench -j "${SENSORNET_SELF_CONTAINED_JOBS:-1}"
bench=$(find "$work/build" -name sensornet-global-search-bench -type f -perm -u+x | head -n 1)
"$bench" --quick
echo "self_contained: a copy with nothing beside it configured, built and read its data/"
