#!/usr/bin/env bash
# The standard SLAM benchmark (Kuemmerle et al. 2009: data/benchmark/) side by side:
# sensornet's robot_node, MRPT 2.5's rbpf-slam (two configs) and raw odometry on the raw
# Intel and FR079 logs, scored with `sensornet-eval relations`, with the published results
# as reference rows.
#
# Usage:
#   bench/slam/run_benchmark_relations.sh BUILD_DIR [--runs 1] [--first-run 1]
#       [--logs intel,fr079] [--methods odometry,mrpt-icp,mrpt-optimal,ours]
#       [--md FILE] [--work DIR] [--robot-config FILE] [--robot-args "ARGS"] [--data DIR]
#       [--report-only]
#
#   BUILD_DIR   a built tree with sensornet-eval, robot_node, and (MRPT installed:
#               deploy/install-bench-deps.sh) sensornet-carmen2rawlog and
#               sensornet-mrpt-trajectory
#   --runs N    runs per MRPT config and log (default 1; MRPT draws a new random seed every
#               run). robot_node is deterministic: it runs once whatever N.
#   --first-run K  number the runs K..K+N-1 (to add runs to an existing --work folder)
#   --logs      which benchmark logs (default intel,fr079)
#   --methods   which rows to run (default all four)
#   --md FILE   also write the tables as Markdown
#   --work DIR  where runs write (default: a new /tmp/sensornet-relations-bench.XXXXXX).
#               Every run keeps its result in DIR/LOG/METHOD/runK/result.tsv and the tables
#               are made from all of them, so several invocations (e.g. a long MRPT run in
#               the background) can share one folder; the rawlog is converted once.
#   --robot-config, --robot-args  passed to robot_node (default: its default config)
#   --data DIR  the benchmark folder (default: the repository's data/benchmark)
#   --report-only  run nothing: print (and --md) the tables of what DIR holds
#
# Rows:
#   odometry      the FLASER odometry fields (the robot's wheel odometry at each scan)
#   mrpt-icp      rbpf-slam, gridmapping_RBPF_ICPbased_intel.ini (points map, ICP proposal)
#   mrpt-optimal  rbpf-slam, gridmapping_optimal_sampling.ini (grid map, optimal proposal)
#                 As run_slam_comparison.sh: the shipped configs with sampleSize=30 and no
#                 GUI or picture output; the rawlog from sensornet-carmen2rawlog (FLASER
#                 odometry increments, the laser mounting as sensorPose: PARAM
#                 robot_frontlaser_offset in FR079); the final most likely particle's path,
#                 one pose per scan, stamped with each scan's FLASER timestamp
#                 (sensornet-mrpt-trajectory without --ref).
#   ours          robot_node --carmen LOG --out DIR; DIR/trajectory.txt
#                 (and DIR/frontend_trajectory.txt, when robot_node writes it, as one more
#                 row: the particle filter's path before the back end; no times of its own)
# Each run is timed with /usr/bin/time -v (wall, user+sys CPU, peak RSS) and scored with
# `sensornet-eval relations TRAJ LOG.relations --json FILE`: mean ± sample std of the
# absolute translational (m) and rotational (deg) errors over the relations used.
set -euo pipefail

usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//' >&2; exit 2; }

[ $# -ge 1 ] || usage
case "$1" in -h|--help) usage ;; esac
BUILD=$(cd "$1" && pwd) || { echo "no build dir $1" >&2; exit 2; }
shift
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
RUNS=1
FIRST_RUN=1
LOGS=intel,fr079
METHODS=odometry,mrpt-icp,mrpt-optimal,ours
MD=""
WORK=""
ROBOT_CONFIG=""
ROBOT_ARGS=""
DATA="$REPO/data/benchmark"
REPORT_ONLY=0
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) RUNS=$2; shift 2 ;;
    --first-run) FIRST_RUN=$2; shift 2 ;;
    --logs) LOGS=$2; shift 2 ;;
    --methods) METHODS=$2; shift 2 ;;
    --md) MD=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    --robot-config) ROBOT_CONFIG=$(realpath "$2"); shift 2 ;;
    --robot-args) ROBOT_ARGS=$2; shift 2 ;;
    --data) DATA=$2; shift 2 ;;
    --report-only) REPORT_ONLY=1; shift ;;
    -h|--help) usage ;;
    *) echo "unknown option $1" >&2; usage ;;
  esac
