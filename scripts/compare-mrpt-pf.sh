#!/usr/bin/env bash
# pm-localize against MRPT's particle filter (pf-localization, Debian's mrpt-apps) on the
# same machine, in the same run, on the same logs and maps, scored by the same scorer
# (pm::evaluation::compare: pm-localize --reference for pm, bench/compare/pm_score for
# the PF). Logs: MRPT's localization_demo, Radish Intel and FR079. docs/performance.md
# explains the choices and holds the last table.
#
#   scripts/compare-mrpt-pf.sh                full run (~10 min on 2 cores), outputs in build/compare/
#   scripts/compare-mrpt-pf.sh --quick        Intel and the demo, tracking with 500 particles only
#   scripts/compare-mrpt-pf.sh --global-only  global localisation only (and pm's tracking runs,
#                                             the reference between keyframes): ~2 min
#   scripts/compare-mrpt-pf.sh --out DIR      outputs elsewhere
#   scripts/compare-mrpt-pf.sh --logs intel   only these logs (comma list of demo, intel, fr079)
#   scripts/compare-mrpt-pf.sh --pm-only      rerun pm's side only: the PF runs already in
#                                             the output folder are reused (their results do
#                                             not depend on pm's code), so pm can be
#                                             re-measured in a minute after a change
#
# Idempotent: converted inputs and maps are made once and reused; every run is redone and
# its outputs overwritten (with --pm-only, every pm run). Needs ../shared/datasets beside the checkout (PM_SHARED_DATASETS
# overrides) and MRPT's datasets (mrpt-common). PM_BUILD_DIR (default build) picks the build.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)

QUICK=0
GLOBAL_ONLY=0
PM_ONLY=0
ONLY_LOGS=""
BUILD_DIR=${PM_BUILD_DIR:-build}
OUT=""
while (($#)); do
  case "$1" in
    --quick) QUICK=1 ;;
    --global-only) GLOBAL_ONLY=1 ;;
    --pm-only) PM_ONLY=1 ;;
    --logs) ONLY_LOGS=${2:?--logs needs a list, e.g. intel,fr079}; shift ;;
    --out) OUT=${2:?--out needs a folder}; shift ;;
    -h|--help) sed -n 2,21p "$0"; exit 0 ;;
    *) echo "compare-mrpt-pf: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done
OUT=${OUT:-$BUILD_DIR/compare}
SHARED=${PM_SHARED_DATASETS:-$ROOT/../shared/datasets}
RADISH=$SHARED/radish
MRPT_DATA=/usr/share/mrpt/datasets
MRPT_DEMO_INI=/usr/share/mrpt/config_files/pf-localization/localization_demo.ini

PM_MAP_BUILD=$BUILD_DIR/apps/pm-map-build/pm-map-build
PM_LOCALIZE=$BUILD_DIR/apps/pm-localize/pm-localize
PM_SCORE=$BUILD_DIR/bench/compare/pm_score
if [ ! -x "$PM_MAP_BUILD" ] || [ ! -x "$PM_LOCALIZE" ] || [ ! -x "$PM_SCORE" ]; then
  scripts/setup.sh
fi
# GNU time for whole-process time and peak memory.
if [ ! -x /usr/bin/time ]; then
  echo "compare-mrpt-pf: installing the Debian package 'time'"
  SUDO=""
  if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends time
fi
for tool in pf-localization carmen2rawlog carmen2simplemap; do
  command -v "$tool" > /dev/null || { echo "compare-mrpt-pf: $tool missing (mrpt-apps)" >&2; exit 1; }
done
for f in "$RADISH/intel.clf.bz2" "$RADISH/intel-corrected.log.gz" "$RADISH/fr079.clf.bz2" \
         "$RADISH/freiburg-079-corrected.log.gz" "$MRPT_DATA/localization_demo.rawlog" \
         "$MRPT_DATA/localization_demo.simplemap.gz" "$MRPT_DEMO_INI"; do
  [ -f "$f" ] || { echo "compare-mrpt-pf: missing dataset file $f" >&2; exit 1; }
done

IN=$OUT/inputs
RUNS=$OUT/runs
mkdir -p "$IN" "$RUNS"
OUT_ABS=$(cd "$OUT" && pwd)
IN_ABS=$OUT_ABS/inputs
RUNS_ABS=$OUT_ABS/runs

# --- settings --------------------------------------------------------------------------
# Tracking: the PF starts uniform within 0.5 m / 10 deg of the pose pm starts from, with a
# fixed particle count (KLD off, so the count is what the row says): "particles
# LF_decimation". Decimation 5 uses every 5th beam (36 of Intel's 180); MRPT's demo ini uses
# 20 (9 beams), which costs the PF accuracy (docs/performance.md); decimation 1 uses every
# beam. 200 and 500 are the paper's particle counts (Lauer et al.), 2000 the count of the
# earlier Intel measurement in ../shared/datasets/README.md.
TRACK_PF=("200 5" "500 5" "2000 5" "500 1" "2000 1")
# Global: particles uniform over the free cells of the whole map at the density of MRPT's
# own demo ini (40,000 over its 20 x 10 m box = 200 per m2), KLD on as in that ini, so the
# filter shrinks once it has converged. Radish logs: the first GLOBAL_SCANS scans only
# (about 5 min of log; after convergence it is tracking, measured above), the same prefix
# for pm.
GLOBAL_PARTICLES_PER_M2=200
GLOBAL_DECIMATION=5
GLOBAL_SCANS=1500
# A global localiser is right at a scan when within these of the reference there.
DECIDE_XY_M=0.3
DECIDE_THETA_DEG=10
PM_REPEATS=3
LOGS=(demo intel fr079)
if ((QUICK)); then
  TRACK_PF=("500 5")
  LOGS=(demo intel)
fi
if ((QUICK && GLOBAL_ONLY)); then
  echo "compare-mrpt-pf: --quick has no global runs; --global-only and --quick exclude each other" >&2
  exit 2
