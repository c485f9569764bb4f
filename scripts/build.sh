#!/usr/bin/env bash
# Installs what is missing (scripts/setup.sh) and builds cylacc in build/ (Release, warnings
# as errors). Used by scripts/test.sh and scripts/pump-demo.sh. The Python package is built with
# it (build/python/cylacc), and a .pth file puts it on .venv's path, so that
# `.venv/bin/python -c "import cylacc"` works without a second build (`pip install .` is the way
# to install it elsewhere).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCYLACC_WERROR=ON >/dev/null
cmake --build build -j "$(nproc)"
if [[ -d build/python/cylacc && -x .venv/bin/python ]]; then
  site=$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
  echo "$here/build/python" > "$site/cylacc-build-tree.pth"
fi
