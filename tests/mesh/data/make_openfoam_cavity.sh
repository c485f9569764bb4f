#!/usr/bin/env bash
# Regenerates openfoam_cavity.vtu, a Cartesian-aligned mesh a third-party tool made: OpenFOAM's
# icoFoam "cavity" tutorial (blockMesh), its one-cell slab made a 0.1 m cube of 12×12×12
# hexahedra, written by OpenFOAM's own foamToVTK (XML .vtu, inline base64 with UInt64 headers)
# without fields. cylacc-bake --structures auto must choose the Cartesian space on it.
#
# Needs Debian 12's openfoam and openfoam-examples packages (OpenFOAM v1912); the tests need
# only the file this writes, which is committed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r /usr/share/doc/openfoam-examples/examples/incompressible/icoFoam/cavity/cavity "$work/"
cd "$work/cavity"
find . -name '*.gz' -exec gunzip {} +
sed -i 's/ 0\.1)$/ 1)/; s/(20 20 1)/(12 12 12)/' system/blockMeshDict
set +u  # OpenFOAM's environment script reads unset variables
source /usr/share/openfoam/etc/bashrc 2> /dev/null
set -u
blockMesh > blockMesh.log
foamToVTK -no-boundary -fields '(none)' > foamToVTK.log
cp VTK/cavity_0/internal.vtu "$here/openfoam_cavity.vtu"
echo "wrote $here/openfoam_cavity.vtu"
