#!/usr/bin/env bash
# A clone works on its own: copies the tracked tree (with the working tree's changes) to
# WORK/sensornet, where nothing is beside it, configures it as `make` does, checks that its
# build reads the copy's data/ (and nothing outside the copy), runs BENCH's quick check on
# the copy's data/, and asks the demo's topology where its world data is.
# Usage: self_contained.sh REPO WORK BENCH (this build's sensornet-global-search-bench)
set -euo pipefail
repo=$1 work=$2 bench=$3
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
# Every compile definition of a data path names the copy's data/.
grep -qF -- "-DSENSORNET_DATA_DIR=\\\"$copy/data\\\"" "$work/build/build.ninja" ||
  { echo "self_contained: the build does not read $copy/data" >&2; exit 1; }
if grep -o -- '-DSENSORNET_[A-Z_]*DIR=[^ ]*' "$work/build/build.ninja" | grep -v -- "$work/" | grep -q .; then
  echo "self_contained: a build path outside the copy:" >&2
  grep -o -- '-DSENSORNET_[A-Z_]*DIR=[^ ]*' "$work/build/build.ninja" | grep -v -- "$work/" | sort -u >&2
  exit 1
fi
"$bench" --quick --data "$copy/data"
echo "self_contained: a copy with nothing beside it configured, and its data/ is complete"