fi
((!GLOBAL_ONLY)) || TRACK_PF=()
if [ -n "$ONLY_LOGS" ]; then
  LOGS=()
  for name in ${ONLY_LOGS//,/ }; do
    case "$name" in
      demo|intel|fr079) LOGS+=("$name") ;;
      *) echo "compare-mrpt-pf: --logs: unknown log '$name' (demo, intel, fr079)" >&2; exit 2 ;;
    esac
  done
fi
# MRPT's own unit test expects the demo to end near this pose; the demo has no reference.
DEMO_FINAL="15.89 -10.0 4.8"
DEMO_INIT="3.4867,-10.2261,-28.70"

log() { echo "compare-mrpt-pf: $*"; }
beams_label() { if [ "$1" = 1 ]; then echo "every beam"; else echo "every ${1}th beam"; fi; }

# --- inputs (made once) ----------------------------------------------------------------
# A CARMEN log for MRPT's tools: the PARAM line that tells carmen2rawlog / carmen2simplemap
# the beam spacing (MRPT 2.5 assumes 0.5 deg, turning 180-beam scans into 90 deg ones), put
# before the first record. $1 text log, $2 degrees per beam, $3 output.
with_resolution_param() {
  awk -v res="$2" '!done && $1 != "#" {print "PARAM laser_front_laser_resolution " res " nohost 0"; done = 1} {print}' "$1" > "$3.tmp"
  mv "$3.tmp" "$3"
}
# The records up to and including the N-th laser line ($2) of a CARMEN log $1 -> $3.
carmen_prefix() {
  awk -v n="$2" '{print} $1 == "FLASER" || $1 == "RLASER" {if (++k == n) exit}' "$1" > "$3.tmp"
  mv "$3.tmp" "$3"
}
# Beams of the first FLASER line.
carmen_beams() { awk '$1 == "FLASER" {print $2; exit}' "$1"; }
# Map bounds and free area from a .pmmap: "x0 x1 y0 y1 free_m2".
map_geometry() {
  "$PM_MAP_BUILD" --info "$1" | awk '
    {gsub(",", "")}
    /^resolution:/ {res = $2}
    /^extent:/ {x0 = $3; x1 = $5; y0 = $7; y1 = $9}
    /^cells:/ {free = $5}
    END {printf "%s %s %s %s %.1f\n", x0, x1, y0, y1, free * res * res}'
}

prepare_radish() {  # $1 intel|fr079
  local name=$1 raw ref
  if [ "$name" = intel ]; then raw=$RADISH/intel.clf.bz2; ref=$RADISH/intel-corrected.log.gz
  else raw=$RADISH/fr079.clf.bz2; ref=$RADISH/freiburg-079-corrected.log.gz; fi
  [ -s "$IN/$name.clf" ] || { bzcat "$raw" > "$IN/$name.clf.tmp"; mv "$IN/$name.clf.tmp" "$IN/$name.clf"; }
  local beams res
  beams=$(carmen_beams "$IN/$name.clf")
  res=$(awk -v n="$beams" 'BEGIN {print (n % 2 ? 180 / (n - 1) : 180 / n)}')
  if [ ! -s "$IN/$name.rawlog" ]; then
    with_resolution_param "$IN/$name.clf" "$res" "$IN/$name-mrpt.log"
    carmen2rawlog -q -w -i "$IN/$name-mrpt.log" -o "$IN/$name.rawlog" > "$IN/$name.rawlog.txt" 2>&1
  fi
  if [ ! -s "$IN/$name-prefix.rawlog" ]; then
    carmen_prefix "$IN/$name.clf" "$GLOBAL_SCANS" "$IN/$name-prefix.clf"
    with_resolution_param "$IN/$name-prefix.clf" "$res" "$IN/$name-prefix-mrpt.log"
    carmen2rawlog -q -w -i "$IN/$name-prefix-mrpt.log" -o "$IN/$name-prefix.rawlog" \
      > "$IN/$name-prefix.rawlog.txt" 2>&1
  fi
  if [ ! -s "$IN/$name.simplemap.gz" ]; then
    zcat "$ref" > "$IN/$name-corrected.log"
    with_resolution_param "$IN/$name-corrected.log" "$res" "$IN/$name-corrected-mrpt.log"
    carmen2simplemap -q -w -i "$IN/$name-corrected-mrpt.log" -o "$IN/$name.simplemap.gz" \
      > "$IN/$name.simplemap.txt" 2>&1
  fi
  [ -s "$IN/$name.pmmap" ] || "$PM_MAP_BUILD" "$ref" --out "$IN/$name.pmmap" --quiet
}
prepare_demo() {
  [ -s "$IN/demo.pmmap" ] ||
    "$PM_MAP_BUILD" "$MRPT_DATA/localization_demo.simplemap.gz" --out "$IN/demo.pmmap" --quiet
}

