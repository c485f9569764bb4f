#pragma once
// cylacc-bake's command line: its option table, the BakeConfig it describes and the run that
// reads the input and bakes it, one definition for the tool (preprocess/tools/cylacc_bake.cpp)
// and for the Python module's bake() and from_pyvista(), which pass their keyword arguments
// through the same table so that both accept the same options with the same checks and messages.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "format/common/command_line.h"
#include "preprocess/cli/bake_config.h"
#include "preprocess/cli/mesh_input.h"
#include "preprocess/mesh/hex_mesh.h"

namespace cylacc {

const ToolSpec& bake_tool_spec();

// The scene file first, then every option given on the command line over it.
BakeConfig make_bake_config(const ParsedArgs& args);

// The files the arguments name for writing (the archive, the exported boundary and mesh): what an
// interrupted bake cleans up after.
std::vector<std::filesystem::path> bake_targets(const ParsedArgs& args);

// cylacc-bake with `args`: reads INPUT, then as below. Returns the exit status.
int run_bake(const ParsedArgs& args, std::ostream& out);

// The same for a mesh already read (INPUT is then not read, and may be absent): exports, prints
// the dry run's statistics or bakes, printing the report (text, or JSON with --json) to `out`.
// `input_text` names the mesh in the archive's metadata; `input_path`, a file input, adds its
// size and time there.
int run_bake(const HexMesh& mesh, const std::string& input_text, const std::optional<std::filesystem::path>& input_path,
             const BakeConfig& config, const ParsedArgs& args, std::ostream& out);

}  // namespace cylacc