done
[[ "$RUNS" =~ ^[1-9][0-9]*$ ]] || { echo "--runs wants a positive integer" >&2; exit 2; }
[[ "$FIRST_RUN" =~ ^[1-9][0-9]*$ ]] || { echo "--first-run wants a positive integer" >&2; exit 2; }
DATA=$(cd "$DATA" && pwd) || { echo "no data folder $DATA" >&2; exit 2; }
if [ -z "$WORK" ]; then
  [ $REPORT_ONLY = 0 ] || { echo "--report-only needs --work DIR" >&2; exit 2; }
  WORK=$(mktemp -d /tmp/sensornet-relations-bench.XXXXXX)
fi
mkdir -p "$WORK"; WORK=$(cd "$WORK" && pwd)
if [ -n "$MD" ]; then MD=$(realpath -m "$MD"); fi

BENCH_NAME=relations-bench
. "$REPO/bench/slam/lib.sh"

find_bench_tools
[ -n "$EVAL" ] || { echo "sensornet-eval not in $BUILD (nor \$SENSORNET_EVAL, nor PATH): build it" >&2; exit 1; }
say "work dir: $WORK"
say "tools: convert=${CONVERT:-none} rbpf-slam=${RBPF:-none} robot_node=${ROBOT:-none} eval=$EVAL"

# sensornet-eval relations JSON -> "trans_mean trans_std rot_mean rot_std used skipped"
relations_fields() {
  jq -r '[.translational.abs_mean_m, .translational.abs_std_m, .rotational.abs_mean_deg,
          .rotational.abs_std_deg, .relations.used, .relations.skipped] | map(tostring) | join(" ")' "$1" 2>/dev/null \
    || echo "NA NA NA NA NA NA"
}

# Scores TRAJ, times RUNDIR/time.txt (if any), writes RUNDIR/result.tsv:
# log method run wall cpu rss trans_mean trans_std rot_mean rot_std used skipped poses
record() {  # LOG METHOD RUN RUNDIR TRAJ RELATIONS
  local log=$1 m=$2 r=$3 rd=$4 traj=$5 rel=$6 t="NA NA NA" e="NA NA NA NA NA NA" np=0
  if [ -f "$rd/time.txt" ]; then t=$(time_fields "$rd/time.txt"); fi
  if [ -n "$traj" ] && [ -f "$traj" ]; then
    np=$(count_poses "$traj")
    if "$EVAL" relations "$traj" "$rel" --json "$rd/relations.json" > "$rd/relations.txt" 2>&1; then
      e=$(relations_fields "$rd/relations.json")
    else
      say "  sensornet-eval relations failed on $traj (see $rd/relations.txt)"
    fi
  fi
  echo "$log $m $r $t $e $np" | tr ' ' '\t' > "$rd/result.tsv"
  read -r _ _ _ w c rss tm ts rm_ rs used skipped _ < "$rd/result.tsv"
  say "  $m: wall $w s, CPU $c s, peak RSS $rss MB, $np poses; trans $tm ± $ts m, rot $rm_ ± $rs deg, $used used / $skipped skipped"
}

