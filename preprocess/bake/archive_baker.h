#pragma once
// The bake: a hexahedral mesh and a BakeConfig in, a .cylacc archive holding only what the
// config asks for out. Steps, each timed:
//   1. drop the vertices no cell uses (and their field values), remapping the connectivity;
//   2. positions in the axis frame, float32 (make_cell_mesh);
//   3. stored cell bounds (compute_stored_bounds);
//   4. the requested structures, and no others;
//   4b. the cell_neighbours section, unless the config leaves it out;
//   5. the requested (field, frame) pairs, one field_values section each, GPU-bindable;
//   6. the boundary surface, when asked (stored cold, or exported for other tools);
//   7. the sections, written atomically: a temporary beside the target renamed into place, so a
//      failed bake leaves an existing archive untouched.
// Which sections are written is documented in schemas/ARCHIVE.md ("Which sections a bake
// writes"): cell_aabbs only with a Cartesian structure, cell_cyl_boxes only with a cylindrical
// one.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/archive/archive_layout.h"
#include "format/archive/content_layout.h"
#include "preprocess/cli/bake_config.h"
#include "preprocess/structures/space_choice.h"
#include "preprocess/mesh/hex_mesh.h"
#include "preprocess/periodic/periodicity_check.h"
#include "preprocess/bounds/storage_rounding.h"
#include "preprocess/structures/structure_stats.h"

namespace cylacc {

struct BakeOptions {
    std::string input_text;            // the INPUT as given, for the bake metadata
    std::optional<std::filesystem::path> input_path;  // a file input: its size and time go in the metadata
    unsigned threads = 0;              // bounds and structure builders; 0 = all hardware threads
    bool progress = true;              // a progress line per step, on a terminal only
    std::optional<std::filesystem::path> export_boundary;  // also write the boundary as .ply / .obj
    bool strict = false;  // refuse (InputError, nothing written) cells that float32 storage changes
};

struct BakedSection {
    std::size_t index = 0;
    std::uint32_t kind = 0;
    std::string name;                  // "positions", "field_values pressure frame 3", ...
    archive::Codec codec = archive::Codec::kNone;
    std::uint64_t stored_size = 0;
    std::uint64_t uncompressed_size = 0;
};

struct BakeReport {
    std::filesystem::path output;
    std::string mesh_name;
    std::size_t cells = 0, vertices = 0;
    std::size_t dropped_vertices = 0;  // used by no cell
    std::size_t skipped_cells = 0;     // non-hexahedral input cells dropped by --skip-non-hex
    // θ = 0 of the stored frame: turned by seam_turn radians from the input frame's into the
    // middle of an empty arc seam_gap radians wide (both 0 when the cells cover the circle).
    double seam_turn = 0, seam_gap = 0;
    StorageRounding storage_rounding;  // cells float32 storage collapses or folds, or float arithmetic cannot resolve
    bool two_float = false;            // positions stored two-float (position_residuals), cells located in double
    std::size_t double_cells = 0;      // of those, the cells located in double (all, or double_cells' set)
    // An N-fold periodic sector: the check the bake folded by, and who declared it ("--periodic",
    // "the input"); unset when the archive holds the whole mesh.
    std::optional<PeriodicityCheck> periodic;
    std::string periodic_source;
    std::uint64_t linked_faces = 0;  // cell faces with a neighbour in cell_neighbours (each side counted)
    std::optional<SpaceChoice> space_choice;  // --structures auto: the figures and the space chosen
    std::vector<BakedSection> sections;
    std::vector<FieldNameEntry> fields;        // the fields stored, both tables
    std::vector<SkippedArray> skipped_arrays;  // input arrays the reader did not read as fields, and why
    std::vector<StructureStats> stats;  // one per structure built, in kAllStructures order
    std::uint64_t file_size = 0;
    // Wall seconds of each step: "mesh", "bounds", "cart-grid", ..., "fields", "boundary", "write".
    std::vector<std::pair<std::string, double>> seconds;
    double total_seconds = 0;

    // Stored bytes of the sections of one structure (its header, nodes and references).
    std::uint64_t structure_bytes(StructureKind kind) const;
    nlohmann::json to_json() const;
    nlohmann::json space_choice_json() const;
    nlohmann::json fields_json() const;          // [{"name", "association", "components", "frames"}]
    nlohmann::json skipped_arrays_json() const;  // [{"array", "reason"}]
    bool stores_neighbours() const;  // the archive has a cell_neighbours section  // null unless the space was chosen
    // The sections one per line with sizes, the size per structure and the total.
    std::string to_text() const;
};

// Bakes `mesh` into `output`. Throws InputError for unknown field names or frames (listing the
// ones the mesh has), for an unusable mesh, or for an I/O error; `output` is then unchanged.
BakeReport bake_archive(const HexMesh& mesh, const BakeConfig& config, const BakeOptions& options,
                        const std::filesystem::path& output);

// The (field index, frames) pairs `config` selects from `mesh`; throws InputError listing what
// the mesh has when a name or frame is not there.
struct FieldSelection {
    std::size_t field = 0;             // index into mesh.fields
    std::vector<std::size_t> frames;
};
std::vector<FieldSelection> select_fields(const HexMesh& mesh, const BakeConfig& config);

}  // namespace cylacc
