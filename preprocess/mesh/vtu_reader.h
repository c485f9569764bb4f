#pragma once
// VTK XML UnstructuredGrid (.vtu) files: one <Piece>; arrays ascii, inline base64 or appended
// (raw or base64), optionally vtkZLibDataCompressor-compressed, UInt32 or UInt64 headers,
// either byte order; integer arrays of any width for the cells. Parsing the XML with pugixml,
// the appended binary section is cut off first so that pugixml only ever sees text.
#include <filesystem>
#include <memory>

#include "preprocess/mesh/mesh_file.h"

namespace cylacc {

std::unique_ptr<MeshFile> open_vtu(const std::filesystem::path& path, const ReadOptions& options);

}  // namespace cylacc