# --- runs ------------------------------------------------------------------------------
# Runs a command under GNU time: stdout/stderr to $RUNS/$1.out/.err, time -v to .time.
timed() {
  local name=$1; shift
  /usr/bin/time -v -o "$RUNS/$name.time" "$@" > "$RUNS/$name.out" 2> "$RUNS/$name.err" || {
    echo "compare-mrpt-pf: run $name failed (see $RUNS/$name.err)" >&2
    tail -5 "$RUNS/$name.err" >&2
    return 1
  }
}
# "wall_s cpu_s peak_mb" of a run.
time_fields() {
  awk -F': ' '
    /User time/ {cpu += $2} /System time/ {cpu += $2}
    /Elapsed \(wall clock\)/ {n = split($2, p, ":"); w = 0; for (i = 1; i <= n; i++) w = w * 60 + p[i]}
    /Maximum resident set size/ {rss = $2 / 1024}
    END {printf "%.2f %.2f %.0f\n", w, cpu, rss}' "$RUNS/$1.time"
}
# "median_ms p99_ms" of numbers (one per line, in $2 units per ms: 1e-3 for seconds, 1e3 for us).
step_quantiles() {
  sort -g "$1" | awk -v scale="$2" '
    {v[n++] = $1 / scale}
    function q(x,   pos, i, f) {pos = x * (n - 1); i = int(pos); f = pos - i;
                                 return i + 1 < n ? v[i] * (1 - f) + v[i + 1] * f : v[i]}
    END {if (n == 0) print "nan nan"; else printf "%.3f %.3f\n", q(0.5), q(0.99)}'
}
ini_value() {  # $1 file $2 section $3 key
  awk -v s="[$2]" -v k="$3" '$0 == s {in_s = 1; next} /^\[/ {in_s = 0}
    in_s && $1 == k {print $3; exit}' "$1"
}
# --- global runs: the reference at every scan, and when each localiser got it right ---------
# A global localiser is right at a scan when it is within DECIDE_XY_M / DECIDE_THETA_DEG of
# the reference there (settings above). The corrected logs hold keyframes only (Intel: 910
# of 13,631 scans, the first 33 s in), so the reference at scan k is the nearest keyframe (in
# scans) carried to k by the motion of pm's tracking run from the known start between the
# keyframe's own scan and k (scan-matched; Intel's raw odometry reads the 20 deg turn before
# its first keyframe as 26 deg). At a keyframe's scan it is the keyframe itself. A
# keyframe's scan is the raw scan within 0.05 s of its logger time with the same ranges to
# the centimetre (the Intel log stamps bursts of scans within ms of each other).
# $1 raw CARMEN log, $2 corrected log (.gz or not), $3 pm's tracking --steps CSV, $4 output:
# per laser line k of $1 "k t_s ref_x ref_y ref_theta mount_x mount_y mount_theta gap_s"
# (log time since the first scan as pm-localize counts it, the laser's reference pose, the
# laser in the vehicle frame, the log time between scan k and its keyframe).
scan_reference() {
  zcat -f "$2" | awk -v raw="$1" -v track="$3" '
    function wrap(a) { while (a > PI) a -= 2 * PI; while (a < -PI) a += 2 * PI; return a }
    function key(   i, s) { s = ""; for (i = 3; i < $2 + 3; i++) s = s " " sprintf("%.2f", $i); return s }
    BEGIN { PI = atan2(0, -1); nr = 0; nk = 0
      while ((getline line < raw) > 0) {
        split(line, f, " ")
        if (f[1] != "FLASER" && f[1] != "RLASER") continue
        m = f[2]; k = nr++
        ipc[k] = f[m + 9]; lg[k] = f[m + 11]
        # the laser in the vehicle frame: between(odometry pose, laser pose)
        dx = f[m + 3] - f[m + 6]; dy = f[m + 4] - f[m + 7]; c = cos(f[m + 8]); sn = sin(f[m + 8])
        mx[k] = c * dx + sn * dy; my[k] = -sn * dx + c * dy; mt[k] = wrap(f[m + 5] - f[m + 8])
        s = ""; for (i = 3; i < m + 3; i++) s = s " " sprintf("%.2f", f[i])
        bykey[s] = (s in bykey) ? bykey[s] " " k : k
      }
      # pm tracking: the laser pose at each scan = robot pose (+) mount
      while ((getline line < track) > 0) {
        n = split(line, f, ",")
        if (f[1] == "step" || f[5] == "") continue
        k = f[2] + 0; th = f[7] * PI / 180; c = cos(th); sn = sin(th)
        tx[k] = f[5] + c * mx[k] - sn * my[k]; ty[k] = f[6] + sn * mx[k] + c * my[k]
        tt[k] = wrap(th + mt[k])
      }
    }
    $1 == "FLASER" || $1 == "RLASER" {
      m = $2; t = $(m + 11); s = key(); best = -1; bdt = 0.05
      if (s in bykey) { c = split(bykey[s], cand, " ")
        for (i = 1; i <= c; i++) { d = lg[cand[i]] - t; if (d < 0) d = -d; if (d <= bdt) { bdt = d; best = cand[i] } } }
      if (best < 0) for (i = 0; i < nr; i++) { d = lg[i] - t; if (d < 0) d = -d; if (d <= bdt) { bdt = d; best = i } }
      if (best < 0 || !(best in tx)) next
      kf[nk] = best + 0; kx[nk] = $(m + 3); ky[nk] = $(m + 4); kt[nk] = $(m + 5); nk++
    }
    END {
      if (nk == 0) { print "scan_reference: no keyframe matched a scan" > "/dev/stderr"; exit 1 }
      j = 0
      for (k = 0; k < nr; k++) {
        while (j + 1 < nk && (kf[j + 1] - k) ^ 2 <= (kf[j] - k) ^ 2) j++
        if (!(k in tx)) continue  # no tracking pose to carry the keyframe with
        a = kf[j]
        dx = tx[k] - tx[a]; dy = ty[k] - ty[a]; c = cos(tt[a]); sn = sin(tt[a])
        bx = c * dx + sn * dy; by = -sn * dx + c * dy; bt = wrap(tt[k] - tt[a])
        c = cos(kt[j]); sn = sin(kt[j])
        gap = lg[k] - lg[a]; if (gap < 0) gap = -gap
        printf "%d %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.3f\n", k, ipc[k] - ipc[0],
          kx[j] + c * bx - sn * by, ky[j] + sn * bx + c * by, wrap(kt[j] + bt),
          mx[k], my[k], mt[k], gap
      }
    }' > "$4.tmp"
  mv "$4.tmp" "$4"
}
# The same lines for the demo, which has no reference: pm's tracking run from the known
# start pose ($1, its --steps CSV; robot poses, mount 0) stands in for it. -> $2
csv_reference() {
  awk -F, 'NR == 2 {t0 = $3} NR > 1 && $5 != "" {
    printf "%d %.6f %s %s %.6f 0 0 0 0\n", $2, $3 - t0, $5, $6, $7 * 3.14159265358979 / 180}' "$1" > "$2.tmp"
  mv "$2.tmp" "$2"
}
# Errors of robot poses "k x y theta_deg" on stdin against a scan reference $1:
# "k pos_err_m heading_err_deg gap_s t_s".
pose_errors() {
  awk -v ref="$1" '
    function wrap(a) { while (a > PI) a -= 2 * PI; while (a < -PI) a += 2 * PI; return a }
    BEGIN { PI = atan2(0, -1)
      while ((getline line < ref) > 0) { split(line, f, " "); k = f[1]
        t[k] = f[2]; rx[k] = f[3]; ry[k] = f[4]; rt[k] = f[5]; mx[k] = f[6]; my[k] = f[7]; mt[k] = f[8]; g[k] = f[9] } }
    ($1 in rx) { k = $1; th = $4 * PI / 180; c = cos(th); s = sin(th)
      x = $2 + c * mx[k] - s * my[k]; y = $3 + s * mx[k] + c * my[k]
      d = wrap(th + mt[k] - rt[k]); if (d < 0) d = -d
      printf "%d %.4f %.3f %.3f %.3f\n", k, sqrt((x - rx[k]) ^ 2 + (y - ry[k]) ^ 2), d * 180 / PI, g[k], t[k] }'
}
# "right|WRONG pos_err heading_err gap" of errors lines on stdin (the first one only).
judge_first() {
  awk -v dxy="$DECIDE_XY_M" -v dth="$DECIDE_THETA_DEG" 'NR == 1 {
    printf "%s %s %s %s\n", ($2 <= dxy && $3 <= dth) ? "right" : "WRONG", $2, $3, $4; exit}'
}
# The first scan from which every later error is within the bounds (errors on stdin):
# "k t_s" or nothing.
settled_from() {
  awk -v dxy="$DECIDE_XY_M" -v dth="$DECIDE_THETA_DEG" '
    {ok = $2 <= dxy && $3 <= dth; if (!ok) first = ""; else if (first == "") {first = $1; ft = $5}}
    END {if (first != "") print first, ft}'
}

