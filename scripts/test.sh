#!/usr/bin/env bash
# The whole test suite from a fresh checkout: installs what is missing, builds (scripts/build.sh)
# and runs every ctest case.   scripts/test.sh [extra ctest arguments]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" "$@"
