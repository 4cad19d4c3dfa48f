#!/usr/bin/env bash
# The main job on a bundled real dataset: MRPT's localization_demo (Debian's mrpt-common
# installs it). Sets up what is missing (packages, build), builds the distance-field map
# from the demo's simplemap, localises the demo's rawlog and prints where everything is.
#   scripts/demo.sh            outputs in build/demo/
#   PM_DEMO_DIR=out scripts/demo.sh
#   scripts/demo.sh robvigil   the tilting laser in geb079.bt among 20 simulated people
#                              (docs/robvigil.md), outputs in build/demo-robvigil/
#   scripts/demo.sh msl        the RoboCup MSL scenario (docs/msl.md), outputs in build/demo-msl/
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
BUILD_DIR=${PM_BUILD_DIR:-build}

if [ "${1:-}" = "robvigil" ]; then
  shift
  OUT=${PM_DEMO_DIR:-$BUILD_DIR/demo-robvigil}
  BT=${PM_SHARED_DATASETS:-../shared/datasets}/octomap/geb079.bt
  if [ ! -f "$BT" ]; then
    echo "demo robvigil: $BT is missing (the shared datasets, or set PM_SHARED_DATASETS)" >&2
    exit 1
  fi
  mkdir -p "$OUT"
  echo "== pm-map-build: the OctoMap's band above 1.8 m -> 3D field (+ its slice at 1.8 m)"
  "$BUILD_DIR/apps/pm-map-build/pm-map-build" "$BT" --out "$OUT/geb079.pmmap" \
    --preview "$OUT/field.png" --preview-z 1.8,2.4
  echo
  echo "== pm-simulate robvigil: 60 s through the building with 20 people"
  "$BUILD_DIR/apps/pm-simulate/pm-simulate" robvigil --map "$BT" --out "$OUT/run" \
    --seconds 60 --people 20 --seed 1
  echo
  echo "== pm-localize: Position Tracking with the tilting laser, from the true first pose"
  INIT=$(awk '!/^#/ {printf "%s,%s,%.4f", $2, $3, 2 * atan2($7, $8) * 180 / 3.14159265358979; exit}' \
    "$OUT/run/truth.tum")
  "$BUILD_DIR/apps/pm-localize/pm-localize" --map "$OUT/geb079.pmmap" \
    --log "$OUT/run/log.rawlog" --config configs/robvigil.ini --init "$INIT" \
    --out "$OUT/trajectory.tum" --reference "$OUT/run/truth.tum" \
    --summary "$OUT/summary.ini" --report "$OUT/report" "$@"
  echo
  echo "Outputs in $OUT/: geb079.pmmap, field.png and field_z2.40.png (field slices),"
  echo "run/log.rawlog and run/truth.tum (the simulated run), trajectory.tum, summary.ini,"
  echo "report/ (the trajectory over the slice at 1.8 m, errors against the truth)."
  echo "Try --global --compass log instead of --init (global localisation on the 3D map)."
  exit 0
fi

if [ "${1:-}" = msl ]; then
  shift
  OUT=${PM_DEMO_DIR:-$BUILD_DIR/demo-msl}
  B=$BUILD_DIR/apps
  mkdir -p "$OUT"
  echo "== pm-map-build: the 18 x 12 m field's lines -> distance field"
  "$B/pm-map-build/pm-map-build" configs/msl-field-18x12.ini --out "$OUT/field.pmmap" --preview "$OUT/field.png"
  echo
  echo "== pm-simulate msl: 8 s of a robot at up to 3 m/s, camera at 10 Hz, odometry, compass, truth"
  "$B/pm-simulate/pm-simulate" msl --field configs/msl-field-18x12.ini --out "$OUT/run" --seconds 8 --seed 5 --rate 10
  echo
  echo "== pm-lut: the colour table from the simulator's labelled sample, checked on one frame"
  "$B/pm-lut/pm-lut" build --config configs/msl.ini --out "$OUT/colours.lut" \
    --sample "$OUT/run/sample_image.png:$OUT/run/sample_labels.png" --fill-from-boxes
  "$B/pm-lut/pm-lut" info "$OUT/colours.lut"
  "$B/pm-lut/pm-lut" apply --lut "$OUT/colours.lut" --image "$OUT/run/log_Images/img_000040.png" \
    --out "$OUT/classes.png" --config configs/msl.ini --scan-png "$OUT/transitions.png" --points "$OUT/points.csv"
  echo
  echo "== pm-localize --global: image -> LUT -> transitions -> points -> Localizer, with the log's compass"
  "$B/pm-localize/pm-localize" --map "$OUT/field.pmmap" --log "$OUT/run/log.rawlog" --config configs/msl.ini \
    --lut "$OUT/colours.lut" --global --out "$OUT/trajectory.tum" --steps "$OUT/steps.csv" \
    --summary "$OUT/summary.ini" --reference "$OUT/run/truth.tum" --report "$OUT/report" "$@"
  echo
  echo "Outputs in $OUT/: classes.png (the class image of frame 40), transitions.png (its scan lines,"
  echo "transitions and points), report/ (the trajectory over the field, errors against the truth),"
  echo "trajectory.tum, steps.csv, summary.ini, run/ (the simulated log)"
  exit 0
fi

OUT=${PM_DEMO_DIR:-$BUILD_DIR/demo}
DATA=/usr/share/mrpt/datasets
mkdir -p "$OUT"

for f in "$DATA/localization_demo.simplemap.gz" "$DATA/localization_demo.rawlog"; do
  if [ ! -f "$f" ]; then
    echo "demo: $f is missing; it comes with the Debian package mrpt-common" >&2
    exit 1
  fi
done

echo "== pm-map-build: the demo's keyframes -> distance field"
"$BUILD_DIR/apps/pm-map-build/pm-map-build" "$DATA/localization_demo.simplemap.gz" \
  --out "$OUT/map.pmmap" --preview "$OUT/map.png"

echo
echo "== pm-localize: Position Tracking over the demo's rawlog"
# The demo does not say where the robot starts (MRPT's own demo spreads particles over
# 20 x 10 m). This start pose is where an exhaustive search puts the first scan
# (docs/accuracy.md): with --global the demo's 8 s end with two candidates in its long
# corridor and no decision (try it: replace --init ... by --global).
"$BUILD_DIR/apps/pm-localize/pm-localize" --map "$OUT/map.pmmap" \
  --log "$DATA/localization_demo.rawlog" --config configs/mrpt-demo.ini \
  --init 3.4867,-10.2261,-28.70 \
  --out "$OUT/trajectory.tum" --steps "$OUT/steps.csv" --summary "$OUT/summary.ini" \
  --report "$OUT/report" \
  "$@"

echo
echo "MRPT's own test expects the robot to end near (15.89, -10.0, 4.8 deg)."
echo "Outputs in $OUT/: map.pmmap, map.png (the map), trajectory.tum, steps.csv, summary.ini,"
echo "report/trajectory.png (the trajectory over the map)"
