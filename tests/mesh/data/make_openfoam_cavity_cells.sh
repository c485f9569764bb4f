#!/usr/bin/env bash
# Regenerates openfoam_cavity_cells.vtu, solver output as finite-volume codes write it: OpenFOAM's
# icoFoam "cavity" tutorial made three-dimensional (a 0.1 m cube of 12×12×12 hexahedra, the lid
# moving at 1 m/s, the front and back walls no-slip instead of the tutorial's 2-D "empty"),
# solved to t = 0.5 s and written by OpenFOAM's own foamToVTK with cell data only (p and U; no
# point data), XML .vtu, inline base64 with UInt64 headers; and
# openfoam_cavity_cells.vtu.json, what VTK's reader and vtkCellDataToPointData find in it
# (make_openfoam_cavity_cells_sidecar.py).
#
# Needs Debian 12's openfoam and openfoam-examples packages (OpenFOAM v1912); the tests need
# only the files this writes, which are committed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r /usr/share/doc/openfoam-examples/examples/incompressible/icoFoam/cavity/cavity "$work/"
cd "$work/cavity"
find . -name '*.gz' -exec gunzip {} +
sed -i 's/ 0\.1)$/ 1)/; s/(20 20 1)/(12 12 12)/; s/type empty;/type wall;/' system/blockMeshDict
sed -i 's/type            empty;/type            noSlip;/' 0/U
sed -i 's/type            empty;/type            zeroGradient;/' 0/p
set +u  # OpenFOAM's environment script reads unset variables
source /usr/share/openfoam/etc/bashrc 2> /dev/null
set -u
blockMesh > blockMesh.log
icoFoam > icoFoam.log
foamToVTK -latestTime -no-boundary -no-point-data -fields '(p U)' > foamToVTK.log
cp VTK/cavity_*/internal.vtu "$here/openfoam_cavity_cells.vtu"
"$here/../../../.venv/bin/python" "$here/make_openfoam_cavity_cells_sidecar.py" "$here/openfoam_cavity_cells.vtu"
echo "wrote $here/openfoam_cavity_cells.vtu and its sidecar"
