#!/usr/bin/env bash
# The Intel bags for the ROS tests (make_intel_bag.py, Debian's rosbag API), made once:
# intel.bag (the whole log) and intel-600.bag (its first 600 scans, 118 s).
#   make_intel_bag.sh PYTHON RADISH_DIR OUT_DIR
# Does nothing when OUT_DIR holds the bag of this very script (its checksum is the stamp).
set -euo pipefail
python=$1 radish=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)
stamp=$(cat "$here/make_intel_bag.py" "$0" | sha256sum | cut -d' ' -f1)
if [ -f "$out/intel.bag" ] && [ -f "$out/intel-600.bag" ] && [ "$(cat "$out/stamp" 2>/dev/null)" = "$stamp" ]; then
  echo "Intel ROS 1 bag up to date in $out"
  exit 0
fi
mkdir -p "$out"
rm -f "$out/stamp"
"$python" "$here/make_intel_bag.py" "$radish/intel.clf.bz2" "$out/intel.bag"
"$python" "$here/make_intel_bag.py" "$radish/intel.clf.bz2" "$out/intel-600.bag" 600
echo "$stamp" > "$out/stamp"
