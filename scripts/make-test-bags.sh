#!/usr/bin/env bash
# The test bags, written by the Python `rosbags` package (PyPI) in a venv of its own:
#   make-test-bags.sh VENV_DIR OUT_DIR RADISH_DIR
# ctest runs it as the fixture of the rosbag tests. Does nothing when OUT_DIR already
# holds the bags of this very script (its checksum is the stamp).
set -euo pipefail
venv=$1 out=$2 radish=$3
here=$(cd "$(dirname "$0")" && pwd)
stamp=$(cat "$here/make-test-bags.py" "$0" | sha256sum | cut -d' ' -f1)
if [ -f "$out/done" ] && [ "$(cat "$out/stamp" 2>/dev/null)" = "$stamp" ]; then
  echo "test bags up to date in $out"
  exit 0
fi
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import rosbags" 2>/dev/null; then
  rm -rf "$venv"
  python3 -m venv "$venv"
  # pinned: the bags are the tests' input, so their writer does not change under them
  "$venv/bin/pip" install --quiet --disable-pip-version-check "rosbags==0.11.9"
fi
"$venv/bin/python" "$here/make-test-bags.py" "$out" "$radish"
echo "$stamp" > "$out/stamp"
