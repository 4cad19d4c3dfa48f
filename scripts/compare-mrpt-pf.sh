#!/usr/bin/env bash
# pm-localize against MRPT's particle filter (pf-localization, Debian's mrpt-apps) on the
# same machine, in the same run, on the same logs and maps, scored by the same scorer
# (pm::localize_tool::compare: pm-localize --reference for pm, bench/compare/pm_score for
# the PF). Logs: MRPT's localization_demo, Radish Intel and FR079. docs/performance.md
# explains the choices and holds the last table.
#
#   scripts/compare-mrpt-pf.sh            full run (~10 min on 2 cores), outputs in build/compare/
#   scripts/compare-mrpt-pf.sh --quick    Intel and the demo, tracking with 500 particles only
#   scripts/compare-mrpt-pf.sh --out DIR  outputs elsewhere
#
# Idempotent: converted inputs and maps are made once and reused; every run is redone and
# its outputs overwritten. Needs ../shared/datasets beside the checkout (PM_SHARED_DATASETS
# overrides) and MRPT's datasets (mrpt-common).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)

QUICK=0
BUILD_DIR=${PM_BUILD_DIR:-build}
OUT=""
while (($#)); do
  case "$1" in
    --quick) QUICK=1 ;;
    --out) OUT=${2:?--out needs a folder}; shift ;;
    -h|--help) sed -n 2,15p "$0"; exit 0 ;;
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
PM_REPEATS=3
LOGS=(demo intel fr079)
if ((QUICK)); then
  TRACK_PF=("500 5")
  LOGS=(demo intel)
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
printf 'log\tmode\tlocaliser\tsteps\tstep_median_ms\tstep_p99_ms\twall_s\tcpu_s\tpeak_MB\tpos_mean_m\tpos_median_m\tpos_max_m\theading_median_deg\tmatched\tnote\n' > "$ROWS.tmp"
row() { local IFS=$'\t'; echo "$*" >> "$ROWS.tmp"; }

# pm-localize; $1 run name, $2 log name, $3 mode, $4 map, $5 log file, $6 config, $7 init
# ("" for --global), $8 reference ("" for none).
run_pm() {
  local name=$1 logname=$2 mode=$3 map=$4 logf=$5 cfg=$6 init=$7 ref=$8
  local args=(--map "$map" --log "$logf" --config "$cfg" --out "$RUNS/$name.tum"
              --steps "$RUNS/$name.csv" --summary "$RUNS/$name.ini" --quiet)
  if [ -n "$init" ]; then args+=(--init "$init"); else args+=(--global); fi
  [ -z "$ref" ] || args+=(--reference "$ref")
  log "$name: pm-localize ${args[*]} (x$PM_REPEATS)"
  # pm's runs last seconds, so a burst of other load skews one: run it PM_REPEATS times and
  # keep the run with the median step time (the PF runs last minutes and average it out).
  local i
  for ((i = 1; i <= PM_REPEATS; i++)); do
    args[7]=$RUNS/$name.r$i.tum; args[9]=$RUNS/$name.r$i.csv; args[11]=$RUNS/$name.r$i.ini
    timed "$name.r$i" "$PM_LOCALIZE" "${args[@]}" || { row "$logname" "$mode" pm - - - - - - - - - - - "failed"; return; }
  done
  local pick
  pick=$(for ((i = 1; i <= PM_REPEATS; i++)); do
           echo "$(ini_value "$RUNS/$name.r$i.ini" timing step_median_us) $i"
         done | sort -g | awk '{r[NR] = $2} END {print r[int((NR + 1) / 2)]}')
  local ext
  for ext in tum csv ini time out err; do cp "$RUNS/$name.r$pick.$ext" "$RUNS/$name.$ext"; done
  local s=$RUNS/$name.ini med p99 acc note=""
  med=$(awk -v v="$(ini_value "$s" timing step_median_us)" 'BEGIN {printf "%.3f", v / 1000}')
  p99=$(awk -v v="$(ini_value "$s" timing step_p99_us)" 'BEGIN {printf "%.3f", v / 1000}')
  if [ -n "$ref" ]; then
    acc="$(ini_value "$s" accuracy position_mean_m) $(ini_value "$s" accuracy position_median_m) $(ini_value "$s" accuracy position_max_m) $(ini_value "$s" accuracy heading_median_deg) $(ini_value "$s" accuracy matched)"
  else
    local fx fy ft
    read -r fx fy ft <<< "$(ini_value "$s" run final_x_m) $(ini_value "$s" run final_y_m) $(ini_value "$s" run final_theta_deg)"
    acc=$(awk -v x="$fx" -v y="$fy" -v t="$ft" -v ref="$DEMO_FINAL" 'BEGIN {split(ref, r, " ");
      d = t - r[3]; while (d > 180) d -= 360; while (d < -180) d += 360; if (d < 0) d = -d;
      printf "final:%.4f - - %.3f final-pose", sqrt((x - r[1])^2 + (y - r[2])^2), d}')
    note="final pose vs MRPT's test pose"
  fi
  row "$logname" "$mode" "pm-localize" "$(ini_value "$s" run steps)" "$med" "$p99" $(time_fields "$name") $acc "$note"
}

