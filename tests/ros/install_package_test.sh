#!/usr/bin/env bash
# The ROS package as a user installs it: `cmake --install` puts package.xml and the launch
# file under PREFIX/share/pm_localize, catkin_pkg validates package.xml, and roslaunch
# resolves the launch file through ROS_PACKAGE_PATH to one node with AMCL's parameters.
#   install_package_test.sh BUILD_DIR PYTHON
set -euo pipefail
build=$1 python=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cmake --install "$build" --prefix "$prefix" --component ros >/dev/null
for f in share/pm_localize/package.xml share/pm_localize/launch/pm_localize.launch \
         lib/pm_localize/pm_localize_node .catkin; do
  [ -f "$prefix/$f" ] || fail "cmake --install did not put $f"
done
"$python" -c "import catkin_pkg.package as p; p.parse_package('$prefix/share/pm_localize/package.xml').validate()" ||
  fail "package.xml does not validate"
export ROS_PACKAGE_PATH=$prefix/share ROS_HOME=$prefix/ros-home CMAKE_PREFIX_PATH=$prefix
# The executable as roslaunch resolves <node pkg="pm_localize" type="pm_localize_node">.
found=$("$python" -c "import roslib.packages as p; print(p.find_node('pm_localize', 'pm_localize_node'))")
[ "$found" = "['$prefix/lib/pm_localize/pm_localize_node']" ] ||
  fail "roslaunch would not find the installed node: $found"
nodes=$(roslaunch --nodes pm_localize pm_localize.launch map_file:=site.pmmap)
[ "$nodes" = "/pm_localize" ] || fail "the launch file starts '$nodes', expected /pm_localize"
params=$(roslaunch --dump-params pm_localize pm_localize.launch map_file:=site.pmmap \
                   node_name:=amcl)
for want in "/amcl/map_file: site.pmmap" "/amcl/global_frame_id: map" \
            "/amcl/odom_frame_id: odom" "/amcl/base_frame_id: base_link" \
            "/amcl/config: $prefix/share/pm_localize/../pm-localize/configs/radish.ini"; do
  grep -qxF "$want" <<<"$params" || fail "the launch file does not set '$want': $params"
done
echo "ROS package installed and resolved in $prefix"