# Where the reference of a global row's scan came from: $1 the reference ("" for the demo),
# $2 the gap column of scan_reference.
reference_note() {
  if [ -z "$1" ]; then echo "judged against pm's tracking run from the known start"
  elif awk -v g="$2" 'BEGIN {exit !(g == 0)}'; then echo "judged against a keyframe"
  else echo "judged against a keyframe $2 s away carried by pm's tracking run"; fi
}

# The PF's mean after every step, from its log lines "PDF estimation: (x,y,phideg)", as TUM
# rows whose t is the step index (its own timestamps are the conversion time).
pf_tum() {
  grep -o 'PDF estimation: ([^)]*)' "$1" | sed -e 's/.*(//' -e 's/deg)//' |
    awk -F, '{th = $3 * 3.14159265358979 / 180;
              printf "%d %s %s 0 0 0 %.9f %.9f\n", NR - 1, $1, $2, sin(th / 2), cos(th / 2)}'
}
# An ini for pf-localization from MRPT's demo ini: headless, outputs under $RUNS, 0.05 m grid.
# $1 map $2 rawlog $3 out prefix $4 particles $5 track|global $6 LF_decimation,
# track: $7 $8 $9 = init x y yaw_deg; global: $7..$10 = x0 x1 y0 y1.
pf_ini() {
  local map=$1 raw=$2 out=$3 n=$4 mode=$5 dec=$6
  local adaptive=0 initmode=1 x0 x1 y0 y1 yaw0 yaw1
  if [ "$mode" = global ]; then
    adaptive=1; initmode=0; x0=$7; x1=$8; y0=$9; y1=${10}; yaw0=-180; yaw1=180
  else
    x0=$(awk -v a="$7" 'BEGIN {print a - 0.5}'); x1=$(awk -v a="$7" 'BEGIN {print a + 0.5}')
    y0=$(awk -v a="$8" 'BEGIN {print a - 0.5}'); y1=$(awk -v a="$8" 'BEGIN {print a + 0.5}')
    yaw0=$(awk -v a="$9" 'BEGIN {print a - 10}'); yaw1=$(awk -v a="$9" 'BEGIN {print a + 10}')
  fi
  sed -e "s#^map_file=.*#map_file=$map#" -e "s#^rawlog_file=.*#rawlog_file=$raw#" \
      -e "s#^logOutput_dir=.*#logOutput_dir=$out#" \
      -e "s#^3DSceneFrequency=.*#3DSceneFrequency=-1#" \
      -e "s#^SHOW_PROGRESS_3D_REAL_TIME.*#SHOW_PROGRESS_3D_REAL_TIME=false#" \
      -e "s#^particles_count=.*#particles_count=$n#" \
      -e "s#^adaptiveSampleSize=.*#adaptiveSampleSize=$adaptive#" \
      -e "s#^KLD_maxSampleSize=.*#KLD_maxSampleSize=$n#" \
      -e "s#^init_PDF_mode=.*#init_PDF_mode=$initmode#" \
      -e "s#^init_PDF_min_x=.*#init_PDF_min_x=$x0\ninit_PDF_min_yaw_deg=$yaw0\ninit_PDF_max_yaw_deg=$yaw1#" \
      -e "s#^init_PDF_max_x=.*#init_PDF_max_x=$x1#" \
      -e "s#^init_PDF_min_y=.*#init_PDF_min_y=$y0#" -e "s#^init_PDF_max_y=.*#init_PDF_max_y=$y1#" \
      -e "s#^resolution=.*#resolution=0.05#" -e "s#^LF_decimation=.*#LF_decimation=$dec#" \
      "$MRPT_DEMO_INI"
}

