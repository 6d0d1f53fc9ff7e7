#!/usr/bin/env bash
# SLAM comparison on the real CARMEN logs: sensornet's robot_node (grid FastSLAM) against
# MRPT 2.5's rbpf-slam, with raw odometry as the baseline row.
#
# Usage:
#   bench/slam/run_slam_comparison.sh BUILD_DIR [--runs 5] [--logs intel,freiburg-101,orebro]
#       [--methods odometry,mrpt-icp,mrpt-optimal,ours] [--md FILE] [--work DIR]
#       [--particles 30] [--robot-config FILE] [--robot-args "ARGS"] [--data DIR]
#
#   BUILD_DIR   a configured and built tree (cmake -S . -B build -G Ninja), with at least
#               sensornet-carmen2rawlog and sensornet-mrpt-trajectory (built only where MRPT
#               is installed: deploy/install-bench-deps.sh), e.g.
#               ninja -C build sensornet-carmen2rawlog sensornet-mrpt-trajectory robot_node sensornet-eval
#   --runs N    runs per method and log (default 5). MRPT draws a new random seed every run,
#               so the table gives medians over the runs (and the min-max of ATE).
#   --logs      which of $DATA/NAME-noisy.log.gz to run (default: all three)
#   --methods   which rows to run (default: all four)
#   --md FILE   also write the tables as Markdown (for docs/benchmarks.md)
#   --work DIR  where runs write (default: a new /tmp/sensornet-slam-bench.XXXXXX, kept)
#   --particles particles for robot_node (default 30, as MRPT's sampleSize here)
#   --robot-config  passed to robot_node as --config
#   --robot-args    more robot_node options, word-split (e.g. "--threads 1 --quiet"); the
#               contract is only --carmen --out --particles --config
#   --data DIR  the CARMEN folder (default: the repository's data/carmen)
#
# Shared with run_benchmark_relations.sh (the raw benchmark logs): bench/slam/lib.sh.
# Tools: rbpf-slam from PATH (Debian mrpt-apps), its shipped configs from
# /usr/share/mrpt/config_files/rbpf-slam (Debian mrpt-common); robot_node and
# sensornet-eval from BUILD_DIR (or $ROBOT_NODE / $SENSORNET_EVAL, or PATH). A missing
# robot_node or sensornet-eval is reported and its part skipped; the rest still runs.
#
# What each row is:
#   odometry      the FLASER odometry fields of the noisy log, as a trajectory (no run)
#   mrpt-icp      rbpf-slam with gridmapping_RBPF_ICPbased_intel.ini (PF_algorithm 2,
#                 points map, ICP-based proposal)
#   mrpt-optimal  rbpf-slam with gridmapping_optimal_sampling.ini (PF_algorithm 3,
#                 occupancy grid, optimal proposal)
#                 Both configs as shipped except: sampleSize=30, rawlog_file, logOutput_dir,
#                 and no GUI or picture output (SHOW_PROGRESS_IN_WINDOW=0,
#                 SAVE_3D_SCENE=0, SAVE_MAP_IMAGES=0). The trajectory is the final most
#                 likely particle's path (most_likely_path.txt), one pose per scan
#                 (sensornet-mrpt-trajectory), with the reference's timestamps by order.
#   ours          robot_node --carmen LOG --out DIR --particles N [--config FILE];
#                 DIR/trajectory.txt
# Each run is timed with /usr/bin/time -v (wall, user+sys CPU, peak RSS) and scored with
# `sensornet-eval traj EST REF --json FILE` against NAME-noisy.ref.txt (ATE RMSE after
# the best rigid alignment; RPE translation RMSE for k = 1 and 10 scans).
set -euo pipefail

usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//' >&2; exit 2; }

[ $# -ge 1 ] || usage
case "$1" in -h|--help) usage ;; esac
BUILD=$(cd "$1" && pwd) || { echo "no build dir $1" >&2; exit 2; }
shift
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
RUNS=5
LOGS=intel,freiburg-101,orebro
METHODS=odometry,mrpt-icp,mrpt-optimal,ours
MD=""
WORK=""
PARTICLES=30
ROBOT_CONFIG=""
ROBOT_ARGS=""
DATA="$REPO/data/carmen"
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) RUNS=$2; shift 2 ;;
    --logs) LOGS=$2; shift 2 ;;
    --methods) METHODS=$2; shift 2 ;;
    --md) MD=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    --particles) PARTICLES=$2; shift 2 ;;
    --robot-config) ROBOT_CONFIG=$(realpath "$2"); shift 2 ;;
    --robot-args) ROBOT_ARGS=$2; shift 2 ;;
    --data) DATA=$2; shift 2 ;;
    -h|--help) usage ;;
    *) echo "unknown option $1" >&2; usage ;;
  esac
