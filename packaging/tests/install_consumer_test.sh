#!/usr/bin/env bash
# Installs BUILD_DIR into a temporary prefix, checks the layout, then configures and
# builds examples/consumer against that prefix only (not the build tree) and runs it on
# MRPT's localization_demo: its trajectory must equal, line for line, what the installed
# pm-localize writes for the same map, log and start pose.
set -euo pipefail
build=$1 src=$2 mrpt_data=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" > "$work/install.log" ||
  { cat "$work/install.log" >&2; fail "cmake --install failed"; }

for f in bin/pm-localize bin/pm-map-build bin/pm-robot bin/pm-simulate bin/pm-lut \
         share/pm-localize/configs/radish.ini share/pm-localize/configs/robvigil.ini \
         include/pm/localize/localizer.hpp include/pm/match/perfect_match.hpp \
         lib/systemd/system/pm-robot.service; do
  [ -e "$prefix/$f" ] || fail "the install lacks $f"
done
config=$(find "$prefix" -name pm_localizeConfig.cmake | head -1)
[ -n "$config" ] || fail "the install has no pm_localizeConfig.cmake"
grep -q "ExecStart=$prefix/bin/pm-robot " "$prefix/lib/systemd/system/pm-robot.service" ||
  fail "the unit does not run the installed pm-robot: $(grep ExecStart "$prefix/lib/systemd/system/pm-robot.service")"

# Public headers only: each installed header's project includes are installed too, and
# no file of a library's src/ was installed.
while IFS= read -r inc; do
  [ -f "$prefix/include/$inc" ] || fail "an installed header includes $inc, which is not installed"
done < <(grep -rhoE '#include "pm/[^"]+"' "$prefix/include" | sed 's/#include "//; s/"$//' | sort -u)
[ -z "$(find "$prefix/include" -path '*/src/*')" ] || fail "private headers installed"

for tool in pm-localize pm-map-build pm-robot pm-simulate pm-lut; do
  "$prefix/bin/$tool" --version > "$work/version.txt" || fail "$tool --version exited non-zero"
  grep -q "^$tool [0-9]" "$work/version.txt" || fail "$tool --version: $(cat "$work/version.txt")"
  grep -q "MRPT .*OpenCV .*OctoMap .*Ceres " "$work/version.txt" ||
    fail "$tool --version lacks the dependency versions: $(cat "$work/version.txt")"
done


cmake -S "$src/examples/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$prefix" > "$work/consumer.log" 2>&1 ||
  { cat "$work/consumer.log" >&2; fail "configuring the consumer against the prefix failed"; }
grep -q "pm_localize" "$work/consumer/CMakeCache.txt" || fail "the consumer did not find pm_localize"
grep -q "pm_localize_DIR:PATH=$prefix/" "$work/consumer/CMakeCache.txt" ||
  fail "the consumer found pm_localize outside the prefix: $(grep pm_localize_DIR "$work/consumer/CMakeCache.txt")"
cmake --build "$work/consumer" > "$work/consumer-build.log" 2>&1 ||
  { cat "$work/consumer-build.log" >&2; fail "building the consumer failed"; }

"$prefix/bin/pm-map-build" "$mrpt_data/localization_demo.simplemap.gz" --out "$work/map.pmmap" \
  > /dev/null
"$prefix/bin/pm-localize" --map "$work/map.pmmap" --log "$mrpt_data/localization_demo.rawlog" \
  --init 3.4867,-10.2261,-28.70 --out "$work/tool.tum" --quiet > /dev/null
"$work/consumer/pm-consumer" "$work/map.pmmap" "$mrpt_data/localization_demo.rawlog" \
  3.4867 -10.2261 -28.70 > "$work/consumer.tum"
grep -v '^#' "$work/tool.tum" > "$work/tool-poses.tum"
# An installed tool finds a bare config name in the installed share/ and says which file.
"$prefix/bin/pm-localize" --map "$work/map.pmmap" --log "$mrpt_data/localization_demo.rawlog" \
  --config mrpt-demo --init 3.4867,-10.2261,-28.70 --out "$work/cfg.tum" --quiet \
  > /dev/null 2> "$work/cfg.err" || { cat "$work/cfg.err" >&2; fail "pm-localize --config mrpt-demo"; }
grep -q "config: $prefix/share/pm-localize/configs/mrpt-demo.ini" "$work/cfg.err" ||
  fail "pm-localize did not use the installed mrpt-demo.ini: $(cat "$work/cfg.err")"
[ -s "$work/consumer.tum" ] || fail "the consumer localised no scan"
diff "$work/tool-poses.tum" "$work/consumer.tum" > "$work/diff.txt" ||
  { head "$work/diff.txt" >&2; fail "the consumer's trajectory differs from pm-localize's"; }
echo "PASS: $(wc -l < "$work/consumer.tum") poses equal to pm-localize's"
