#pragma once
// What a .cylacc archive holds, typed: the mesh, the per-cell bounds, the fields and the
// acceleration structures as views into the mapped file. cylacc-validate and cylacc-render read
// archives through this class; it links nothing but format/.
//
// SceneArchive::open refuses hostile content before it hands out a single view, so that the
// renderer's traversals never read out of range. Its checks (pass "content", codes K0xx in
// schemas/ARCHIVE.md) are bounded linear scans over the sections:
//   - the metadata's counts equal the mesh sections', connectivity indices are below the vertex
//     count, positions are finite and every vertex is used by some cell;
//   - per-cell bounds: one AABB per cell, one or two cylindrical boxes per cell in ascending cell
//     order, each containing its cell's corners (converted to (r, θ, h) as the shader does);
//   - position_residuals: one per position, each within half the float32 spacing at it, and
//     never beside periodic_turns; double_cells only beside them, one bit per cell and no more;
//   - periodic_turns: 2 to 4096 copies, each turn the float make_periodic_turns gives, every
//     vertex within the fold's reach;
//   - fields: each field_values section is listed in field_names and holds one value per vertex;
//     each field_tuples section is listed in field_tuple_names and holds its field's components
//     for every vertex or cell, all finite;
//   - grids: header counts equal the section counts, the top resolution's product is the top
//     cell count, every top cell's leaves lie inside the leaf array, every leaf's [start, end)
//     inside the references, every reference below the cell count;
//   - BVHs: header counts equal the section counts, an internal node's implicit left child
//     (index + 1) and right child lie after it and inside the node array (so no path can
//     cycle), a leaf's references lie inside the reference array and name existing cells.
// What needs more than a scan of one section (reachability of every cell, boxes of parents
// containing their children's, bounds recomputed from the mesh) is cylacc-validate's
// (preprocess/validate).
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/archive/archive_reader.h"
#include "format/archive/archive_report.h"
#include "format/archive/archive_validate.h"
#include "format/archive/boundary_layout.h"
#include "format/geometry/bvh_layout.h"
#include "format/geometry/cell_bounds.h"
#include "format/geometry/cell_mesh.h"
#include "format/geometry/cell_neighbours.h"
#include "format/archive/content_findings.h"
#include "format/archive/content_layout.h"
#include "format/archive/field_names_section.h"
#include "format/geometry/grid_layout.h"
#include "format/geometry/periodic_fold.h"
#include "format/archive/structure_kind.h"

namespace cylacc {

struct SceneArchiveOptions {
    ArchiveLimits limits;
    // Runs the sections pass (checksums, padding, zstd frames) over every section at open:
    // O(file size), about as fast as the content scans that read the same pages anyway.
    bool verify_checksums = true;
    // The content checks above. Only a caller that has just run them (cylacc-validate) turns
    // them off; the geometry part alone (finite positions, unused vertices, bounds containing
    // corners: the costliest) may be skipped with check_geometry.
    bool check_content = true;
    bool check_geometry = true;
};

class SceneArchive {
public:
    // Maps `path`, runs the container pass (Archive::open), then the sections pass and the
    // content checks as `options` says. Throws InputError(path, "K010 section 2 (hexes): ...")
    // naming the first problem.
    static SceneArchive open(const std::filesystem::path& path, const SceneArchiveOptions& options = {});
    // The same over bytes the caller keeps alive.
    static SceneArchive from_bytes(std::span<const std::byte> bytes, std::string subject,
                                   const SceneArchiveOptions& options = {});

    const Archive& archive() const { return archive_; }
    const std::string& subject() const { return archive_.subject(); }

    CellMeshView mesh() const { return mesh_; }
    std::size_t cell_count() const { return mesh_.hexes.size(); }
    std::size_t vertex_count() const { return mesh_.positions.size(); }

    // Empty when the archive does not store them (see "Which sections a bake writes" in
    // schemas/ARCHIVE.md).
    std::span<const AabbF> cell_aabbs() const { return aabbs_; }
    std::span<const CellCylBoxRecord> cell_cyl_boxes() const { return cyl_boxes_; }
    // The cell_neighbours section as 6 u32 per cell (format/geometry/cell_neighbours.h); empty when
    // the archive does not store it. Every entry is kNoCell or another cell's index (K062).
    std::span<const std::uint32_t> cell_neighbours() const { return neighbours_; }
    // The periodic_turns section of an N-fold periodic sector (format/geometry/periodic_fold.h), one
    // turn per copy; empty when the archive holds the whole mesh. Exactly make_periodic_turns(N, R) (K064).
    std::span<const PeriodicTurn> periodic_turns() const { return periodic_turns_; }
    // N, or 1 for an archive that is not periodic.
    std::uint32_t periodic_copies() const {
        return periodic_turns_.empty() ? 1u : static_cast<std::uint32_t>(periodic_turns_.size());
    }

