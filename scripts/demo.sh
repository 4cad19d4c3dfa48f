#!/usr/bin/env bash
# The main job on a bundled real dataset: MRPT's localization_demo (Debian's mrpt-common
# installs it). Sets up what is missing (packages, build), builds the distance-field map
# from the demo's simplemap, localises the demo's rawlog and prints where everything is.
#   scripts/demo.sh            outputs in build/demo/
#   PM_DEMO_DIR=out scripts/demo.sh
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh
BUILD_DIR=${PM_BUILD_DIR:-build}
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
