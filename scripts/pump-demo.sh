#!/usr/bin/env bash
# The main job on the built-in synthetic centrifugal pump, from a fresh checkout: installs and
# builds (scripts/build.sh), then for each part (diffuser, inlet, rotor) generates the mesh,
# reports its statistics and exports it for ParaView. Results go to out/pump/.
#   scripts/pump-demo.sh [SCALE]     SCALE = fraction of the paper's cell counts (default 0.05;
#                                    1 is the full 6.4 million hexahedra)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
scale=${1:-0.05}
bash scripts/build.sh >/dev/null
out=out/pump
mkdir -p "$out"
for part in diffuser inlet rotor; do
  echo "== $part (scale $scale)"
  build/preprocess/cylacc-bake "synthetic:$part:$scale" --dry-run --export-mesh "$out/$part.vtu" | tee "$out/$part.stats.txt"
done
echo "wrote $out/{diffuser,inlet,rotor}.vtu and .stats.txt"