# pf-localization; $1 run name, $2 log name, $3 mode, $4 ini, $5 raw CARMEN log for
# pm_score ("" for the demo), $6 reference, $7 label.
run_pf() {
  local name=$1 logname=$2 mode=$3 ini=$4 raw=$5 ref=$6 label=$7
  log "$name: pf-localization $ini"
  timed "$name" pf-localization "$ini" || { row "$logname" "$mode" "$label" - - - - - - - - - - - "failed"; return; }
  pf_tum "$RUNS/$name.out" > "$RUNS/$name.tum"
  local dir med p99 steps acc note=""
  dir=$(ls -d "$RUNS_ABS/$name"_000_* | head -1)
  read -r med p99 <<< "$(step_quantiles "$dir/exec_times.txt" 0.001)"
  steps=$(wc -l < "$RUNS/$name.tum")
  if [ -n "$raw" ]; then
    "$PM_SCORE" --estimate "$RUNS/$name.tum" --log "$raw" --reference "$ref" \
      --summary "$RUNS/$name.score.ini" > "$RUNS/$name.score.txt"
    local s=$RUNS/$name.score.ini
    acc="$(ini_value "$s" accuracy position_mean_m) $(ini_value "$s" accuracy position_median_m) $(ini_value "$s" accuracy position_max_m) $(ini_value "$s" accuracy heading_median_deg) $(ini_value "$s" accuracy matched)"
    if [[ $mode == global* ]]; then
      if [ "$(ini_value "$s" convergence converged)" = true ]; then
        local from
        from=$(ini_value "$s" convergence from_reference_pose)
        if [ "$from" = 0 ]; then note="within 1 m from the first reference pose on"
        else note="within 1 m from reference pose $from on ($(ini_value "$s" convergence after_s) s), mean after $(ini_value "$s" convergence position_mean_after_m) m"; fi
      else
        note="not converged at the end"
      fi
    fi
  else
    acc=$(tail -1 "$RUNS/$name.tum" | awk -v ref="$DEMO_FINAL" '{split(ref, r, " ");
      t = 2 * atan2($7, $8) * 180 / 3.14159265358979; d = t - r[3];
      while (d > 180) d -= 360; while (d < -180) d += 360; if (d < 0) d = -d;
      printf "final:%.4f - - %.3f final-pose", sqrt(($2 - r[1])^2 + ($3 - r[2])^2), d}')
    note="final pose vs MRPT's test pose"
  fi
  row "$logname" "$mode" "$label" "$steps" "$med" "$p99" $(time_fields "$name") $acc "$note"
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
      if ((PM_HAS_GLOBAL)); then
        run_pm demo-global-pm demo global "$map" "$MRPT_DATA/localization_demo.rawlog" \
          configs/mrpt-demo.ini "" ""
      fi
      n=$(awk -v a="$free" -v d="$GLOBAL_PARTICLES_PER_M2" 'BEGIN {printf "%d", int(a * d / 1000 + 0.5) * 1000}')
      r=demo-global-pf$n
      pf_ini "$MRPT_DATA/localization_demo.simplemap.gz" "$MRPT_DATA/localization_demo.rawlog" \
        "$RUNS_ABS/$r" "$n" global "$GLOBAL_DECIMATION" "$gx0" "$gx1" "$gy0" "$gy1" > "$RUNS/$r.ini"
      run_pf "$r" demo global "$RUNS/$r.ini" "" "" "PF $n (KLD), $(beams_label "$GLOBAL_DECIMATION")"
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
    if ((PM_HAS_GLOBAL)); then
      run_pm "$name-global-pm" "$name" "global ($GLOBAL_SCANS scans)" "$map" \
        "$IN_ABS/$name-prefix.clf" configs/radish.ini "" "$ref"
    fi
    n=$(awk -v a="$free" -v d="$GLOBAL_PARTICLES_PER_M2" 'BEGIN {printf "%d", int(a * d / 1000 + 0.5) * 1000}')
    r=$name-global-pf$n
    pf_ini "$IN_ABS/$name.simplemap.gz" "$IN_ABS/$name-prefix.rawlog" "$RUNS_ABS/$r" "$n" global \
      "$GLOBAL_DECIMATION" "$gx0" "$gx1" "$gy0" "$gy1" > "$RUNS/$r.ini"
    run_pf "$r" "$name" "global ($GLOBAL_SCANS scans)" "$RUNS/$r.ini" "$IN_ABS/$name-prefix.clf" \
      "$ref" "PF $n (KLD), $(beams_label "$GLOBAL_DECIMATION")"
  fi
done
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$OUT/machine.txt"
mv "$ROWS.tmp" "$ROWS"

# --- table -----------------------------------------------------------------------------
# Markdown; "x pm" = the PF's median step time over pm's on the same log and mode.
awk -F'\t' '
  NR == 1 {next}
  {key = $1 "|" $2; if ($3 == "pm-localize" && $5 != "-") pm[key] = $5; r[NR] = $0; order[++n] = NR}
  END {
    print "| log | mode | localiser | steps | step median ms | step p99 ms | x pm | process wall s | CPU s | peak MB | position mean / median / max m | heading median deg | ref. poses | note |"
    print "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    for (i = 1; i <= n; i++) {
      split(r[order[i]], f, "\t"); key = f[1] "|" f[2]
      ratio = (f[3] != "pm-localize" && (key in pm) && pm[key] > 0 && f[5] != "-") ? sprintf("%.1f", f[5] / pm[key]) : "-"
      if (f[11] == "-" && f[12] == "-") acc = f[10]
      else acc = sprintf("%.4f / %.4f / %.4f", f[10], f[11], f[12])
      head = (f[13] == "-") ? "-" : sprintf("%.3f", f[13])
      printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
        f[1], f[2], f[3], f[4], f[5], f[6], ratio, f[7], f[8], f[9], acc, head, f[14], f[15]
    }
  }' "$ROWS" > "$OUT/table.md"

echo
cat "$OUT/machine.txt"
echo
cat "$OUT/table.md"
echo
echo "Outputs in $OUT/: table.md, rows.tsv, machine.txt, runs/ (per run: .out/.err/.time, TUM,"
echo "summaries, PF ini and output folder), inputs/ (converted logs and maps)."
((PM_HAS_GLOBAL)) || echo "pm-localize has no --global yet: the global rows are the PF's only."
