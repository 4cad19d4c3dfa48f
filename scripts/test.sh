#!/usr/bin/env bash
# The project's test command: set up (packages + build), then the whole ctest suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cd "${PM_BUILD_DIR:-build}"
ctest --output-on-failure --parallel "${PM_JOBS:-2}" "$@"