ROWS=$OUT/rows.tsv
# Global rows also say when the localiser decided (pm) or settled (the PF: within
# DECIDE_XY_M / DECIDE_THETA_DEG of the reference for good): log time and the sum of its
# step times up to then, its error there and the verdict; their accuracy columns cover only
# the poses after that scan. Tracking rows have "-" there.
printf 'log\tmode\tlocaliser\tsteps\tstep_median_ms\tstep_p99_ms\twall_s\tcpu_s\tpeak_MB\tpos_mean_m\tpos_median_m\tpos_max_m\theading_median_deg\tmatched\tdecision_log_s\tdecision_steps_s\tdecision_pos_m\tdecision_heading_deg\tdecision\tnote\n' > "$ROWS.tmp"
row() { local IFS=$'\t'; echo "$*" >> "$ROWS.tmp"; }
failed_row() { row "$1" "$2" "$3" - - - - - - - - - - - - - - - - "failed"; }

# pm-localize; $1 run name, $2 log name, $3 mode, $4 map, $5 log file, $6 config, $7 init
# ("" for --global), $8 reference ("" for none); global runs: $9 --compass spec, ${10} the
# row's label, ${11} the scan reference (scan_reference / csv_reference).
run_pm() {
  local name=$1 logname=$2 mode=$3 map=$4 logf=$5 cfg=$6 init=$7 ref=$8
  local compass=${9:-} label=${10:-pm-localize} scanref=${11:-}
  local args=(--map "$map" --log "$logf" --config "$cfg" --out "$RUNS/$name.tum"
              --steps "$RUNS/$name.csv" --summary "$RUNS/$name.ini" --quiet)
  if [ -n "$init" ]; then args+=(--init "$init"); else args+=(--global --compass "$compass"); fi
  [ -z "$ref" ] || args+=(--reference "$ref")
  log "$name: pm-localize ${args[*]} (x$PM_REPEATS)"
  # pm's runs last seconds, so a burst of other load skews one: run it PM_REPEATS times and
  # keep the run with the median step time (the PF runs last minutes and average it out).
  local i
  for ((i = 1; i <= PM_REPEATS; i++)); do
    args[7]=$RUNS/$name.r$i.tum; args[9]=$RUNS/$name.r$i.csv; args[11]=$RUNS/$name.r$i.ini
    timed "$name.r$i" "$PM_LOCALIZE" "${args[@]}" || { failed_row "$logname" "$mode" "$label"; return; }
  done
  local pick
  pick=$(for ((i = 1; i <= PM_REPEATS; i++)); do
           echo "$(ini_value "$RUNS/$name.r$i.ini" timing step_median_us) $i"
         done | sort -g | awk '{r[NR] = $2} END {print r[int((NR + 1) / 2)]}')
  local ext
  for ext in tum csv ini time out err; do cp "$RUNS/$name.r$pick.$ext" "$RUNS/$name.$ext"; done
  local s=$RUNS/$name.ini med p99 acc note="" decided=true poses
  local dec=(- - - - -)
  med=$(awk -v v="$(ini_value "$s" timing step_median_us)" 'BEGIN {printf "%.3f", v / 1000}')
  p99=$(awk -v v="$(ini_value "$s" timing step_p99_us)" 'BEGIN {printf "%.3f", v / 1000}')
  poses=$(ini_value "$s" run poses)
  if [ -z "$init" ]; then
    decided=$(ini_value "$s" global decided)
    if [ "$decided" = true ]; then
      # The first pose written is the decision's (METHOD §4); judged against the reference
      # at its scan. Then: does it stay within the bounds?
      local first verdict perr herr gap settled k0
      first=$(awk -F, 'NR > 1 && $5 != "" {print $2, $5, $6, $7; exit}' "$RUNS/$name.csv")
      k0=${first%% *}
      read -r verdict perr herr gap <<< "$(pose_errors "$scanref" <<< "$first" | judge_first)"
      settled=$(awk -F, 'NR > 1 && $5 != "" {print $2, $5, $6, $7}' "$RUNS/$name.csv" |
                pose_errors "$scanref" | settled_from)
      dec=("$(awk -v v="$(ini_value "$s" global decision_log_s)" 'BEGIN {printf "%.2f", v}')"
           "$(awk -v v="$(ini_value "$s" global decision_cpu_s)" 'BEGIN {printf "%.3f", v}')"
           "${perr:--}" "${herr:--}" "${verdict:-unjudged}")
      note="decided at scan $k0, $(reference_note "$ref" "$gap")"
      if [ -z "$settled" ]; then note+="; outside the bounds at the end"
      elif [ "${settled%% *}" != "$k0" ]; then note+="; within the bounds for good from scan ${settled%% *}"; fi
    else
      note="no decision in $(ini_value "$s" run steps) steps (no pose written)"
      dec=(- - - - none)
    fi
    if grep -q "running without the compass" "$RUNS/$name.out"; then
      note+="; no compass reading in its first compass_wait_s: ran without it"
    fi
    local lost restarts
    lost=$(ini_value "$s" run lost); restarts=$(ini_value "$s" run restarts)
    [ "$lost$restarts" = 00 ] || note+="; LOST $lost steps, $restarts restarts"
  fi
  if [ "$decided" != true ] || [ "$poses" = 0 ]; then
    acc="- - - - -"
  elif [ -n "$ref" ]; then
    acc="$(ini_value "$s" accuracy position_mean_m) $(ini_value "$s" accuracy position_median_m) $(ini_value "$s" accuracy position_max_m) $(ini_value "$s" accuracy heading_median_deg) $(ini_value "$s" accuracy matched)"
  else
    local fx fy ft
    read -r fx fy ft <<< "$(ini_value "$s" run final_x_m) $(ini_value "$s" run final_y_m) $(ini_value "$s" run final_theta_deg)"
    acc=$(awk -v x="$fx" -v y="$fy" -v t="$ft" -v ref="$DEMO_FINAL" 'BEGIN {split(ref, r, " ");
      d = t - r[3]; while (d > 180) d -= 360; while (d < -180) d += 360; if (d < 0) d = -d;
      printf "final:%.4f - - %.3f final-pose", sqrt((x - r[1])^2 + (y - r[2])^2), d}')
    note="final pose vs MRPT's test pose${note:+; $note}"
  fi
  row "$logname" "$mode" "$label" "$(ini_value "$s" run steps)" "$med" "$p99" $(time_fields "$name") $acc "${dec[@]}" "$note"
}

