# shellcheck shell=bash disable=SC2034  # sets variables for the script that sources it
# Shared by bench/slam/run_slam_comparison.sh (noisy logs, ATE/RPE) and
# bench/slam/run_benchmark_relations.sh (raw benchmark logs, relations): finding the
# tools, MRPT rbpf-slam runs, timing. Sourced; expects BUILD (the build folder), METHODS
# (comma-separated) and BENCH_NAME (the prefix of messages) to be set.

say() { echo "[${BENCH_NAME:-slam-bench}] $*" >&2; }
has_method() { [[ ",$METHODS," == *",$1,"* ]]; }

MRPT_CONFIGS=/usr/share/mrpt/config_files/rbpf-slam
declare -A MRPT_INI=([mrpt-icp]=gridmapping_RBPF_ICPbased_intel.ini [mrpt-optimal]=gridmapping_optimal_sampling.ini)
MRPT_PARTICLES=30  # sampleSize of both MRPT configs

find_tool() {  # NAME ENVVAR: $ENVVAR, else BUILD_DIR, else PATH; prints the path or nothing
  local name=$1 env=$2 p
  if [ -n "${!env:-}" ]; then [ -x "${!env}" ] && echo "${!env}"; return 0; fi
  p=$(find "$BUILD" -maxdepth 4 -type f -name "$name" -perm -u+x 2>/dev/null | head -n 1)
  if [ -z "$p" ]; then p=$(command -v "$name" 2>/dev/null || true); fi
  echo "$p"
}

# Sets CONVERT EXTRACT RBPF ROBOT EVAL and MRPT_OK / OURS_OK (1 or 0); exits when
# /usr/bin/time or jq is missing. Reports what is missing and what will be skipped.
find_bench_tools() {
  [ -x /usr/bin/time ] || { echo "/usr/bin/time missing: run deploy/install-bench-deps.sh" >&2; exit 1; }
  command -v jq >/dev/null || { echo "jq missing: run deploy/install-bench-deps.sh" >&2; exit 1; }
  CONVERT=$(find_tool sensornet-carmen2rawlog SENSORNET_CARMEN2RAWLOG)
  EXTRACT=$(find_tool sensornet-mrpt-trajectory SENSORNET_MRPT_TRAJECTORY)
  RBPF=$(command -v rbpf-slam 2>/dev/null || true)
  ROBOT=$(find_tool robot_node ROBOT_NODE)
  EVAL=$(find_tool sensornet-eval SENSORNET_EVAL)
  MRPT_OK=1
  if [ -z "$CONVERT" ] || [ -z "$EXTRACT" ]; then
    say "MRPT comparison skipped: sensornet-carmen2rawlog / sensornet-mrpt-trajectory not in $BUILD" \
        "(install MRPT with deploy/install-bench-deps.sh, reconfigure, ninja -C BUILD sensornet-carmen2rawlog sensornet-mrpt-trajectory)"
    MRPT_OK=0
  elif [ -z "$RBPF" ]; then
    say "MRPT comparison skipped: rbpf-slam not found (Debian package mrpt-apps: deploy/install-bench-deps.sh)"
    MRPT_OK=0
  fi
  local m
  for m in mrpt-icp mrpt-optimal; do
    if [ $MRPT_OK = 1 ] && has_method $m && [ ! -f "$MRPT_CONFIGS/${MRPT_INI[$m]}" ]; then
      say "MRPT comparison skipped: $MRPT_CONFIGS/${MRPT_INI[$m]} missing (Debian package mrpt-common)"
      MRPT_OK=0
    fi
  done
  OURS_OK=1
  if has_method ours && [ -z "$ROBOT" ]; then
    say "robot_node skipped: no robot_node binary in $BUILD (nor \$ROBOT_NODE, nor PATH); build it with ninja -C BUILD robot_node"
    OURS_OK=0
  fi
}

