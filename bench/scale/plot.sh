#!/usr/bin/env bash
# The scale curve as an SVG: per-sensor costs against the number of sensors, from the
# scale.csv files of bench/scale/scale_bench.sh runs (one row each, any order).
#
#   bench/scale/plot.sh OUT.svg [--mode MODE] [--hz F] RUN_DIR/scale.csv...
#
# Three series over N, for the runs of one discovery MODE (the csv's mode column; default
# netns-unicast) and one scan rate F (Hz; default 1): a sensor_node's CPU (% of one core),
# fusion_server's CPU per sensor (% of one core / N) and the slowest sensor's discovery (s,
# right axis: DDS discovery where the run logged it, else fusion_server first hearing it). A
# run in which fusion_server did not hear every sensor is drawn hollow.
set -euo pipefail
out=${1:?usage: plot.sh OUT.svg [--mode MODE] [--hz F] scale.csv...}
shift
want=netns-unicast
hz=1
while [ $# -gt 0 ]; do
  case $1 in
    --mode) want=$2; shift 2 ;;
    --hz) hz=$2; shift 2 ;;
    *) break ;;
  esac
done
{ for f in "$@"; do tail -n +2 "$f"; done; } | sort -t, -k1,1n | awk -F, -v want="$want" -v hz="$hz" '
  $2 != want || ($16 == "" ? 10 : $16) != hz { next }
  { r = ++rows; n[r] = $1; mode[r] = $2; heard[r] = $3; dmax[r] = ($19 != "" && $19 != "-" ? $19 : $5) / 1000; scpu[r] = $7
    fcpu[r] = ($1 > 0 ? $9 / $1 : 0)
    if ($1 > nmax) nmax = $1
    if ($7 > ymax) ymax = $7
    if (fcpu[r] > ymax) ymax = fcpu[r]
    if (dmax[r] > dm) dm = dmax[r] }
  function X(v) { return 60 + 520 * v / nmax }
  function Y(v) { return 330 - 280 * v / ymax }
  function D(v) { return 330 - 280 * v / dm }
  function series(name, colour, which,   i, path) {
    path = ""
    for (i = 1; i <= rows; i++) {
      v = (which == 1 ? scpu[i] : (which == 2 ? fcpu[i] : dmax[i]))
      y = (which == 3 ? D(v) : Y(v))
      path = path sprintf("%s%.1f,%.1f", (path == "" ? "" : " "), X(n[i]), y)
      printf "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" fill=\"%s\" stroke=\"%s\"/>\n", X(n[i]), y,
        (heard[i] == n[i] ? colour : "white"), colour
    }
    printf "<polyline points=\"%s\" fill=\"none\" stroke=\"%s\" stroke-width=\"2\"/>\n", path, colour
  }
  END {
    if (rows == 0) { print "plot: no run of mode " want " at " hz " Hz" > "/dev/stderr"; exit 1 }
    if (ymax == 0) ymax = 1; if (dm == 0) dm = 1; ymax *= 1.15; dm *= 1.15
    print "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"680\" height=\"400\" font-family=\"sans-serif\" font-size=\"12\">"
    print "<rect width=\"680\" height=\"400\" fill=\"white\"/>"
    print "<line x1=\"60\" y1=\"330\" x2=\"580\" y2=\"330\" stroke=\"black\"/><line x1=\"60\" y1=\"50\" x2=\"60\" y2=\"330\" stroke=\"black\"/>"
    print "<line x1=\"580\" y1=\"50\" x2=\"580\" y2=\"330\" stroke=\"black\"/>"
    for (k = 0; k <= 4; k++) {
      printf "<text x=\"55\" y=\"%.1f\" text-anchor=\"end\">%.2f</text>\n", Y(ymax * k / 4) + 4, ymax * k / 4
      printf "<text x=\"585\" y=\"%.1f\">%.1f</text>\n", D(dm * k / 4) + 4, dm * k / 4
    }
    for (i = 1; i <= rows; i++) printf "<text x=\"%.1f\" y=\"348\" text-anchor=\"middle\">%d</text>\n", X(n[i]), n[i]
    printf "<text x=\"320\" y=\"368\" text-anchor=\"middle\">sensor_nodes (one process each; %s discovery; scans at %s Hz)</text>\n", want, hz
    print "<text x=\"20\" y=\"190\" transform=\"rotate(-90 20 190)\" text-anchor=\"middle\">% of one core</text>"
    print "<text x=\"660\" y=\"190\" transform=\"rotate(90 660 190)\" text-anchor=\"middle\">slowest discovery (s)</text>"
    series("sensor", "#1f77b4", 1); series("fusion", "#d62728", 2); series("discovery", "#2ca02c", 3)
    print "<text x=\"70\" y=\"30\" fill=\"#1f77b4\">a sensor_node CPU</text>"
    print "<text x=\"230\" y=\"30\" fill=\"#d62728\">fusion_server CPU per sensor</text>"
    print "<text x=\"450\" y=\"30\" fill=\"#2ca02c\">slowest discovery</text>"
    print "</svg>" }' > "$out"
echo "plot: $out"