# pf-localization; $1 run name, $2 log name, $3 mode, $4 ini, $5 raw CARMEN log for
# pm_score ("" for the demo), $6 reference, $7 label, $8 the scan reference of global runs.
run_pf() {
  local name=$1 logname=$2 mode=$3 ini=$4 raw=$5 ref=$6 label=$7 scanref=${8:-}
  if ((PM_ONLY)); then
    # Reuse: the run's output, timing and output folder must be there from a full run.
    if [ ! -s "$RUNS/$name.out" ] || [ ! -s "$RUNS/$name.time" ] ||
       ! ls -d "$RUNS_ABS/$name"_000_* > /dev/null 2>&1; then
      echo "compare-mrpt-pf: --pm-only: no PF run $name in $RUNS to reuse (run once without --pm-only)" >&2
      failed_row "$logname" "$mode" "$label"
      return
    fi
    log "$name: reusing the PF run in $RUNS (--pm-only)"
  else
    log "$name: pf-localization $ini"
    timed "$name" pf-localization "$ini" || { failed_row "$logname" "$mode" "$label"; return; }
  fi
  pf_tum "$RUNS/$name.out" > "$RUNS/$name.tum"
  local dir med p99 steps acc note=""
  local dec=(- - - - -)
  dir=$(ls -d "$RUNS_ABS/$name"_000_* | head -1)
  read -r med p99 <<< "$(step_quantiles "$dir/exec_times.txt" 0.001)"
  steps=$(wc -l < "$RUNS/$name.tum")
  # Global: the step from which the PF's mean stays within the bounds ("settled"), the log
  # time and the PF's own step times (exec_times.txt, s) up to it; accuracy after it only.
  local settled="" k=0
  if [[ $mode == global* ]]; then
    awk '{print $1, $2, $3, 2 * atan2($7, $8) * 180 / 3.14159265358979}' "$RUNS/$name.tum" |
      pose_errors "$scanref" > "$RUNS/$name.errors"
    settled=$(settled_from < "$RUNS/$name.errors")
    if [ ! -s "$RUNS/$name.errors" ]; then
      dec=(- - - - unjudged)
      note="no reference at the scans"
    elif [ -n "$settled" ]; then
      local t
      read -r k t <<< "$settled"
      dec=("$(awk -v v="$t" 'BEGIN {printf "%.2f", v}')"
           "$(awk -v k="$k" 'NR <= k + 1 {s += $1} END {printf "%.3f", s}' "$dir/exec_times.txt")"
           $(awk -v k="$k" '$1 == k {print $2, $3}' "$RUNS/$name.errors") settled)
      note="settled at scan $k"
    else
      dec=(- - - - never)
      note="not within the bounds for good by the end"
    fi
  fi
  if [ -n "$raw" ]; then
    local est=$RUNS/$name.tum rawlog=$raw
    if [ -n "$settled" ] && [ "$k" -gt 0 ]; then
      # pm_score pairs TUM row i with laser line i: drop the first k of both.
      est=$RUNS/$name.after.tum; rawlog=$RUNS/$name.after.clf
      tail -n +"$((k + 1))" "$RUNS/$name.tum" > "$est"
      awk -v k="$k" '($1 == "FLASER" || $1 == "RLASER") && n++ < k {next} {print}' "$raw" > "$rawlog"
    fi
    "$PM_SCORE" --estimate "$est" --log "$rawlog" --reference "$ref" \
      --summary "$RUNS/$name.score.ini" > "$RUNS/$name.score.txt"
    local s=$RUNS/$name.score.ini
    acc="$(ini_value "$s" accuracy position_mean_m) $(ini_value "$s" accuracy position_median_m) $(ini_value "$s" accuracy position_max_m) $(ini_value "$s" accuracy heading_median_deg) $(ini_value "$s" accuracy matched)"
    if [[ $mode == global* ]] && [ -n "$settled" ]; then
      note+=", $(reference_note "$ref" "$(awk -v k="$k" '$1 == k {print $9}' "$scanref")")"
    fi
  else
    acc=$(tail -1 "$RUNS/$name.tum" | awk -v ref="$DEMO_FINAL" '{split(ref, r, " ");
      t = 2 * atan2($7, $8) * 180 / 3.14159265358979; d = t - r[3];
      while (d > 180) d -= 360; while (d < -180) d += 360; if (d < 0) d = -d;
      printf "final:%.4f - - %.3f final-pose", sqrt(($2 - r[1])^2 + ($3 - r[2])^2), d}')
    if [[ $mode == global* ]]; then note="final pose vs MRPT's test pose; $note, $(reference_note "" 0)"
    else note="final pose vs MRPT's test pose"; fi
  fi
  row "$logname" "$mode" "$label" "$steps" "$med" "$p99" $(time_fields "$name") $acc "${dec[@]}" "$note"
}

PM_HAS_GLOBAL=0
if "$PM_LOCALIZE" --help 2>/dev/null | grep -q -- '--global'; then PM_HAS_GLOBAL=1; fi

{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "cpu: $(awk -F': ' '/model name/ {print $2; exit}' /proc/cpuinfo) x $(nproc)"
  echo "memory: $(awk '/MemTotal/ {printf "%.0f GB", $2 / 1048576}' /proc/meminfo)"
  echo "os: $(. /etc/os-release && echo "$PRETTY_NAME")"
  echo "mrpt-apps: $(dpkg-query -W -f='${Version}' mrpt-apps 2>/dev/null || echo unknown)"
  echo "pm-localize --global: $( ((PM_HAS_GLOBAL)) && echo yes || echo 'no (pm global rows skipped)')"
  echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
  if ((PM_ONLY)); then echo "PF rows: reused from the earlier run in $RUNS (--pm-only; see their .time files for when)"; fi
} > "$OUT/machine.txt"