# ---- runs --------------------------------------------------------------------------
IFS=',' read -r -a LOG_LIST <<< "$LOGS"
for log in "${LOG_LIST[@]}"; do
  [ $REPORT_ONLY = 0 ] || break
  carmen="$DATA/$log-raw.log.gz"
  rel="$DATA/$log.relations"
  if [ ! -f "$carmen" ] || [ ! -f "$rel" ]; then say "$log: $carmen or $rel missing, skipped"; continue; fi
  dir="$WORK/$log"
  mkdir -p "$dir"
  # scans, seconds of data (timestamps span; Intel's are not sorted), relations
  zcat -f "$carmen" | awk -v rel="$(grep -cv '^\s*\(#\|$\)' "$rel")" '$1 == "FLASER" { n = $2; t = $(n + 9) + 0
      if (c == 0 || t < lo) lo = t; if (c == 0 || t > hi) hi = t; c++ }
      END { printf "%d\t%.0f\t%d\n", c, hi - lo, rel }' > "$dir/info.tsv"
  say "$log: $(cut -f1 "$dir/info.tsv") scans, $(cut -f2 "$dir/info.tsv") s of data, $(cut -f3 "$dir/info.tsv") relations"

  rawlog="$dir/$log.rawlog"
  odom="$dir/odometry.txt"
  if [ $MRPT_OK = 1 ] && { has_method mrpt-icp || has_method mrpt-optimal || has_method odometry; }; then
    convert_log "$carmen" "$rawlog" "$odom"
  elif [ ! -s "$odom" ]; then
    flaser_odometry "$carmen" "$odom"
  fi

  if has_method odometry; then
    rd="$dir/odometry/run1"
    rm -rf "$rd"; mkdir -p "$rd"
    say "$log odometry ..."
    record "$log" odometry 1 "$rd" "$odom" "$rel"
  fi

  for m in mrpt-icp mrpt-optimal; do
    if ! has_method $m || [ $MRPT_OK != 1 ]; then continue; fi
    for ((r = FIRST_RUN; r < FIRST_RUN + RUNS; r++)); do
      rd="$dir/$m/run$r"
      say "$log $m run $r ..."
      rc=0
      mrpt_run "$m" "$rawlog" "$odom" "$rd" || rc=$?
      record "$log" "$m" "$r" "$rd" "$([ $rc = 0 ] && echo "$rd/trajectory.txt")" "$rel"
    done
  done

  if has_method ours && [ $OURS_OK = 1 ]; then
    rd="$dir/ours/run1"
    args=(--carmen "$carmen")
    if [ -n "$ROBOT_CONFIG" ]; then args+=(--config "$ROBOT_CONFIG"); fi
    if [ -n "$ROBOT_ARGS" ]; then read -r -a extra <<< "$ROBOT_ARGS"; args+=("${extra[@]}"); fi
    say "$log robot_node ..."
    if robot_run "$rd" "${args[@]}"; then
      record "$log" ours 1 "$rd" "$rd/out/trajectory.txt" "$rel"
      # robot_node with a back end also writes the front end's (particle filter's) path
      fd="$dir/ours-frontend/run1"
      rm -rf "$fd"
      if [ -f "$rd/out/frontend_trajectory.txt" ]; then
        mkdir -p "$fd"
        record "$log" ours-frontend 1 "$fd" "$rd/out/frontend_trajectory.txt" "$rel"
      fi
    else
      record "$log" ours 1 "$rd" "" "$rel"
    fi
  fi
done

# ---- tables ------------------------------------------------------------------------
# Published results on the same relations (translational m, rotational deg, as "mean std";
# "-" where not given here): log | method | trans | rot | wall
published() {
  cat <<'EOF'
intel	scan matching (Kümmerle et al. 2009)	0.220 0.296	-	-
intel	RBPF / GMapping (Kümmerle et al. 2009)	0.070 0.083	-	-
intel	graph mapping (Kümmerle et al. 2009)	0.031 0.026	-	-
intel	Cartographer (Hess et al. 2016, Tables II and V)	0.0229 0.0239	0.453 1.335	179 (2 691 s of data)
fr079	scan matching (Kümmerle et al. 2009)	0.258 0.427	-	-
fr079	RBPF / GMapping (Kümmerle et al. 2009)	0.061 0.044	-	-
fr079	graph mapping (Kümmerle et al. 2009)	0.056 0.042	-	-
fr079	Cartographer (Hess et al. 2016, Tables II and V)	0.0452 0.0354	0.538 0.718	62 (1 061 s of data)
EOF
}

