#pragma once
// One archive on one Vulkan device: the context, the renderer (its kernels compiled once per
// structure and interpolation, kept for every later render) and the scene on the device, the
// mesh, one field frame and one structure, uploaded when a render first asks for them and kept
// while the renders after it ask for the same. cylacc-render's single render makes one for one
// frame; the sweep makes one for all its renders, so it times the renders and not the set-up.
//
// Sections are imported zero-copy from the archive's mapping where the device allows it
// (GpuScene), so the archive must outlive the context.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "format/archive/field_spec.h"
#include "format/archive/scene_archive.h"
#include "format/archive/structure_kind.h"
#include "runtime/render/gpu_renderer.h"
#include "runtime/vulkan/vulkan_context.h"

namespace cylacc {

class RenderContext {
public:
    RenderContext(const SceneArchive& archive, const VulkanContext::Config& device);
    RenderContext(const RenderContext&) = delete;
    RenderContext& operator=(const RenderContext&) = delete;

    const SceneArchive& archive() const { return archive_; }
    VulkanContext& vulkan() { return vulkan_; }

    // The scene of `structure` (stored in the archive) with frame `frame` of `field` (a field
    // spec, format/archive/field_spec.h: "p", "U:radial"), rays clipped to `part_bounds`: the one
    // already on the device when it is the same, else uploaded in its place. A cell field goes up
    // one value per cell for kCellConstant, averaged to the vertices otherwise.
    const GpuScene& scene(StructureKind structure, const std::string& field, std::uint32_t frame,
                          const AabbD& part_bounds, Interpolation interpolation = Interpolation::kTrilinear);

    // Scenes uploaded so far: one per change of structure, field frame or part bounds.
    std::size_t uploads() const { return uploads_; }

    // Renders the scene of `structure`, `field` and `frame` (see scene()).
    RenderResult render(StructureKind structure, const std::string& field, std::uint32_t frame,
                        const AabbD& part_bounds, const Camera& camera, const TransferFunction& tf,
                        const GpuRenderConfig& config);

private:
    // What the scene on the device holds.
    struct SceneKey {
        StructureKind structure;
        std::string field;
        std::uint32_t frame;
        AabbD part_bounds;
        bool per_cell;  // the field went up one value per cell
        bool operator==(const SceneKey&) const = default;
    };

    const SceneArchive& archive_;
    VulkanContext vulkan_;
    GpuRenderer renderer_;
    std::optional<SceneKey> scene_key_;
    std::optional<GpuScene> scene_;
    SampledField sampled_;  // the values scene_ was uploaded from
    std::size_t uploads_ = 0;
};

}  // namespace cylacc
