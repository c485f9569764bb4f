#pragma once
// ParaView collections (.pvd): a time series of .vtu or .vtk files, one <DataSet> per time
// step, file names relative to the .pvd. Frames are ordered by their timestep (stably, as
// ParaView does); every frame must have the geometry of the first and the same point fields.
// Fields become multi-frame fields; with ReadOptions::lazy_frames each frame's values are read
// from its file on request, so memory holds one frame file's arrays, not the whole series.
#include <filesystem>

#include "preprocess/mesh/hex_mesh.h"
#include "preprocess/mesh/mesh_reader.h"

namespace cylacc {

// Does not run check_mesh (read_mesh does).
HexMesh read_pvd(const std::filesystem::path& path, const ReadOptions& options);

}  // namespace cylacc
