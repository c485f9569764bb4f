#include "preprocess/synthetic/synthetic_pump.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "format/common/error.h"
#include "format/common/parallel.h"
#include "preprocess/synthetic/blade_row_mesh.h"
#include "preprocess/synthetic/pipe_mesh.h"
#include "preprocess/synthetic/pump_dimensions.h"
#include "preprocess/synthetic/pump_fields.h"
#include "preprocess/synthetic/pump_resolution.h"

namespace cylacc {
namespace {

BladeRowShape rotor_shape() {
    BladeRowShape s;
    s.r_min = pump::kRotorInnerRadius;
    s.r_lead = pump::kBladeLeadRadius;
    s.r_trail = pump::kBladeTrailRadius;
    s.r_max = pump::kRotorOuterRadius;
    s.hub_z = pump::rotor_hub_z;
    s.shroud_z = pump::rotor_shroud_z;
    s.thickness = [](double) { return pump::kBladeThickness; };
    s.camber = pump::rotor_camber;
    s.lean = pump::kBladeLean;
    s.blade_beta = 8.0;
    s.wall_beta = 5.0;
    return s;
}

BladeRowShape diffuser_shape() {
    BladeRowShape s;
    s.r_min = pump::kDiffuserInnerRadius;
    s.r_lead = pump::kVaneLeadRadius;
    s.r_trail = pump::kVaneTrailRadius;
    s.r_max = pump::kDiffuserOuterRadius;
    s.hub_z = pump::diffuser_hub_z;
    s.shroud_z = pump::diffuser_shroud_z;
    s.thickness = pump::diffuser_vane_thickness;
    s.camber = pump::diffuser_camber;
    s.lean = pump::kVaneLean;
    s.blade_beta = 6.0;
    s.wall_beta = 4.0;
    return s;
}

PipeShape inlet_shape() {
    PipeShape s;
    s.z_bottom = pump::kInletBottom;
    s.length = pump::kInletLength;
    s.radius_bottom = pump::kInletRadiusBottom;
    s.radius_top = pump::kInletRadiusTop;
    s.bend = pump::kInletBend;
    s.twist = pump::kInletTwist;
    s.core_half_width = pump::kInletCoreHalfWidth;
    s.core_roundness = pump::kInletCoreRoundness;
    return s;
}

std::string subject(PumpPart part) { return "synthetic:" + std::string(pump_part_name(part)); }

// The passage's two cut boundaries are each other's images under one pitch of rotation about z.
DeclaredPeriodicity passage_periodicity(PumpPart part, const BladeRowResolution& res) {
    DeclaredPeriodicity p;
    p.zone = std::string(pump_part_name(part));
    p.connection = "passage";
    p.donor = p.zone;
    p.rotation_angle = {0, 0, 2 * pump::kPi / res.blades};
    return p;
}

}  // namespace

std::optional<PumpPart> parse_pump_part(std::string_view name) {
    if (name == "diffuser") return PumpPart::diffuser;
    if (name == "inlet") return PumpPart::inlet;
    if (name == "rotor") return PumpPart::rotor;
    if (name == "rotor-passage") return PumpPart::rotor_passage;
    if (name == "diffuser-passage") return PumpPart::diffuser_passage;
    return std::nullopt;
}

std::string_view pump_part_name(PumpPart part) {
    switch (part) {
    case PumpPart::diffuser: return "diffuser";
    case PumpPart::inlet: return "inlet";
    case PumpPart::rotor: return "rotor";
    case PumpPart::rotor_passage: return "rotor-passage";
    case PumpPart::diffuser_passage: return "diffuser-passage";
    }
    return "?";
}

PumpPart pump_whole_part(PumpPart part) {
    switch (part) {
    case PumpPart::rotor_passage: return PumpPart::rotor;
    case PumpPart::diffuser_passage: return PumpPart::diffuser;
    case PumpPart::diffuser:
    case PumpPart::inlet:
    case PumpPart::rotor: return part;
    }
    return part;
}

std::size_t pump_part_cell_count(PumpPart part, double scale) {
    switch (part) {
    case PumpPart::diffuser: return diffuser_resolution(scale).cell_count();
    case PumpPart::inlet: return inlet_resolution(scale).cell_count();
    case PumpPart::rotor: return rotor_resolution(scale).cell_count();
    case PumpPart::rotor_passage: return rotor_resolution(scale).passage_cell_count();
    case PumpPart::diffuser_passage: return diffuser_resolution(scale).passage_cell_count();
    }
    return 0;
}

std::size_t pump_part_vertex_count(PumpPart part, double scale) {
    switch (part) {
    case PumpPart::diffuser: return diffuser_resolution(scale).vertex_count();
    case PumpPart::inlet: return inlet_resolution(scale).vertex_count();
    case PumpPart::rotor: return rotor_resolution(scale).vertex_count();
    case PumpPart::rotor_passage: return rotor_resolution(scale).passage_vertex_count();
    case PumpPart::diffuser_passage: return diffuser_resolution(scale).passage_vertex_count();
    }
    return 0;
}

HexMesh make_pump_part(PumpPart part, const PumpConfig& config, const std::function<void(double)>& progress) {
    if (!std::isfinite(config.scale) || config.scale <= 0)
        throw InputError(subject(part), "scale must be a positive number, got " + std::to_string(config.scale));
    // The resolution is a cube root: 1e6 is already 100× finer per direction than the paper.
    if (config.scale > 1e6 ||
        pump_part_vertex_count(part, config.scale) > std::numeric_limits<std::uint32_t>::max())
        throw InputError(subject(part), "scale " + std::to_string(config.scale) +
                                            " needs more vertices than 32-bit indices can address");
    if (config.frame_count == 0) throw InputError(subject(part), "the frame count must be at least 1");

    const unsigned threads = resolve_thread_count(config.threads);
    const ProgressSlice geometry{&progress, 0.0, config.fields ? 0.9 : 1.0};
    constexpr BladeRowExtent kAnnulus = BladeRowExtent::annulus, kPitch = BladeRowExtent::one_pitch;
    const BladeRowResolution rotor = rotor_resolution(config.scale), diffuser = diffuser_resolution(config.scale);
    PartGeometry built;
    switch (part) {
    case PumpPart::diffuser: built = build_blade_row(diffuser_shape(), diffuser, kAnnulus, threads, geometry); break;
    case PumpPart::inlet: built = build_pipe(inlet_shape(), inlet_resolution(config.scale), threads, geometry); break;
    case PumpPart::rotor: built = build_blade_row(rotor_shape(), rotor, kAnnulus, threads, geometry); break;
    case PumpPart::rotor_passage: built = build_blade_row(rotor_shape(), rotor, kPitch, threads, geometry); break;
    case PumpPart::diffuser_passage: built = build_blade_row(diffuser_shape(), diffuser, kPitch, threads, geometry); break;
    }
    HexMesh mesh = std::move(built.mesh);
    mesh.name = std::string(pump_part_name(part));
    if (part == PumpPart::rotor_passage) mesh.periodicity.push_back(passage_periodicity(part, rotor));
    if (part == PumpPart::diffuser_passage) mesh.periodicity.push_back(passage_periodicity(part, diffuser));
    mesh.input_cell_types[kVtkHexahedron] = mesh.hexes.size();
    const double seconds_per_turn = 60.0 / config.rpm;
    mesh.frame_times.resize(config.frame_count);
    for (std::size_t k = 0; k < config.frame_count; ++k)
        mesh.frame_times[k] = seconds_per_turn * config.revolutions * static_cast<double>(k) /
                              static_cast<double>(config.frame_count);
    if (config.fields) mesh.fields = make_pump_fields(part, mesh.vertices, built.wall, config, threads);
    if (progress) progress(1.0);
    return mesh;
}

}  // namespace cylacc
