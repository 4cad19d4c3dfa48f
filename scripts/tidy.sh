#!/usr/bin/env bash
# clang-tidy (.clang-tidy at the root) over the project's own sources: libs, apps, fuzz.
#   scripts/tidy.sh [FILE...]    default: every .cpp under libs/ apps/ fuzz/
# Uses build/compile_commands.json (scripts/setup.sh makes it). Exit 1 when any
# warning is printed, so it can gate a merge. Takes about 15 minutes on 2 cores
# (docs/testing.md); runs at the lowest priority, 2 files at a time.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang-tidy >/dev/null; then
  SUDO=""
  if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends clang-tidy
fi
BUILD_DIR=${PM_BUILD_DIR:-build}
if [ ! -f "$BUILD_DIR/compile_commands.json" ]; then scripts/setup.sh; fi
files=("$@")
if ((${#files[@]} == 0)); then
  mapfile -t files < <(git ls-files 'libs/*.cpp' 'apps/*.cpp' 'fuzz/*.cpp' | grep -v '/tests/')
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
start=$(date +%s)
printf '%s\n' "${files[@]}" |
  xargs -P "${PM_JOBS:-2}" -n 1 nice -n "${PM_NICE:-10}" clang-tidy -p "$BUILD_DIR" --quiet 2>/dev/null >"$log" || true
n=$(grep -cE "(warning|error): " "$log" || true)
if [ "$n" != 0 ]; then cat "$log"; fi
echo "tidy: ${#files[@]} files, $n findings, $(( $(date +%s) - start )) s"
[ "$n" = 0 ]
