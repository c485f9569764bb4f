#!/usr/bin/env bash
# Regenerates openfoam_mixer.vtu, a real-world rotating-machinery mesh with a converged flow
# field: OpenFOAM's SRFSimpleFoam "mixer" tutorial (a 90° sector of a stirred mixer, rotating
# at 1000 rpm about z; 33,600 hexahedra from blockMesh), solved for 200 iterations, written by
# OpenFOAM's own foamToVTK (XML .vtu, inline base64 with UInt64 headers, as OpenFOAM writes it),
# and openfoam_mixer.vtu.json, what VTK's reader sees in it (make_openfoam_mixer_sidecar.py).
#
# Needs Debian 12's openfoam and openfoam-examples packages (OpenFOAM v1912); the tests need
# only the files this writes, which are committed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r /usr/share/doc/openfoam-examples/examples/incompressible/SRFSimpleFoam/mixer "$work/"
cd "$work/mixer"
find . -name '*.gz' -exec gunzip {} +
sed -i 's/^endTime .*/endTime         200;/; s/^writeInterval .*/writeInterval   100;/' system/controlDict
set +u  # OpenFOAM's environment script reads unset variables
source /usr/share/openfoam/etc/bashrc
set -u
blockMesh > blockMesh.log
SRFSimpleFoam > solve.log
foamToVTK -time 200 -no-boundary -fields '(p Urel)' > foamToVTK.log
cp VTK/mixer_200/internal.vtu "$here/openfoam_mixer.vtu"
"$here/../../../.venv/bin/python" "$here/make_openfoam_mixer_sidecar.py" "$here/openfoam_mixer.vtu"
echo "wrote $here/openfoam_mixer.vtu and its sidecar"
