#!/usr/bin/env bash
# Builds the Debian packages with CPack from BUILD_DIR and checks, with dpkg-deb, what
# they hold and what they declare: the tools, configs and service in pm-localize; headers,
# libraries and the CMake package in pm-localize-dev; the Debian 12 runtime libraries of
# MRPT, OpenCV, OctoMap, Ceres and libusb among pm-localize's dependencies; with ROS
# (second argument `ros`: the build has the node), the node, its package.xml and launch file
# in pm-localize-ros, which declares what the node links and depends on pm-localize.
set -euo pipefail
build=$1
ros=${2:-no-ros}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

(cd "$build" && cpack -G DEB -B "$out" > "$out/cpack.log" 2>&1) ||
  { cat "$out/cpack.log" >&2; fail "cpack -G DEB failed"; }
runtime=$(ls "$out"/pm-localize_*.deb 2>/dev/null | awk 'NR == 1') || true
dev=$(ls "$out"/pm-localize-dev_*.deb 2>/dev/null | awk 'NR == 1') || true
[ -f "$runtime" ] || fail "no pm-localize_*.deb in the CPack output: $(ls "$out")"
[ -f "$dev" ] || fail "no pm-localize-dev_*.deb in the CPack output: $(ls "$out")"

contents=$(dpkg-deb -c "$runtime")
for f in ./usr/bin/pm-localize ./usr/bin/pm-map-build ./usr/bin/pm-robot ./usr/bin/pm-simulate \
         ./usr/bin/pm-lut \
         ./usr/share/pm-localize/configs/radish.ini ./usr/lib/systemd/system/pm-robot.service; do
  grep -q " $f\$" <<<"$contents" || fail "$(basename "$runtime") lacks $f"
done
grep -q '\.hpp$' <<<"$contents" && fail "$(basename "$runtime") carries headers"

devcontents=$(dpkg-deb -c "$dev")
for f in ./usr/include/pm/localize/localizer.hpp ./usr/include/pm/match/perfect_match.hpp \
         ./usr/lib/LIBDIR/cmake/pm_localize/pm_localizeConfig.cmake \
         ./usr/lib/LIBDIR/libpm_localize.a; do
  # GNUInstallDirs puts libraries in lib/ or lib/<multiarch>/ depending on the prefix.
  re=$(sed 's|/LIBDIR/|/([a-z0-9_-]+/)?|; s|\.|\\.|g' <<<"$f")
  grep -Eq " $re\$" <<<"$devcontents" || fail "$(basename "$dev") lacks $f"
done
grep -q '/src/' <<<"$devcontents" && fail "$(basename "$dev") carries private headers (src/)"

# The oracle: every shared library a packaged executable needs (its ELF NEEDED entries)
# belongs to a Debian package that its .deb declares.
# checkDeclared DEB DIR: the executables of DIR inside DEB.
checkDeclared() {
  local deb=$1 dir=$2 depends declared unpacked exe so path pkg provides
  depends=$(dpkg-deb -f "$deb" Depends)
  declared=$(tr ',' '\n' <<<"$depends" | sed 's/(.*//; s/ //g')  # package names only
  unpacked="$out/unpacked-$(basename "$deb")"
  dpkg-deb -x "$deb" "$unpacked"
  for exe in "$unpacked/$dir"/*; do
    for so in $(objdump -p "$exe" | awk '/NEEDED/ {print $2}'); do
      # awk reads to the end (no early exit): a closed pipe would fail under pipefail.
      path=$(ldconfig -p | awk -v so="$so" '$1 == so && !found {print $NF; found = 1}')
      [ -n "$path" ] || fail "$(basename "$exe") needs $so, which ldconfig does not know"
      pkg=$(dpkg -S "$(readlink -f "$path")" 2>/dev/null | awk -F: 'NR == 1 {print $1}') || true
      [ -n "$pkg" ] || pkg=$(dpkg -S "$path" 2>/dev/null | awk -F: 'NR == 1 {print $1}') || true
      [ -n "$pkg" ] || fail "no Debian package owns $path ($so, needed by $(basename "$exe"))"
      # dpkg-shlibdeps may declare a virtual package the owner provides (libboost-regex1.74.0
      # provides libboost-regex1.74.0-icu72): either name counts.
      provides=$(dpkg-query -W -f='${Provides}' "$pkg" 2>/dev/null | tr ',' '\n' | sed 's/(.*//; s/ //g')
      grep -qxF -f <(printf '%s\n' "$pkg" $provides) <<<"$declared" ||
        fail "$(basename "$exe") needs $so from $pkg, which $(basename "$deb") does not declare: $depends"
    done
  done
}
depends=$(dpkg-deb -f "$runtime" Depends)
echo "pm-localize Depends: $depends"
checkDeclared "$runtime" usr/bin
# ... and the ones the issue names are among them (pm-map-build reads OctoMaps, pm-robot
# talks to USB devices and MRPT's laser drivers).
for lib in libmrpt-maps libmrpt-hwdrivers libopencv-core liboctomap libusb-1.0-0; do
  grep -q "$lib" <<<"$depends" || fail "pm-localize does not depend on $lib: $depends"
done
devdepends=$(dpkg-deb -f "$dev" Depends)
echo "pm-localize-dev Depends: $devdepends"
grep -q "pm-localize (= " <<<"$devdepends" || fail "pm-localize-dev does not depend on pm-localize"
grep -q "libmrpt-dev" <<<"$devdepends" || fail "pm-localize-dev does not depend on libmrpt-dev"
rosdeb=$(ls "$out"/pm-localize-ros_*.deb 2>/dev/null | awk 'NR == 1') || true
if [ "$ros" = ros ]; then
  [ -f "$rosdeb" ] || fail "no pm-localize-ros_*.deb in the CPack output: $(ls "$out")"
  roscontents=$(dpkg-deb -c "$rosdeb")
  for f in ./usr/lib/pm_localize/pm_localize_node ./usr/share/pm_localize/package.xml \
           ./usr/share/pm_localize/launch/pm_localize.launch; do
    grep -q " $f\$" <<<"$roscontents" || fail "$(basename "$rosdeb") lacks $f"
  done
  grep -q 'pm_localize_node$' <<<"$contents" && fail "$(basename "$runtime") carries the ROS node"
  grep -q '/\.catkin$' <<<"$roscontents" && fail "$(basename "$rosdeb") carries a .catkin marker in /usr"
  rosdepends=$(dpkg-deb -f "$rosdeb" Depends)
  echo "pm-localize-ros Depends: $rosdepends"
  checkDeclared "$rosdeb" usr/lib/pm_localize
  for p in "pm-localize (= " python3-roslaunch libroscpp; do
    grep -qF "$p" <<<"$rosdepends" || fail "pm-localize-ros does not depend on $p: $rosdepends"
  done
elif [ -n "$rosdeb" ]; then
  fail "$(basename "$rosdeb") was built without the ROS node"
fi
echo "PASS: $(basename "$runtime"), $(basename "$dev")${rosdeb:+, $(basename "$rosdeb")}"