# Rewrites KEY=VALUE pairs ("K1=V1;K2=V2") inside [MappingApplication] of an MRPT .ini
# (CRLF stripped; keys not present are added at the end of the section). Every changed
# line keeps the shipped one in a comment.
patch_ini() {  # SRC DST "K=V;..."
  tr -d '\r' < "$1" | awk -v kv="$3" '
    BEGIN { n = split(kv, a, ";"); for (i = 1; i <= n; i++) { p = index(a[i], "=")
              k = substr(a[i], 1, p - 1); val[k] = substr(a[i], p + 1); order[i] = k } }
    function flush(  i) { for (i = 1; i <= n; i++) if (!(order[i] in done)) {
              print order[i] "=" val[order[i]] "   // sensornet harness (added)"; done[order[i]] = 1 } }
    /^[ \t]*\[/ { if (insec) flush(); insec = ($0 ~ /^[ \t]*\[MappingApplication\][ \t]*$/) }
    insec { line = $0; sub(/^[ \t]+/, "", line); p = index(line, "=")
            if (p > 0) { k = substr(line, 1, p - 1); gsub(/[ \t]+$/, "", k)
              if (k in val) { print k "=" val[k] "   // sensornet harness (shipped: " line ")"; done[k] = 1; next } } }
    { print }
    END { if (insec) flush() }' > "$2"
}

# GNU time -v report -> "wall_s cpu_s rss_mb"
time_fields() {
  awk -F': ' '
    /Elapsed \(wall clock\)/ { n = split($2, t, ":"); w = 0; for (i = 1; i <= n; i++) w = w * 60 + t[i] }
    /User time \(seconds\)/ { u = $2 } /System time \(seconds\)/ { s = $2 }
    /Maximum resident set size/ { r = $2 / 1024 }
    END { printf "%.2f %.2f %.1f\n", w, u + s, r }' "$1"
}

count_poses() { grep -cv '^\s*\(#\|$\)' "$1" || true; }

# The FLASER odometry fields of a CARMEN log as `timestamp x y theta` (the timestamp
# string as in the log, full precision): the raw-odometry row without the converter.
flaser_odometry() {  # LOG OUT
  zcat -f "$1" | awk '$1 == "FLASER" { n = $2; printf "%s %s %s %s\n", $(n + 9), $(n + 6), $(n + 7), $(n + 8) }' > "$2"
}

# Converts LOG to RAWLOG (+ ODOM, the FLASER odometry per scan) unless both are newer
# than the log and the converter (so that several invocations can share a work folder).
convert_log() {  # LOG RAWLOG ODOM
  if [ -s "$2" ] && [ -s "$3" ] && [ "$2" -nt "$1" ] && [ "$2" -nt "$CONVERT" ] && [ "$3" -nt "$CONVERT" ]; then
    say "  reusing $2"
    return 0
  fi
  "$CONVERT" --carmen "$1" --out "$2.tmp" --odometry "$3.tmp" >&2 && mv "$2.tmp" "$2" && mv "$3.tmp" "$3"
}

# One rbpf-slam run of METHOD (mrpt-icp / mrpt-optimal) on RAWLOG in RUNDIR (wiped):
# RUNDIR/config.ini (the shipped config with the harness's changes), rbpf-slam.log,
# time.txt, out/, and RUNDIR/trajectory.txt from sensornet-mrpt-trajectory --odometry ODOM
# plus the EXTRACT_ARGS (e.g. --ref REF). Returns 0, 1 (rbpf-slam failed) or 2 (extraction
# failed).
mrpt_run() {  # METHOD RAWLOG ODOM RUNDIR [EXTRACT_ARGS...]
  local m=$1 rawlog=$2 odom=$3 rd=$4
  shift 4
  rm -rf "$rd"; mkdir -p "$rd"
  patch_ini "$MRPT_CONFIGS/${MRPT_INI[$m]}" "$rd/config.ini" \
    "rawlog_file=$rawlog;logOutput_dir=$rd/out;SHOW_PROGRESS_IN_WINDOW=0;SAVE_3D_SCENE=0;SAVE_MAP_IMAGES=0;sampleSize=$MRPT_PARTICLES"
  if ! /usr/bin/time -v -o "$rd/time.txt" "$RBPF" "$rd/config.ini" "$rawlog" < /dev/null > "$rd/rbpf-slam.log" 2>&1; then
    say "  rbpf-slam failed (see $rd/rbpf-slam.log)"
    return 1
  fi
  if ! "$EXTRACT" --rawlog "$rawlog" --ini "$rd/config.ini" --path "$rd/out/most_likely_path.txt" \
       --odometry "$odom" --out "$rd/trajectory.txt" "$@" >&2; then
    say "  trajectory extraction failed"
    return 2
  fi
}

# One robot_node run in RUNDIR (wiped): robot_node ARGS... --out RUNDIR/out, timed;
# robot_node.log, time.txt. Returns 1 when it fails or writes no trajectory.txt.
robot_run() {  # RUNDIR ARGS...
  local rd=$1
  shift
  rm -rf "$rd"; mkdir -p "$rd"
  # which robot_node: the commit, and whether robot_node/ or common/ differed from it
  echo "$(git -C "$REPO" rev-parse --short HEAD 2>/dev/null || echo '?')$( [ -z "$(git -C "$REPO" status --porcelain -- robot_node common 2>/dev/null)" ] || echo '+uncommitted')" > "$rd/source.txt"
  if ! /usr/bin/time -v -o "$rd/time.txt" "$ROBOT" "$@" --out "$rd/out" < /dev/null > "$rd/robot_node.log" 2>&1 \
     || [ ! -f "$rd/out/trajectory.txt" ]; then
    say "  robot_node failed or wrote no trajectory.txt (see $rd/robot_node.log)"
    return 1
  fi
}