for name in "${LOGS[@]}"; do
  if [ "$name" = demo ]; then
    log "preparing the demo's map"
    prepare_demo
    map=$IN_ABS/demo.pmmap
    read -r gx0 gx1 gy0 gy1 free <<< "$(map_geometry "$map")"
    run_pm demo-track-pm demo tracking "$map" "$MRPT_DATA/localization_demo.rawlog" \
      configs/mrpt-demo.ini "$DEMO_INIT" ""
    for cfg in "${TRACK_PF[@]}"; do
      read -r n dec <<< "$cfg"
      r=demo-track-pf$n-d$dec
      pf_ini "$MRPT_DATA/localization_demo.simplemap.gz" "$MRPT_DATA/localization_demo.rawlog" \
        "$RUNS_ABS/$r" "$n" track "$dec" ${DEMO_INIT//,/ } > "$RUNS/$r.ini"
      run_pf "$r" demo tracking "$RUNS/$r.ini" "" "" "PF $n, $(beams_label "$dec")"
    done
    if ((!QUICK)); then
      # No reference: pm's tracking run from the known start stands in (csv_reference).
      scanref=$RUNS/demo.scanref
      if [ -s "$RUNS/demo-track-pm.csv" ]; then csv_reference "$RUNS/demo-track-pm.csv" "$scanref"
      else : > "$scanref"; fi  # the tracking run failed: global rows unjudged
      if ((PM_HAS_GLOBAL)); then
        run_pm demo-global-pm demo global "$map" "$MRPT_DATA/localization_demo.rawlog" \
          configs/mrpt-demo.ini "" "" none "pm-localize --global, no compass" "$scanref"
        run_pm demo-global-pm-compass demo global "$map" "$MRPT_DATA/localization_demo.rawlog" \
          configs/mrpt-demo.ini "" "" "reference:$RUNS_ABS/demo-track-pm.tum" \
          "pm-localize --global, compass from pm's tracking run (5 deg noise, test aid)" "$scanref"
      fi
      n=$(awk -v a="$free" -v d="$GLOBAL_PARTICLES_PER_M2" 'BEGIN {printf "%d", int(a * d / 1000 + 0.5) * 1000}')
      r=demo-global-pf$n
      pf_ini "$MRPT_DATA/localization_demo.simplemap.gz" "$MRPT_DATA/localization_demo.rawlog" \
        "$RUNS_ABS/$r" "$n" global "$GLOBAL_DECIMATION" "$gx0" "$gx1" "$gy0" "$gy1" > "$RUNS/$r.ini"
      run_pf "$r" demo global "$RUNS/$r.ini" "" "" "PF $n (KLD), $(beams_label "$GLOBAL_DECIMATION")" \
        "$scanref"
    fi
    continue
  fi
  log "preparing $name (decompressed log, MRPT rawlog and simplemap, pm map)"
  prepare_radish "$name"
  if [ "$name" = intel ]; then ref=$RADISH/intel-corrected.log.gz
  else ref=$RADISH/freiburg-079-corrected.log.gz; fi
  map=$IN_ABS/$name.pmmap
  read -r gx0 gx1 gy0 gy1 free <<< "$(map_geometry "$map")"
  # The raw log decompressed, for both: neither side spends its time in bzip2.
  run_pm "$name-track-pm" "$name" tracking "$map" "$IN_ABS/$name.clf" configs/radish.ini 0,0,0 "$ref"
  for cfg in "${TRACK_PF[@]}"; do
    read -r n dec <<< "$cfg"
    r=$name-track-pf$n-d$dec
    pf_ini "$IN_ABS/$name.simplemap.gz" "$IN_ABS/$name.rawlog" "$RUNS_ABS/$r" "$n" track "$dec" \
      0 0 0 > "$RUNS/$r.ini"
    run_pf "$r" "$name" tracking "$RUNS/$r.ini" "$IN_ABS/$name.clf" "$ref" "PF $n, $(beams_label "$dec")"
  done
  if ((!QUICK)); then
    # The reference at every scan of the prefix: keyframes carried by pm's tracking run.
    scanref=$RUNS/$name-prefix.scanref
    if [ -s "$RUNS/$name-track-pm.csv" ]; then
      scan_reference "$IN_ABS/$name-prefix.clf" "$ref" "$RUNS/$name-track-pm.csv" "$scanref"
    else
      : > "$scanref"  # the tracking run failed: global rows unjudged
    fi
    if ((PM_HAS_GLOBAL)); then
      run_pm "$name-global-pm" "$name" "global ($GLOBAL_SCANS scans)" "$map" \
        "$IN_ABS/$name-prefix.clf" configs/radish.ini "" "$ref" none \
        "pm-localize --global, no compass" "$scanref"
      run_pm "$name-global-pm-compass" "$name" "global ($GLOBAL_SCANS scans)" "$map" \
        "$IN_ABS/$name-prefix.clf" configs/radish.ini "" "$ref" "reference:$ref" \
        "pm-localize --global, compass from the reference (5 deg noise, test aid)" "$scanref"
    fi
    n=$(awk -v a="$free" -v d="$GLOBAL_PARTICLES_PER_M2" 'BEGIN {printf "%d", int(a * d / 1000 + 0.5) * 1000}')
    r=$name-global-pf$n
    pf_ini "$IN_ABS/$name.simplemap.gz" "$IN_ABS/$name-prefix.rawlog" "$RUNS_ABS/$r" "$n" global \
      "$GLOBAL_DECIMATION" "$gx0" "$gx1" "$gy0" "$gy1" > "$RUNS/$r.ini"
    run_pf "$r" "$name" "global ($GLOBAL_SCANS scans)" "$RUNS/$r.ini" "$IN_ABS/$name-prefix.clf" \
      "$ref" "PF $n (KLD), $(beams_label "$GLOBAL_DECIMATION")" "$scanref"
  fi
done
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$OUT/machine.txt"
mv "$ROWS.tmp" "$ROWS"

# --- table -----------------------------------------------------------------------------
# Markdown, tracking and global apart; "x pm" = the PF's median step time over that of the
# first pm row (global: the one without a compass) of the same log and mode.
awk -F'\t' -v dxy="$DECIDE_XY_M" -v dth="$DECIDE_THETA_DEG" '
  NR == 1 {next}
  {key = $1 "|" $2; if ($3 ~ /^pm-localize/ && $5 != "-" && !(key in pm)) pm[key] = $5
   r[++n] = $0; globals += $2 ~ /^global/}
  function accuracy(f) {
    if (f[11] == "-" && f[12] == "-") return f[10]
    return sprintf("%.4f / %.4f / %.4f", f[10], f[11], f[12])
  }
  END {
    print "| log | mode | localiser | steps | step median ms | step p99 ms | x pm | process wall s | CPU s | peak MB | position mean / median / max m | heading median deg | ref. poses | note |"
    print "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    for (i = 1; i <= n; i++) {
      split(r[i], f, "\t"); key = f[1] "|" f[2]
      if (f[2] ~ /^global/) continue
      ratio = (f[3] !~ /^pm-localize/ && (key in pm) && pm[key] > 0 && f[5] != "-") ? sprintf("%.1f", f[5] / pm[key]) : "-"
      head = (f[13] == "-") ? "-" : sprintf("%.3f", f[13])
      printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
        f[1], f[2], f[3], f[4], f[5], f[6], ratio, f[7], f[8], f[9], accuracy(f), head, f[14], f[20]
    }
    if (!globals) exit
    print ""
    printf "Global: decided (pm; right = within %s m / %s deg of the reference there) or settled (PF: within them for good) after this much log and this sum of step times, the error there; accuracy after that scan only.\n", dxy, dth
    print ""
    print "| log | mode | localiser | steps | decided / settled | after log s | after step time s | error there m / deg | position mean / median / max m after | heading median deg after | ref. poses after | step median ms | step p99 ms | x pm | process wall s | CPU s | peak MB | note |"
    print "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    for (i = 1; i <= n; i++) {
      split(r[i], f, "\t"); key = f[1] "|" f[2]
      if (f[2] !~ /^global/) continue
      ratio = (f[3] !~ /^pm-localize/ && (key in pm) && pm[key] > 0 && f[5] != "-") ? sprintf("%.1f", f[5] / pm[key]) : "-"
      head = (f[13] == "-") ? "-" : sprintf("%.3f", f[13])
      err = (f[17] == "-") ? "-" : sprintf("%.3f / %.2f", f[17], f[18])
      printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
        f[1], f[2], f[3], f[4], f[19], f[15], f[16], err, accuracy(f), head, f[14], f[5], f[6], ratio,
        f[7], f[8], f[9], f[20]
    }
  }' "$ROWS" > "$OUT/table.md"

