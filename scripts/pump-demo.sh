#!/usr/bin/env bash
# The main job on the built-in synthetic centrifugal pump, from a fresh checkout: installs and
# builds (scripts/build.sh), then for each part (diffuser, inlet, rotor):
#   1. bake    synthetic:PART:SCALE -> out/pump/PART.cylacc   (all four structures, 2 frames)
#   2. validate the archive from the bytes up, with the exact CGAL check and the Embree oracles
#   3. render  it on the Vulkan device (lavapipe without a GPU) with each structure -> EXR + PNG,
#              and the picture of the part: shaded, isosurface-like bands, with the colour legend
#              -> out/pump/PART.png, shown in the report
#   4. sweep   the sampling distance with every structure: error against time (cylacc-render --sweep)
# then, for cell data as finite-volume solvers write it, OpenFOAM's foamToVTK output of its cavity
# (tests/mesh/data/openfoam_cavity_cells.vtu, 1728 cells, cell arrays p and U): bake, validate,
# render U:x averaged to the vertices and piecewise constant, and sweep the two against each other;
# then a CGNS file (two structured blocks, cell-centred Pressure and Velocity): bake, validate,
# render the velocity's radial part piecewise constant;
# then the rotor and the diffuser as one blade passage each (synthetic:rotor-passage, 1/7 of the
# wheel; synthetic:diffuser-passage, 1/12), folded by their declared periodicity: bake, validate
# against the whole wheel's oracles, render the whole wheel from the one passage;
# and writes out/pump/REPORT.md: sizes, validation, and per structure the paper's counters and
# frame times, with the cylindrical/Cartesian ratios, the error against time of each part, and the
# cell-data pictures.
#   scripts/pump-demo.sh [SCALE [SIZE]]   SCALE: fraction of the paper's cell counts (default 0.05;
#                                         1 = the full 6.4 million hexahedra); SIZE: image side (256)
# With CYLACC_BIN=DIR it runs the tools installed in DIR (the Debian package's: /usr/bin) and
# builds nothing; the report then needs only python3.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
scale=${1:-0.05}
size=${2:-256}
if [[ -n "${CYLACC_BIN:-}" ]]; then
  bake=$CYLACC_BIN/cylacc-bake validate=$CYLACC_BIN/cylacc-validate render=$CYLACC_BIN/cylacc-render
  python=python3
else
  bash scripts/build.sh >/dev/null
  bake=build/preprocess/cylacc-bake validate=build/preprocess/cylacc-validate render=build/runtime/cylacc-render
  python=.venv/bin/python
fi
"$bake" --version
out=out/pump
mkdir -p "$out"
oracle_points=20000

for part in diffuser inlet rotor; do
  echo "== $part (scale $scale)"
  "$bake" "synthetic:$part:$scale" --frames 0,40 -o "$out/$part.cylacc"
  "$validate" "$out/$part.cylacc" --exact --oracle "$oracle_points" --json \
    > "$out/$part.validate.json" || { cat "$out/$part.validate.json"; exit 1; }
  echo "   valid: $out/$part.validate.json"
  for structure in cart-grid cyl-grid cart-bvh cyl-bvh; do
    "$render" "$out/$part.cylacc" --structure "$structure" --size "${size}x${size}" \
      -o "$out/$part.$structure.exr" --png "$out/$part.$structure.png" --json "$out/$part.$structure.json"
  done
  echo "   rendered $out/$part.{cart-grid,cyl-grid,cart-bvh,cyl-bvh}.png"
  "$render" "$out/$part.cylacc" --size "${size}x${size}" --frame 40 --shading --opacity bands \
    -o "$out/$part.exr" --png "$out/$part.png"
  echo "   picture: $out/$part.png"
  # Error against run time: the view over four sampling distances with every structure, against
  # the double-precision CPU reference at a quarter of the finest step.
  sweep_size=$(( size / 2 ))
  "$render" "$out/$part.cylacc" --sweep --size "${sweep_size}x${sweep_size}" \
    --out-dir "$out/sweep-$part" > "$out/sweep-$part.txt"
  echo "   error against time: $out/sweep-$part/sweep.{csv,json,svg}"
done

# Cell data: a solver's own per-cell values, rendered both ways (a second or two at this size).
echo "== cell data: OpenFOAM cavity (foamToVTK, cell arrays p and U)"
"$bake" tests/mesh/data/openfoam_cavity_cells.vtu -o "$out/cavity.cylacc" | grep -E "fields|skipped"
"$validate" "$out/cavity.cylacc" --exact --oracle "$oracle_points" --json \
  > "$out/cavity.validate.json" || { cat "$out/cavity.validate.json"; exit 1; }
for interpolation in trilinear constant; do
  "$render" "$out/cavity.cylacc" --field U:x --interpolation "$interpolation" --range=-0.25,0.75 --size "${size}x${size}" \
    -o "$out/cavity.$interpolation.exr" --png "$out/cavity.$interpolation.png"
done
echo "   rendered $out/cavity.{trilinear,constant}.png"
"$render" "$out/cavity.cylacc" --sweep --field U:x --interpolations trilinear,constant --structures cart-grid \
  --size "$(( size / 8 ))x$(( size / 8 ))" --out-dir "$out/sweep-cavity" > "$out/sweep-cavity.txt"
grep "references   constant" "$out/sweep-cavity.txt"

# CGNS: two structured blocks of a blade-row sector with a cell-centred solution, a declared
# rotational periodicity, and two time steps (tests/mesh/data/cgns_structured_transient.cgns).
echo "== CGNS: a two-block structured sector, cell-centred Pressure and Velocity"
"$bake" tests/mesh/data/cgns_structured_transient.cgns -o "$out/cgns-sector.cylacc" | grep -E "fields|periodic"
"$validate" "$out/cgns-sector.cylacc" --exact --oracle "$oracle_points" --json \
  > "$out/cgns-sector.validate.json" || { cat "$out/cgns-sector.validate.json"; exit 1; }
"$render" "$out/cgns-sector.cylacc" --field Velocity:radial --interpolation constant --frame 1 \
  --size "${size}x${size}" -o "$out/cgns-sector.exr" --png "$out/cgns-sector.png"
echo "   rendered $out/cgns-sector.png"

# Rotational periodicity: one passage stands for the whole wheel (the tools fold every sample).
for part in rotor diffuser; do
  echo "== $part as one passage, folded"
  "$bake" "synthetic:$part-passage:$scale" --frames 0 -o "$out/$part-passage.cylacc" | grep -E "periodic"
  "$validate" "$out/$part-passage.cylacc" --exact --oracle "$oracle_points" --json \
    > "$out/$part-passage.validate.json" || { cat "$out/$part-passage.validate.json"; exit 1; }
  "$render" "$out/$part-passage.cylacc" --size "${size}x${size}" --shading --opacity bands \
    -o "$out/$part-passage.exr" --png "$out/$part-passage.png"
  echo "   the whole wheel from one passage: $out/$part-passage.png"
done

"$python" scripts/pump_report.py "$out" "$scale" "$size" > "$out/REPORT.md"
cat "$out/REPORT.md"