    std::vector<StructureKind> structures() const;  // the ones stored, in kAllStructures order
    std::optional<GridView> grid(StructureKind kind) const;  // nullopt for a BVH kind or an absent grid
    std::optional<BvhView> bvh(StructureKind kind) const;    // nullopt for a grid kind or an absent BVH
    // The section indices a structure occupies (empty if absent), for messages and sizes.
    std::vector<std::size_t> structure_section_indices(StructureKind kind) const;

    // Both tables' fields: field_names' (point scalars), then field_tuple_names'.
    const std::vector<FieldNameEntry>& fields() const { return fields_; }
    // The field named `name`; throws InputError naming the fields the archive holds otherwise.
    const FieldNameEntry& field(std::string_view name) const;
    // One frame's values as stored: per vertex or per cell (FieldNameEntry::per_cell), the
    // components of one value adjacent. Throws InputError naming the fields (or that field's
    // frames) the archive holds when `field` or `frame` is not among them. A cold (zstd) frame is
    // decoded on first use and kept; not thread-safe for cold frames.
    std::span<const float> field_values(std::string_view field, std::uint32_t frame) const;
    std::optional<std::size_t> field_section(std::string_view field, std::uint32_t frame) const;

    const nlohmann::json& metadata() const { return metadata_; }
    // null when the archive has no bake_metadata section.
    const nlohmann::json& bake_metadata() const { return bake_metadata_; }

    bool has_boundary_surface() const { return boundary_section_.has_value(); }
    // Throws InputError if the archive has none.
    StoredBoundarySurface boundary_surface() const;

    // The content checks of open() without throwing: every finding goes into `report`. Returns
    // the archive when nothing was in error.
    static std::optional<SceneArchive> check(Archive archive, ValidationReport& report,
                                             bool check_geometry = true);

private:
    // Which of the content checks index() runs.
    struct ContentChecks {
        bool content = true;   // the checks listed at the top of this file
        bool geometry = true;  // with `content`: finite positions, unused vertices, bounds containing corners
    };

    explicit SceneArchive(Archive archive) : archive_(std::move(archive)) {}
    static SceneArchive make(Archive archive, const SceneArchiveOptions& options);
    // Finds every content section, runs its checks and then makes its view, so that a caller
    // never gets a bad one: the mesh, then the steps below in this order, each filling its
    // members (format/archive/scene_archive.cpp; the structures in format/archive/scene_structures.cpp).
    void index(ValidationReport& report, const ContentChecks& checks);
    void index_metadata(ValidationReport& report, const ContentChecks& checks);
    void index_cell_bounds(ValidationReport& report, const ContentChecks& checks);
    void index_cell_neighbours(ValidationReport& report, const ContentChecks& checks);
    void index_periodic_turns(ValidationReport& report, const ContentChecks& checks);
    void index_position_residuals(ValidationReport& report);
    void index_double_cells(ValidationReport& report);
    void index_fields(ValidationReport& report, const ContentChecks& checks);
    void index_structures(ValidationReport& report, const ContentChecks& checks);
    void index_cold_extras(ValidationReport& report, const ContentChecks& checks);

    Archive archive_;
    CellMeshView mesh_;
    std::span<const AabbF> aabbs_;
    std::span<const CellCylBoxRecord> cyl_boxes_;
    std::span<const std::uint32_t> neighbours_;
    std::span<const PeriodicTurn> periodic_turns_;
    std::optional<GridView> grids_[2];  // cart, cyl
    std::optional<BvhView> bvhs_[2];    // cart, cyl
    std::vector<FieldNameEntry> fields_;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> field_sections_;  // (index in fields_, frame) → section
    nlohmann::json metadata_ = nlohmann::json::object();
    nlohmann::json bake_metadata_;
    std::optional<std::size_t> boundary_section_;
    mutable std::map<std::size_t, std::vector<std::byte>> loaded_;  // decoded cold field frames
};

// The stored structure `requested` names, or the best one stored (cyl-bvh first): what a render,
// a probe and a batch location use. Throws InputError naming the archive and the structures it
// holds when the requested one is absent.
StructureKind choose_structure(const SceneArchive& archive, std::optional<StructureKind> requested);

}  // namespace cylacc