# Whole process, tracking: pm's wall and CPU time against those of the cheapest PF (least
# wall time) whose accuracy equals pm's: position mean error at most 5 % above pm's (the
# PF's runs move by a few millimetres from run to run, pm's by none); the PF's max error
# is shown beside. Both whole processes: start, map (pm: the .pmmap; the PF: its grid from
# the simplemap), the log, every step, the outputs. When no PF tried is as accurate as pm,
# the most accurate one stands in (marked): pm is then both faster and more accurate.
awk -F'\t' '
  NR == 1 || $2 != "tracking" || $10 == "-" || $10 ~ /^final/ {next}
  $3 ~ /^pm-localize/ {pm_wall[$1] = $7; pm_cpu[$1] = $8; pm_mean[$1] = $10; pm_max[$1] = $12;
                       pm_step[$1] = $5; order[++n] = $1; next}
  {pf[$1, ++m[$1]] = $0}
  END {
    if (n == 0) exit
    print ""
    print "Whole process, tracking (cheapest PF whose position mean error is at most 5 % above pm'"'"'s, else the most accurate PF):"
    print ""
    print "| log | pm wall s | pm CPU s | pm mean / max m | PF | PF wall s | PF CPU s | PF mean / max m | wall x pm | CPU x pm | step x pm |"
    print "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    for (i = 1; i <= n; i++) {
      l = order[i]; best = ""; bw = 1e30; closest = ""; cm = 1e30
      for (k = 1; k <= m[l]; k++) {
        split(pf[l, k], f, "\t")
        if (f[10] == "-") continue
        if (f[10] <= 1.05 * pm_mean[l] && f[7] < bw) {bw = f[7]; best = pf[l, k]}
        if (f[10] + 0 < cm) {cm = f[10] + 0; closest = pf[l, k]}
      }
      if (best == "" && closest == "") {printf "| %s | %s | %s | %.4f / %.4f | no PF run | - | - | - | - | - | - |\n", l, pm_wall[l], pm_cpu[l], pm_mean[l], pm_max[l]; continue}
      # No PF as accurate as pm: the most accurate one tried (it is still the less accurate).
      label = ""
      if (best == "") {best = closest; label = " (the most accurate tried; none reaches pm)"}
      split(best, f, "\t")
      printf "| %s | %s | %s | %.4f / %.4f | %s%s | %s | %s | %.4f / %.4f | %.1f | %.1f | %.1f |\n",
        l, pm_wall[l], pm_cpu[l], pm_mean[l], pm_max[l], f[3], label, f[7], f[8], f[10], f[12],
        f[7] / pm_wall[l], f[8] / pm_cpu[l], f[5] / pm_step[l]
    }
  }' "$ROWS" >> "$OUT/table.md"

echo
cat "$OUT/machine.txt"
echo
cat "$OUT/table.md"
echo
echo "Outputs in $OUT/: table.md, rows.tsv, machine.txt, runs/ (per run: .out/.err/.time, TUM,"
echo "summaries, PF ini and output folder), inputs/ (converted logs and maps)."
((PM_HAS_GLOBAL)) || echo "pm-localize has no --global yet: the global rows are the PF's only."
