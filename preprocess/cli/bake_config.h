#pragma once
// Everything a bake needs to know besides the mesh: which structures, fields and frames go into
// the archive, the structure parameters, the axis, and the views a scene wants rendered. It comes
// from the command line, from a scene file (schemas/scene.schema.json), or both — options given
// on the command line override the scene file.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/geometry/axis_frame.h"
#include "format/archive/structure_kind.h"  // StructureKind, structure_name, parse_structure_name
#include "preprocess/periodic/periodicity_check.h"  // kPeriodicAuto, kPeriodicNone
#include "preprocess/structures/structure_params.h"

namespace cylacc {

// How the archive stores positions (format/geometry/cell_mesh.h): float32 alone, or two-float
// (a float32 residual beside each, 12 more bytes per vertex, and cells located in double).
// kAuto stores two-float positions where float32 cannot resolve the mesh's cells (any cell that
// float32 storage collapses or folds, or whose aspect ratio float arithmetic cannot resolve:
// preprocess/bounds/storage_rounding.h) and float32 elsewhere.
enum class PositionStorage { kAuto, kFloat32, kTwoFloat };

struct BakeConfig {
    std::optional<std::string> input;              // a scene file may name its mesh
    std::vector<StructureKind> structures{std::begin(kAllStructures), std::end(kAllStructures)};
    // "auto": instead of `structures`, one grid and one BVH in the space whose boxes hold fewer
    // points on average, measured at bake (preprocess/structures/space_choice.h).
    bool choose_space = false;
    std::optional<std::vector<std::string>> fields;    // unset: every field of the mesh
    std::optional<std::vector<std::size_t>> frames;    // unset: every frame
    // λ1, λ2 and the BVH leaf size come from the scene file or the command line (JSON keys
    // lambda1, lambda2, leaf_size); the bake sets the threads from BakeOptions.
    StructureParams structure_params;
    AxisFrame axis;              // default: world z through the origin
    bool boundary = false;       // store the boundary surface as a cold section
    // Store the cell_neighbours section, which coherent location walks (format/geometry/hinted_walk.glsl):
    // 24 bytes per cell that make consecutive samples cost about one predicate call each.
    bool neighbours = true;
    // Rotational periodicity (preprocess/periodic/periodicity_check.h): kPeriodicAuto folds by the
    // periodicity the input declares (a synthetic passage, a CGNS zone periodic onto itself) when it
    // declares one; kPeriodicNone never folds; N ≥ 2 declares an N-fold sector, checked against the
    // mesh. JSON key "periodic": N, "auto" or "none"; "periodic_tolerance": metres (0: the default).
    std::uint32_t periodic = kPeriodicAuto;
    double periodic_tolerance = 0;
    // JSON key "positions": "auto", "float32" or "two-float". A periodic archive stores float32.
    PositionStorage positions = PositionStorage::kAuto;
    // The scene file's views, a list kept as given and recorded in the archive's metadata
    // ("views") and bake metadata; no tool renders them yet: cylacc-render takes its view from
    // its own options.
    nlohmann::json views = nlohmann::json::array();
};

// "cart-grid,cyl-bvh" or "all". Throws InputError(option, ...) naming the bad item.
std::vector<StructureKind> parse_structure_list(const std::string& text, const std::string& option);
// The same, or "auto" (choose_space), into `config`.
void apply_structure_list(const std::string& text, const std::string& option, BakeConfig& config);
// "pressure,velocity" or "all" (nullopt).
std::optional<std::vector<std::string>> parse_field_list(const std::string& text, const std::string& option);
// "0,5,10-19" or "all" (nullopt); ranges inclusive, duplicates removed, sorted.
std::optional<std::vector<std::size_t>> parse_frame_list(const std::string& text, const std::string& option);

// "auto" (kPeriodicAuto), "none" (kPeriodicNone) or a copy count N in [2, 4096]. Throws
// InputError(option, ...) otherwise.
std::uint32_t parse_periodic(const std::string& text, const std::string& option);
// "auto", "none" or N.
std::string periodic_text(std::uint32_t periodic);

// "auto", "float32" or "two-float"; throws InputError(option, ...) otherwise.
PositionStorage parse_position_storage(const std::string& text, const std::string& option);
std::string position_storage_text(PositionStorage positions);

// Reads a scene file into `config`. Unknown keys, wrong types and out-of-range values are
// InputErrors naming the file and the key.
void apply_scene_file(const std::string& path, BakeConfig& config);
void apply_scene_json(const nlohmann::json& scene, const std::string& subject, BakeConfig& config);

// Range checks shared by the scene file and the command line.
void check_bake_config(const BakeConfig& config, const std::string& subject);

nlohmann::json to_json(const BakeConfig& config);

}  // namespace cylacc