render() {
  local results
  results=$(find "$WORK" -mindepth 4 -maxdepth 4 -name result.tsv -path '*/run*/result.tsv' | sort)
  {
    for log in "${LOG_LIST[@]}"; do
      if [ -f "$WORK/$log/info.tsv" ]; then printf 'info\t%s\t' "$log"; cat "$WORK/$log/info.tsv"; fi
    done
    published | sed 's/^/pub\t/'
    # shellcheck disable=SC2086
    [ -z "$results" ] || cat $results | sed 's/^/run\t/'
  } | awk -F'\t' -v logs="$LOGS" -v mrptp="$MRPT_PARTICLES" '
    function f(v, d) { return (v == "NA" || v == "") ? "—" : sprintf("%." d "f", v) }
    function pm(a, b, d) { return (a == "NA" || a == "") ? "—" : f(a, d) " ± " f(b, d) }
    function thousands(n,   s, out) { s = sprintf("%d", n); out = ""
      while (length(s) > 3) { out = " " substr(s, length(s) - 2) out; s = substr(s, 1, length(s) - 3) }
      return s out }
    $1 == "info" { scans[$2] = $3; secs[$2] = $4; rels[$2] = $5; next }
    $1 == "pub" { k = $2; np[k]++; pubm[k, np[k]] = $3; pubt[k, np[k]] = $4; pubr[k, np[k]] = $5; pubw[k, np[k]] = $6; next }
    $1 == "run" { k = $2 SUBSEP $3; n[k]++; line[k, n[k]] = $0; next }
    END {
      name["intel"] = "Intel Research Lab (intel-raw.log.gz)"; name["fr079"] = "Freiburg building 079 (fr079-raw.log.gz)"
      label["odometry"] = "raw odometry (FLASER odometry fields)"
      label["mrpt-icp"] = "MRPT rbpf-slam, ICP-based (" mrptp " particles)"
      label["mrpt-optimal"] = "MRPT rbpf-slam, optimal sampling (" mrptp " particles)"
      label["ours"] = "sensornet robot_node (default config)"
      label["ours-frontend"] = "sensornet robot_node, its front end alone (frontend_trajectory.txt of the same run)"
      order[1] = "odometry"; order[2] = "mrpt-icp"; order[3] = "mrpt-optimal"; order[4] = "ours"; order[5] = "ours-frontend"
      nl = split(logs, L, ",")
      for (li = 1; li <= nl; li++) {
        lg = L[li]
        print ""
        title = (lg in name) ? name[lg] : lg
        if (lg in scans) title = title ": " thousands(scans[lg]) " scans, " thousands(secs[lg]) " s of data, " thousands(rels[lg]) " relations"
        print "### " title
        print ""
        print "| method | trans. error m (mean ± std) | rot. error deg (mean ± std) | relations used | wall s | CPU s | peak MB |"
        print "|---|---:|---:|---:|---:|---:|---:|"
        for (oi = 1; oi <= 5; oi++) {
          m = order[oi]; k = lg SUBSEP m; if (!(k in n)) continue
          # runs sorted by mean translational error (failed runs last); the median run is shown
          cnt = 0; failed = 0
          for (i = 1; i <= n[k]; i++) {
            split(line[k, i], c, "\t")
            if (c[8] == "NA") { failed++; continue }
            cnt++; tm[cnt] = c[8] + 0; row[cnt] = line[k, i]
          }
          for (i = 2; i <= cnt; i++) { t = tm[i]; rw = row[i]
            for (j = i - 1; j >= 1 && tm[j] > t; j--) { tm[j + 1] = tm[j]; row[j + 1] = row[j] }
            tm[j + 1] = t; row[j + 1] = rw }
          lab = label[m]
          if (cnt == 0) {
            print "| " lab " | failed (" n[k] " run" (n[k] > 1 ? "s" : "") ") | — | — | — | — | — |"
            continue
          }
          split(row[int((cnt + 1) / 2)], c, "\t")
          if (n[k] > 1) lab = lab ", median of " cnt " runs (trans. mean " sprintf("%.4f", tm[1]) "–" sprintf("%.4f", tm[cnt]) " m" (failed ? ", " failed " failed" : "") ")"
          else if (m ~ /^mrpt/) lab = lab ", 1 run"
          used = (c[13] == "NA") ? "—" : c[12] " of " (c[12] + c[13])
          print "| " lab " | " pm(c[8], c[9], 4) " | " pm(c[10], c[11], 3) " | " used " | " f(c[5], 1) " | " f(c[6], 1) " | " f(c[7], 0) " |"
        }
        for (i = 1; i <= np[lg]; i++) {
          split(pubt[lg, i], a, " "); split(pubr[lg, i], b, " ")
          print "| *published:* " pubm[lg, i] " | " (pubt[lg, i] == "-" ? "—" : a[1] " ± " a[2]) " | " \
                (pubr[lg, i] == "-" ? "—" : b[1] " ± " b[2]) " | — | " (pubw[lg, i] == "-" ? "—" : pubw[lg, i]) " | — | — |"
        }
      }
    }'
}

header() {
  local log src=""
  for log in "${LOG_LIST[@]}"; do
    if [ -f "$WORK/$log/ours/run1/source.txt" ]; then src="$src, robot_node on $log at $(cat "$WORK/$log/ours/run1/source.txt")"; fi
  done
  echo "<!-- bench/slam/run_benchmark_relations.sh $(basename "$BUILD") --logs $LOGS, work $WORK, $(date -u +%Y-%m-%d)$src -->"
  echo "Relations metric of Kümmerle et al. 2009 (sensornet-eval relations: mean ± sample std of the absolute errors over the relations used). Wall, user+sys CPU and peak RSS from /usr/bin/time -v on $(nproc) shared cores. MRPT rbpf-slam $(dpkg-query -W -f='${Version}' mrpt-apps 2>/dev/null || echo '?') with its shipped configs, sampleSize=$MRPT_PARTICLES, no GUI; a new random seed every run."
}

{ header; render; } | tee "${MD:-/dev/null}"
if [ -n "$MD" ]; then say "Markdown written to $MD"; fi
