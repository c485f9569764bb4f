#!/usr/bin/env bash
# Regenerates the third-party benchmark meshes of bench/meshes/ (README.md there says what each
# is): OpenFOAM v1912 tutorials meshed with blockMesh and snappyHexMesh and written by
# foamToVTK, and two gmsh meshes written by meshio; the committed ones into this folder, the
# large ones only into WORK_DIR.
#
#   bench/meshes/make_meshes.sh          # as root on Debian 12: installs what it needs first
#
# Environment (defaults in brackets):
#   WORK_DIR   the OpenFOAM cases, and the large meshes, which are not committed [/tmp/cylacc-meshes]
#   LARGE      0 leaves the large meshes out [1]
#   PYTHON     the project's virtualenv Python [.venv/bin/python]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
WORK_DIR=${WORK_DIR:-/tmp/cylacc-meshes}
LARGE=${LARGE:-1}
PYTHON=${PYTHON:-$root/.venv/bin/python}
TUTORIALS=/usr/share/doc/openfoam-examples/examples/incompressible

# ---- What the meshers need: Debian's OpenFOAM (and m4, which two tutorials' blockMeshDicts
# are written in), and the gmsh wheel in the project's virtualenv.
if ! command -v blockMesh > /dev/null || ! command -v m4 > /dev/null || [[ ! -d $TUTORIALS ]]; then
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y openfoam openfoam-examples m4
fi
"$PYTHON" -c 'import gmsh' 2> /dev/null || "$PYTHON" -m pip install gmsh
set +u  # OpenFOAM's environment script reads unset variables
source /usr/share/openfoam/etc/bashrc 2> /dev/null
set -u
mkdir -p "$WORK_DIR"

# case_copy TUTORIAL NAME: a fresh, uncompressed copy of the tutorial in WORK_DIR/NAME.
case_copy() {
  rm -rf "${WORK_DIR:?}/$2"
  cp -r "$TUTORIALS/$1" "$WORK_DIR/$2"
  find "$WORK_DIR/$2" -name '*.gz' -exec gunzip {} +
}
# to_vtu NAME OUT: the case's internal mesh through foamToVTK (no fields: the tutorials' initial
# fields are uniform), rewritten as zlib-compressed VTU (compress_vtu.py).
to_vtu() {
  (cd "$WORK_DIR/$1" && foamToVTK -no-boundary -fields '(none)' > log.foamToVTK)
  "$PYTHON" -W ignore::DeprecationWarning "$here/compress_vtu.py" "$WORK_DIR/$1/VTK/${1}_0/internal.vtu" "$2"
}

# rotor2D NAME OUT Na Nr Ni NR Nz: SRFPimpleFoam's rotor2D (a four-bladed rotor in a full
# annulus about z), extruded from its one-cell slab to 0.06 m in Nz layers, with Na azimuthal
# cells per block and Nr, Ni, NR radial cells in its three rings.
rotor2d() {
  local name=$1 out=$2
  case_copy SRFPimpleFoam/rotor2D "$name"
  (cd "$WORK_DIR/$name" &&
    sed -i "s/^define(z, 0.1)/define(z, 0.6)/; s/^define(Na, 12)/define(Na, $3)/; s/^define(Nr, 6)/define(Nr, $4)/;
            s/^define(Ni, 8)/define(Ni, $5)/; s/^define(NR, 8)/define(NR, $6)/; s/^define(Nz, 1)/define(Nz, $7)/" \
      system/blockMeshDict.m4 &&
    m4 system/blockMeshDict.m4 > system/blockMeshDict && blockMesh > log.blockMesh)
  to_vtu "$name" "$out"
}

# pitzDaily: simpleFoam's backward-facing step (blockMesh, axis-aligned along x), its one-cell
# slab made 25.4 mm deep (the step's height) in 12 layers.
pitzdaily() {
  case_copy simpleFoam/pitzDaily pitzDaily
  (cd "$WORK_DIR/pitzDaily" &&
    sed -i 's/ -0\.5)$/ -12.7)/; s/ 0\.5)$/ 12.7)/; /^ *hex (/{n; s/ 1)$/ 12)/}' system/blockMeshDict &&
    blockMesh > log.blockMesh)
  to_vtu pitzDaily "$1"
}

# windAroundBuildings NAME OUT LEVEL: simpleFoam's windAroundBuildings, snappyHexMesh on a
# Cartesian background (hexahedra with hanging nodes, plus the prisms and polyhedra snapping
# makes), the buildings' surfaces refined to LEVEL (the tutorial's: 3).
wind_buildings() {
  local name=$1 out=$2
  case_copy simpleFoam/windAroundBuildings "$name"
  (cd "$WORK_DIR/$name" &&
    sed -i "s/level (3 3);/level ($3 $3);/" system/snappyHexMeshDict &&
    surfaceFeatureExtract > log.surfaceFeatureExtract && blockMesh > log.blockMesh &&
    snappyHexMesh -overwrite > log.snappyHexMesh)
  to_vtu "$name" "$out"
}

rotor2d rotor2D "$here/openfoam_rotor2d.vtu" 16 6 8 8 24
pitzdaily "$here/openfoam_pitzdaily3d.vtu"
wind_buildings windAroundBuildings "$here/openfoam_wind_buildings.vtu" 2
"$PYTHON" "$here/make_gmsh_meshes.py" "$here"

if [[ "$LARGE" != 0 ]]; then
  rotor2d rotor2D_large "$WORK_DIR/openfoam_rotor2d_large.vtu" 40 12 16 16 48
  wind_buildings windAroundBuildings_tutorial "$WORK_DIR/openfoam_wind_buildings_tutorial.vtu" 3
  "$PYTHON" "$here/make_gmsh_meshes.py" "$WORK_DIR" --scale 2 --suffix _large
fi
echo "wrote the meshes of $here"
[[ "$LARGE" == 0 ]] || echo "and the large ones in $WORK_DIR"