done
[[ "$RUNS" =~ ^[1-9][0-9]*$ ]] || { echo "--runs wants a positive integer" >&2; exit 2; }
DATA=$(cd "$DATA" && pwd) || { echo "no data folder $DATA" >&2; exit 2; }
if [ -z "$WORK" ]; then WORK=$(mktemp -d /tmp/sensornet-slam-bench.XXXXXX); fi
mkdir -p "$WORK"; WORK=$(cd "$WORK" && pwd)
if [ -n "$MD" ]; then MD=$(realpath -m "$MD"); fi

BENCH_NAME=slam-bench
. "$REPO/bench/slam/lib.sh"

# ---- tools -------------------------------------------------------------------------
find_bench_tools
if [ -z "$EVAL" ]; then
  say "eval tool missing: sensornet-eval not in $BUILD (nor \$SENSORNET_EVAL, nor PATH): no ATE/RPE, only times and trajectory line counts"
fi
say "work dir: $WORK"
say "tools: convert=${CONVERT:-none} rbpf-slam=${RBPF:-none} robot_node=${ROBOT:-none} eval=${EVAL:-none}"

# ---- helpers -----------------------------------------------------------------------
# sensornet-eval JSON -> "ate rpe1 rpe10" (NA where absent). Looks for the ATE RMSE under
# "ate" and for RPE entries carrying "k", whatever their nesting.
eval_fields() {
  jq -r '
    def num: if type == "number" then . else empty end;
    def ate: [ (.ate? | objects | (.rmse, .rmse_m, .trans_rmse)? | num),
               (.ate_rmse? | num),
               (.. | objects | select(has("ate")) | .ate | objects | (.rmse, .rmse_m)? | num) ] | first;
    def rpe($k): [ .. | objects | select((.k? // null) == $k)
                   | (.trans_rmse, .rmse, .trans_rmse_m)? | num ] | first;
    [ (ate // "NA"), (rpe(1) // "NA"), (rpe(10) // "NA") ] | map(tostring) | join(" ")' "$1" 2>/dev/null \
    || echo "NA NA NA"
}

# score EST REF OUTDIR -> appends "ate rpe1 rpe10" (NA without the eval tool)
score() {
  local est=$1 ref=$2 dir=$3
  if [ -z "$EVAL" ]; then echo "NA NA NA"; return 0; fi
  if "$EVAL" traj "$est" "$ref" --json "$dir/eval.json" > "$dir/eval.txt" 2>&1; then
    eval_fields "$dir/eval.json"
  else
    say "  sensornet-eval failed on $est (see $dir/eval.txt)"
    echo "NA NA NA"
  fi
}

# ---- runs --------------------------------------------------------------------------
# Results: $WORK/results.tsv with: log method run wall_s cpu_s rss_mb ate rpe1 rpe10 poses
RESULTS="$WORK/results.tsv"
: > "$RESULTS"
IFS=',' read -r -a LOG_LIST <<< "$LOGS"
for log in "${LOG_LIST[@]}"; do
  carmen="$DATA/$log-noisy.log.gz"
  ref="$DATA/$log-noisy.ref.txt"
  if [ ! -f "$carmen" ] || [ ! -f "$ref" ]; then say "$log: $carmen or $ref missing, skipped"; continue; fi
  nref=$(count_poses "$ref")
  dir="$WORK/$log"
  mkdir -p "$dir"
  say "$log: $nref reference poses"

  rawlog="$dir/$log.rawlog"
  odom="$dir/odometry.txt"
  if [ $MRPT_OK = 1 ]; then
    convert_log "$carmen" "$rawlog" "$odom"
  fi

  if has_method odometry; then
    if [ ! -f "$odom" ]; then
      flaser_odometry "$carmen" "$odom"  # without the converter: straight from the log
    fi
    mkdir -p "$dir/odometry"
    printf '%s\todometry\t1\tNA\tNA\tNA\t%s\t%s\n' "$log" "$(score "$odom" "$ref" "$dir/odometry" | tr ' ' '\t')" \
      "$(count_poses "$odom")" >> "$RESULTS"
  fi

  for m in mrpt-icp mrpt-optimal; do
    if ! has_method $m || [ $MRPT_OK != 1 ]; then continue; fi
    for ((r = 1; r <= RUNS; r++)); do
      rd="$dir/$m/run$r"
      say "$log $m run $r/$RUNS ..."
      rc=0
      mrpt_run "$m" "$rawlog" "$odom" "$rd" --ref "$ref" || rc=$?
      if [ $rc = 1 ]; then
        printf '%s\t%s\t%s\tNA\tNA\tNA\tNA\tNA\tNA\t0\n' "$log" "$m" "$r" >> "$RESULTS"
        continue
      elif [ $rc != 0 ]; then
        printf '%s\t%s\t%s\t%s\tNA\tNA\tNA\t0\n' "$log" "$m" "$r" "$(time_fields "$rd/time.txt" | tr ' ' '\t')" >> "$RESULTS"
        continue
      fi
      np=$(count_poses "$rd/trajectory.txt")
      read -r w c rss < <(time_fields "$rd/time.txt")
      read -r ate r1 r10 < <(score "$rd/trajectory.txt" "$ref" "$rd")
      say "  wall ${w} s, CPU ${c} s, peak RSS ${rss} MB, $np poses (reference: $nref), ATE RMSE $ate m"
      if [ "$np" != "$nref" ]; then say "  warning: $np poses for $nref reference poses"; fi
      printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$log" "$m" "$r" "$w" "$c" "$rss" "$ate" "$r1" "$r10" "$np" >> "$RESULTS"
    done
  done

  if has_method ours && [ $OURS_OK = 1 ]; then
    for ((r = 1; r <= RUNS; r++)); do
      rd="$dir/ours/run$r"
      args=(--carmen "$carmen" --particles "$PARTICLES")
      if [ -n "$ROBOT_CONFIG" ]; then args+=(--config "$ROBOT_CONFIG"); fi
      if [ -n "$ROBOT_ARGS" ]; then read -r -a extra <<< "$ROBOT_ARGS"; args+=("${extra[@]}"); fi
      say "$log ours run $r/$RUNS ..."
      if ! robot_run "$rd" "${args[@]}"; then
        printf '%s\tours\t%s\tNA\tNA\tNA\tNA\tNA\tNA\t0\n' "$log" "$r" >> "$RESULTS"
        continue
      fi
      np=$(count_poses "$rd/out/trajectory.txt")
      read -r w c rss < <(time_fields "$rd/time.txt")
      read -r ate r1 r10 < <(score "$rd/out/trajectory.txt" "$ref" "$rd")
      say "  wall ${w} s, CPU ${c} s, peak RSS ${rss} MB, $np poses (reference: $nref), ATE RMSE $ate m"
      if [ "$np" != "$nref" ]; then say "  warning: $np poses for $nref reference poses"; fi
      printf '%s\tours\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$log" "$r" "$w" "$c" "$rss" "$ate" "$r1" "$r10" "$np" >> "$RESULTS"
    done
  fi
done

# ---- tables ------------------------------------------------------------------------
# One table per log; medians over the runs that finished; ratios ours/MRPT per column.
render() {  # FORMAT (text|md) < results.tsv
  awk -F'\t' -v fmt="$1" -v runs="$RUNS" -v particles="$PARTICLES" -v evalok="$([ -n "$EVAL" ] && echo 1 || echo 0)" '
    function median(list,   n, a, i, j, t) {
      n = split(list, a, " "); if (n == 0) return "NA"
      for (i = 2; i <= n; i++) { t = a[i] + 0; for (j = i - 1; j >= 1 && a[j] + 0 > t; j--) a[j + 1] = a[j]; a[j + 1] = t }
      return (n % 2) ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2 }
    function lo(list,   n, a, i, m) { n = split(list, a, " "); m = a[1] + 0; for (i = 2; i <= n; i++) if (a[i] + 0 < m) m = a[i] + 0; return m }
    function hi(list,   n, a, i, m) { n = split(list, a, " "); m = a[1] + 0; for (i = 2; i <= n; i++) if (a[i] + 0 > m) m = a[i] + 0; return m }
    function add(key, v) { if (v != "NA" && v != "") vals[key] = vals[key] (vals[key] == "" ? "" : " ") v }
    function f(v, d) { return (v == "NA" || v == "") ? none : sprintf("%." d "f", v) }
    function ratio(a, b) { return (a == "NA" || b == "NA" || a == "" || b == "" || b + 0 == 0) ? none : sprintf("%.2f", a / b) }
    {
      log_ = $1; m = $2; k = log_ SUBSEP m
      if (!(log_ in seenlog)) { seenlog[log_] = 1; logs[++nlogs] = log_ }
      if (!(k in seen)) { seen[k] = 1 }
      total[k]++
      if ($10 + 0 > 0) ok[k]++
      add(k SUBSEP "w", $4); add(k SUBSEP "c", $5); add(k SUBSEP "r", $6)
      add(k SUBSEP "a", $7); add(k SUBSEP "p1", $8); add(k SUBSEP "p10", $9); poses[k] = $10
    }
    function row(cells, n,   i, s) {
      if (fmt == "md") { s = "|"; for (i = 1; i <= n; i++) s = s " " cells[i] " |"; print s }
      else { s = sprintf("  %-44s", cells[1]); for (i = 2; i <= n; i++) s = s sprintf(" %14s", cells[i]); print s }
    }
    END {
      # mawk pads by bytes: plain ASCII in the terminal table
      none = (fmt == "md") ? "—" : "-"; dash = (fmt == "md") ? "–" : "-"
      names["odometry"] = "raw odometry"
      names["mrpt-icp"] = "MRPT rbpf-slam, ICP-based (30 particles)"
      names["mrpt-optimal"] = "MRPT rbpf-slam, optimal sampling (30 p.)"
      names["ours"] = "sensornet robot_node (" particles " particles)"
      order[1] = "odometry"; order[2] = "mrpt-icp"; order[3] = "mrpt-optimal"; order[4] = "ours"
      for (li = 1; li <= nlogs; li++) {
        L = logs[li]
        if (fmt == "md") { print ""; print "### " L "-noisy (median of " runs " runs)"; print "" }
        else { print ""; print L "-noisy: median of " runs " runs" (evalok ? "" : " (eval tool missing: no ATE/RPE)") }
        h[1] = "method"; h[2] = "wall s"; h[3] = "CPU s"; h[4] = "peak RSS MB"; h[5] = "ATE RMSE m"
        h[6] = "ATE min" dash "max m"; h[7] = "RPE k=1 m"; h[8] = "RPE k=10 m"; h[9] = "runs ok"; row(h, 9)
        if (fmt == "md") { s = "|---|"; for (i = 2; i <= 9; i++) s = s "---:|"; print s }
        for (oi = 1; oi <= 4; oi++) {
          m = order[oi]; k = L SUBSEP m; if (!(k in seen)) continue
          a = vals[k SUBSEP "a"]
          med[m, "w"] = median(vals[k SUBSEP "w"]); med[m, "c"] = median(vals[k SUBSEP "c"])
          med[m, "r"] = median(vals[k SUBSEP "r"]); med[m, "a"] = median(a)
          med[m, "p1"] = median(vals[k SUBSEP "p1"]); med[m, "p10"] = median(vals[k SUBSEP "p10"])
          c[1] = names[m]; c[2] = f(med[m, "w"], 1); c[3] = f(med[m, "c"], 1); c[4] = f(med[m, "r"], 0)
          c[5] = f(med[m, "a"], 3)
          c[6] = (a == "" || m == "odometry") ? none : sprintf("%.3f%s%.3f", lo(a), dash, hi(a))
          c[7] = f(med[m, "p1"], 4); c[8] = f(med[m, "p10"], 3)
          c[9] = (m == "odometry") ? none : (ok[k] + 0) "/" total[k]
          row(c, 9)
          have[L, m] = 1
        }
        if (have[L, "ours"]) for (oi = 2; oi <= 3; oi++) {
          m = order[oi]; if (!have[L, m]) continue
          c[1] = "ratio ours / " (m == "mrpt-icp" ? "MRPT ICP-based" : "MRPT optimal")
          c[2] = ratio(med["ours", "w"], med[m, "w"]); c[3] = ratio(med["ours", "c"], med[m, "c"])
          c[4] = ratio(med["ours", "r"], med[m, "r"]); c[5] = ratio(med["ours", "a"], med[m, "a"])
          c[6] = none; c[7] = ratio(med["ours", "p1"], med[m, "p1"]); c[8] = ratio(med["ours", "p10"], med[m, "p10"])
          c[9] = none; row(c, 9)
        }
        delete med
      }
    }' "$RESULTS"
}

render text
if [ -n "$MD" ]; then
  {
    echo "<!-- bench/slam/run_slam_comparison.sh $(basename "$BUILD") --runs $RUNS --logs $LOGS --methods $METHODS, $(date -u +%Y-%m-%d) -->"
    echo "Times and peak RSS from /usr/bin/time -v; ATE RMSE after the best rigid 2D alignment, RPE translation RMSE over k scans (sensornet-eval); median over runs (MRPT draws a new seed every run). MRPT rbpf-slam $(dpkg-query -W -f='${Version}' mrpt-apps 2>/dev/null || echo '?') with its shipped configs, sampleSize=30, no GUI. Machine: $(nproc) cores."
    render md
  } > "$MD"
  say "Markdown written to $MD"
fi
say "raw results: $RESULTS"
