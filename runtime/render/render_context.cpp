#include "runtime/render/render_context.h"

#include <utility>

#include "format/common/error.h"

namespace cylacc {

RenderContext::RenderContext(const SceneArchive& archive, const VulkanContext::Config& device)
    : archive_(archive), vulkan_(device), renderer_(vulkan_) {}

const GpuScene& RenderContext::scene(StructureKind structure, const std::string& field, std::uint32_t frame,
                                     const AabbD& part_bounds, Interpolation interpolation) {
    const bool per_cell = interpolation == Interpolation::kCellConstant;
    SceneKey key{structure, field, frame, part_bounds, per_cell};
    if (scene_ && scene_key_ == key) return *scene_;
    scene_.reset();  // its device memory goes before the next scene's is allocated
    scene_key_.reset();
    // The archive's own mesh view: its residuals are the ones SceneArchive checked (K065).
    const CellMeshView mesh = archive_.mesh();
    if (mesh.two_float() && !vulkan_.has_float64()) throw InputError(archive_.subject(), kNeedsFloat64);
    const FieldSpec spec = resolve_field_spec(archive_, field);
    sampled_ = sample_field(archive_, archive_.field(spec.name), spec, frame, interpolation);
    const std::span<const float> values = sampled_.values();
    GpuScene::Config config;
    config.per_cell_field = sampled_.per_cell;
    config.upload.enclosing = archive_.archive().bytes();  // sections import zero-copy where allowed
    config.part_bounds = part_bounds;
    config.neighbours = archive_.cell_neighbours();
    config.periodic_turns = archive_.periodic_turns();
    config.field_turn_cos = sampled_.turn_cos_part;
    config.field_turn_sin = sampled_.turn_sin_part;
    const std::optional<GridView> grid = archive_.grid(structure);
    const std::optional<BvhView> bvh = archive_.bvh(structure);
    if (!grid && !bvh)
        throw InputError(archive_.subject(), std::string("the archive holds no ") + structure_name(structure));
    scene_ = grid ? GpuScene::upload(vulkan_, mesh, values, *grid, config)
                  : GpuScene::upload(vulkan_, mesh, values, *bvh, config);
    scene_key_ = std::move(key);
    ++uploads_;
    return *scene_;
}

RenderResult RenderContext::render(StructureKind structure, const std::string& field, std::uint32_t frame,
                                   const AabbD& part_bounds, const Camera& camera, const TransferFunction& tf,
                                   const GpuRenderConfig& config) {
    return renderer_.render(scene(structure, field, frame, part_bounds, config.settings.interpolation), camera, tf,
                            config);
}

}  // namespace cylacc
