#!/usr/bin/env bash
# Runs every libFuzzer target (tests/fuzz/, docs/reliability.md) for a bounded time and keeps
# what it found: configures and builds the clang fuzz build (SENSORNET_FUZZ), writes the seed
# inputs, fuzzes each target on a copy of its corpus, merges the new interesting inputs back
# into tests/fuzz/corpus/<name>/ (-merge=1: only inputs that add coverage), copies every crash,
# leak, timeout or out-of-memory input into tests/fuzz/crashes/<name>/, and prints per target:
# executions, exec/s, coverage (libFuzzer's cov: edges, ft: features), corpus size, crashes.
#   bench/fuzz/run-fuzz.sh [SECONDS per target, default 60] [BUILD dir, default build-fuzz]
#   FUZZ_TARGETS="cdr scip" bench/fuzz/run-fuzz.sh 30     # only some targets
# The corpus kept per target: at most FUZZ_CORPUS_FILES (200) files and FUZZ_CORPUS_BYTES
# (150000) bytes beside the seeds, the smallest inputs first.
# `make fuzz` calls it. Needs clang and libclang-rt-14-dev (installed when missing).
set -euo pipefail
SECONDS_PER_TARGET=${1:-60}
BUILD=${2:-build-fuzz}
cd "$(dirname "$0")/../.."
REPO=$(pwd)
CORPUS_FILES=${FUZZ_CORPUS_FILES:-200}
CORPUS_BYTES=${FUZZ_CORPUS_BYTES:-150000}
TARGETS=${FUZZ_TARGETS:-"cdr mcap carmen scip config map fusion_driver robot_core"}
. deploy/lib/apt.sh
apt_install_missing run-fuzz clang libclang-rt-14-dev

if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSENSORNET_FUZZ=ON \
    $(command -v ccache > /dev/null && echo -DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache) \
    > "$BUILD.configure.log" 2>&1 || { cat "$BUILD.configure.log"; exit 1; }
fi
nice -n 19 cmake --build "$BUILD" -j "${FUZZ_BUILD_JOBS:-2}" --target fuzz_seed_writer $(for t in $TARGETS; do echo "fuzz_$t"; done)

WORK=$(mktemp -d "${TMPDIR:-/tmp}/sensornet-fuzz.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
# The seed writer is built with ASan too: LeakSanitizer is not what it is for.
ASAN_OPTIONS=detect_leaks=0 "$BUILD/tests/fuzz/fuzz_seed_writer" "$WORK/seeds" "$REPO" > /dev/null

printf '%-14s %12s %8s %7s %7s %8s %8s %s\n' target executions exec/s cov ft corpus crashes new_crash_files
for t in $TARGETS; do
  corpus=tests/fuzz/corpus/$t
  crashes=tests/fuzz/crashes/$t
  mkdir -p "$corpus" "$WORK/$t/run" "$WORK/$t/artifacts"
  cp "$WORK/seeds/$t"/* "$corpus"/   # the seeds, always (seed-*: overwritten with themselves)
  cp "$corpus"/* "$WORK/$t/run/"
  log=$WORK/$t/fuzz.log
  # -fork is not used: one process, so "stat::number_of_executed_units" covers the whole run.
  # A crash stops a libFuzzer run: start again (on the grown corpus) until the time is used up.
  end=$(( $(date +%s) + SECONDS_PER_TARGET ))
  runs=0 execs=0
  while :; do
    left=$(( end - $(date +%s) ))
    [ "$left" -gt 0 ] || break
    nice -n 19 "$BUILD/tests/fuzz/fuzz_$t" -max_total_time="$left" -rss_limit_mb=2048 \
      -timeout=10 -print_final_stats=1 -artifact_prefix="$WORK/$t/artifacts/" \
      "$WORK/$t/run" >> "$log" 2>&1 || true
    runs=$((runs + 1))
    e=$(grep -ao 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
    execs=$((execs + e))
    [ "$runs" -lt 20 ] || break
  done
  # The coverage of the last run's final line ("#N DONE cov: C ft: F ..." or the last pulse).
  last=$(grep -aE '^#[0-9]+' "$log" | tail -1)
  cov=$(echo "$last" | grep -ao 'cov: [0-9]*' | grep -o '[0-9]*' || echo '?')
  ft=$(echo "$last" | grep -ao 'ft: [0-9]*' | grep -o '[0-9]*' || echo '?')
  # Only what adds coverage goes back into the tracked corpus.
  mkdir -p "$WORK/$t/merged"
  nice -n 19 "$BUILD/tests/fuzz/fuzz_$t" -merge=1 -rss_limit_mb=2048 -timeout=10 \
    "$WORK/$t/merged" "$corpus" "$WORK/$t/run" > "$WORK/$t/merge.log" 2>&1 || true
  if [ -n "$(ls -A "$WORK/$t/merged")" ]; then
    # The seeds stay (the readable examples); the rest of the corpus is what the merge kept
    # (files named by the SHA-1 of their contents), less copies of a seed.
    find "$corpus" -type f ! -name 'seed-*' -delete
    seeds=$(sha1sum "$corpus"/seed-* | cut -d' ' -f1)
    # Smallest first (the merge keeps the smallest input of each feature set) up to the
    # budget: the tracked corpus stays small (FUZZ_CORPUS_FILES files, FUZZ_CORPUS_BYTES bytes
    # per target beside the seeds).
    files=0 bytes=0
    while read -r size f; do
      echo "$seeds" | grep -qx "$(basename "$f")" && continue
      [ "$files" -lt "$CORPUS_FILES" ] && [ $((bytes + size)) -le "$CORPUS_BYTES" ] || break
      cp "$f" "$corpus/"
      files=$((files + 1)) bytes=$((bytes + size))
    done < <(find "$WORK/$t/merged" -type f -printf '%s %p\n' | sort -n)
  fi
  found=0
  for f in "$WORK/$t/artifacts"/*; do
    [ -e "$f" ] || continue
    mkdir -p "$crashes"
    cp "$f" "$crashes/"
    found=$((found + 1))
  done
  seconds=$SECONDS_PER_TARGET
  printf '%-14s %12s %8s %7s %7s %8s %8s %s\n' "$t" "$execs" "$((execs / seconds))" "$cov" "$ft" \
    "$(ls "$corpus" | wc -l)" "$found" "$(ls "$WORK/$t/artifacts" 2>/dev/null | tr '\n' ' ')"
  cp "$log" "$BUILD/fuzz-$t.log"
done
echo "logs: $BUILD/fuzz-<target>.log; new crash inputs: tests/fuzz/crashes/<target>/ (run fuzz_regression_<target> on them)"
