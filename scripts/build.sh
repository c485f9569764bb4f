#!/usr/bin/env bash
# Installs what is missing (scripts/setup.sh) and builds cylacc in build/ (Release, warnings
# as errors). Used by scripts/test.sh and scripts/pump-demo.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCYLACC_WERROR=ON >/dev/null
cmake --build build -j "$(nproc)"
