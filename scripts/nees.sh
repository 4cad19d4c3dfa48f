#!/usr/bin/env bash
# Covariance consistency (NEES) of the shipped pm-localize configs against a truth:
# configs/radish.ini on Intel and FR079 (the SLAM-corrected keyframes, tracked from
# 0,0,0), configs/robvigil.ini on a RobVigil simulation (the tilting laser, 60 s among
# 20 people, seed 1), configs/lidar3d.ini on the same building with the simulated VLP-16
# (30 s among 25 people at 1 m/s, seed 1) and configs/msl.ini on an MSL simulation (30 s,
# seed 5), each tracked from the simulator's first true pose. Prints, per run, the position error and
# the NEES of [accuracy] in pm-localize's summary: joint (x, y, heading; 3 when the
# covariance means what it says), position (2) and heading (1), mean and median.
# docs/accuracy.md quotes it.
#   nice -n 10 scripts/nees.sh [radish|robvigil|lidar3d|msl ...]    (default: all four)
# PM_NEES_RADISH, PM_NEES_ROBVIGIL, PM_NEES_LIDAR3D, PM_NEES_MSL replace the config of a
# run (to try a calibration); PM_BUILD_DIR the build (build), PM_NEES_DIR the outputs (build/nees).
set -euo pipefail
cd "$(dirname "$0")/.."

B=${PM_BUILD_DIR:-build}/apps
OUT=${PM_NEES_DIR:-${PM_BUILD_DIR:-build}/nees}
DATA=${PM_SHARED_DATASETS:-../shared/datasets}
mkdir -p "$OUT"

# key = value of the [accuracy] section of a summary
acc() { awk -F' = ' -v k="$2" '/^\[/ {s = $0} s == "[accuracy]" && $1 == k {print $2}' "$1"; }

report() {
  local what=$1 summary=$2
  printf '%-22s position mean %.4f m  heading mean %.3f deg  NEES mean/median: joint %.2f / %.2f, position %.2f / %.2f, heading %.2f / %.2f\n' \
    "$what" "$(acc "$summary" position_mean_m)" "$(acc "$summary" heading_mean_deg)" \
    "$(acc "$summary" nees_mean)" "$(acc "$summary" nees_median)" \
    "$(acc "$summary" nees_position_mean)" "$(acc "$summary" nees_position_median)" \
    "$(acc "$summary" nees_heading_mean)" "$(acc "$summary" nees_heading_median)"
}

radish() {
  local cfg=${PM_NEES_RADISH:-configs/radish.ini}
  for log in intel fr079; do
    local corrected=$DATA/radish/intel-corrected.log.gz
    [ "$log" = fr079 ] && corrected=$DATA/radish/freiburg-079-corrected.log.gz
    [ -f "$OUT/$log.pmmap" ] || "$B/pm-map-build/pm-map-build" "$corrected" --out "$OUT/$log.pmmap" --quiet
    "$B/pm-localize/pm-localize" --map "$OUT/$log.pmmap" --log "$DATA/radish/$log.clf.bz2" \
      --config "$cfg" --init 0,0,0 --out "$OUT/$log.tum" --summary "$OUT/$log.ini" \
      --reference "$corrected" --quiet
    report "$(basename "$cfg") $log" "$OUT/$log.ini"
  done
}

robvigil() {
  local cfg=${PM_NEES_ROBVIGIL:-configs/robvigil.ini} bt=$DATA/octomap/geb079.bt
  [ -f "$OUT/geb079.pmmap" ] || "$B/pm-map-build/pm-map-build" "$bt" --out "$OUT/geb079.pmmap" --quiet
  [ -f "$OUT/robvigil/truth.tum" ] ||
    "$B/pm-simulate/pm-simulate" robvigil --map "$bt" --out "$OUT/robvigil" --seconds 60 --people 20 --seed 1 >/dev/null
  "$B/pm-localize/pm-localize" --map "$OUT/geb079.pmmap" --log "$OUT/robvigil/log.rawlog" \
    --config "$cfg" --init "$OUT/robvigil/truth.tum" --out "$OUT/robvigil.tum" \
    --summary "$OUT/robvigil.ini" --reference "$OUT/robvigil/truth.tum" --quiet
  report "$(basename "$cfg") sim" "$OUT/robvigil.ini"
}

lidar3d() {
  local cfg=${PM_NEES_LIDAR3D:-configs/lidar3d.ini} bt=$DATA/octomap/geb079.bt
  [ -f "$OUT/geb079.pmmap" ] || "$B/pm-map-build/pm-map-build" "$bt" --out "$OUT/geb079.pmmap" --quiet
  [ -f "$OUT/lidar3d/truth.tum" ] ||
    "$B/pm-simulate/pm-simulate" robvigil --sensor lidar3d --no-planar --map "$bt" --out "$OUT/lidar3d" \
      --seconds 30 --people 25 --speed 1 --seed 1 >/dev/null
  "$B/pm-localize/pm-localize" --map "$OUT/geb079.pmmap" --log "$OUT/lidar3d/log.rawlog" \
    --config "$cfg" --init "$OUT/lidar3d/truth.tum" --out "$OUT/lidar3d.tum" \
    --summary "$OUT/lidar3d.ini" --reference "$OUT/lidar3d/truth.tum" --quiet
  report "$(basename "$cfg") sim" "$OUT/lidar3d.ini"
}

msl() {
  local cfg=${PM_NEES_MSL:-configs/msl.ini} field=configs/msl-field-18x12.ini
  [ -f "$OUT/field.pmmap" ] || "$B/pm-map-build/pm-map-build" "$field" --out "$OUT/field.pmmap" --quiet
  [ -f "$OUT/msl/truth.tum" ] ||
    "$B/pm-simulate/pm-simulate" msl --field "$field" --out "$OUT/msl" --seconds 30 --seed 5 --rate 10 >/dev/null
  "$B/pm-localize/pm-localize" --map "$OUT/field.pmmap" --log "$OUT/msl/log.rawlog" \
    --config "$cfg" --init "$OUT/msl/truth.tum" --out "$OUT/msl.tum" \
    --summary "$OUT/msl.ini" --reference "$OUT/msl/truth.tum" --quiet
  report "$(basename "$cfg") sim" "$OUT/msl.ini"
}

runs=("$@")
[ ${#runs[@]} -eq 0 ] && runs=(radish robvigil lidar3d msl)
for r in "${runs[@]}"; do
  case $r in
    radish | robvigil | lidar3d | msl) "$r" ;;
    *) echo "nees.sh: unknown run '$r' (radish, robvigil, lidar3d or msl)" >&2; exit 2 ;;
  esac
done
