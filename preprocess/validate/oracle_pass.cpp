#include "preprocess/validate/oracle_pass.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <string>

#include "preprocess/oracles/agreement.h"
#include "preprocess/oracles/boundary_surface.h"
#include "preprocess/oracles/cell_oracle.h"
#include "preprocess/oracles/surface_oracle.h"
#include "preprocess/periodic/periodic_wheel.h"
#include "preprocess/validate/validate_codes.h"

namespace cylacc {
namespace {

std::string point_text(Vec3f p) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.9g, %.9g, %.9g)", double(p.x), double(p.y), double(p.z));
    return text;
}

nlohmann::json mismatch_json(const Mismatch& m) {
    return {{"point", {m.p.x, m.p.y, m.p.z}},
            {"kind", sample_kind_name(m.kind)},
            {"located", m.located ? nlohmann::json(*m.located) : nlohmann::json(nullptr)},
            {"oracle_cells", m.oracle_cells},
            {"outcome", outcome_name(m.outcome)},
            {"surface", m.surface}};
}

}  // namespace

nlohmann::json run_oracle_pass(const SceneArchive& scene, const OraclePassConfig& config, ValidationReport& report) {
    std::vector<StructureKind> kinds = scene.structures();
    if (config.structure) {
        if (std::find(kinds.begin(), kinds.end(), *config.structure) == kinds.end()) {
            add_validate_finding(report, "O006", std::string("--structure ") + structure_name(*config.structure) +
                                                     ": the archive does not hold it");
            return nlohmann::json::object();
        }
        kinds = {*config.structure};
    }
    if (kinds.empty()) {
        add_validate_finding(report, "O007", "the archive holds no acceleration structure; nothing to compare");
        return nlohmann::json::object();
    }
    // A periodic archive is judged on its whole wheel, replicated without folding; the structures
    // answer through the fold, in the stored sector.
    const CellMeshView sector = scene.mesh();
    const std::span<const PeriodicTurn> turns = scene.periodic_turns();
    std::optional<PeriodicWheel> wheel;
    if (!turns.empty()) wheel = replicate_sector(sector, static_cast<std::uint32_t>(turns.size()));
    const CellMeshView mesh = wheel ? wheel->mesh.view() : sector;
    const BoundarySurface surface = extract_boundary_surface(mesh);
    if (!surface.stats.closed())
        add_validate_finding(report, "O005",
                             std::to_string(surface.stats.open_edges) + " open and " +
                                 std::to_string(surface.stats.nonmanifold_edges) + " non-manifold boundary edges");
    CellOracleConfig cell_config;
    cell_config.threads = config.threads;
    const CellOracle cells(mesh, cell_config);
    SurfaceOracleConfig surface_config;
    surface_config.threads = config.threads;
    const SurfaceOracle rays(mesh, surface, surface_config);

    std::vector<NamedLocator> locators;
    const auto plain = [&](const auto& view) {
        return wheel ? periodic_locator(view, sector, turns) : structure_locator(view, sector);
    };
    const auto walking = [&](const auto& view, std::span<const std::uint32_t> neighbours) {
        return wheel ? periodic_locator(view, sector, turns, neighbours) : coherent_locator(view, sector, neighbours);
    };
    for (StructureKind k : kinds) {
        if (const auto g = scene.grid(k)) locators.push_back({structure_name(k), plain(*g)});
        if (const auto b = scene.bvh(k)) locators.push_back({structure_name(k), plain(*b)});
    }
    // Coherent location over each structure, when the archive stores the neighbours it walks.
    if (const std::span<const std::uint32_t> neighbours = scene.cell_neighbours(); !neighbours.empty()) {
        for (StructureKind k : kinds) {
            const std::string name = std::string(structure_name(k)) + "+walk";
            if (const auto g = scene.grid(k)) locators.push_back({name, walking(*g, neighbours)});
            if (const auto b = scene.bvh(k)) locators.push_back({name, walking(*b, neighbours)});
        }
    }
    AgreementConfig agreement;
    agreement.points = config.points;
    agreement.seed = config.seed;
    agreement.oracle_threads = config.threads;
    agreement.max_listed = config.max_listed;
    if (wheel) {
        agreement.wheel_rounding = wheel->vertex_shift;
        agreement.wheel_miss_distance = [&](Vec3f p, std::uint32_t oracle_cell) {
            const std::size_t copy = oracle_cell / sector.hexes.size();
            const auto cell = static_cast<std::uint32_t>(oracle_cell % sector.hexes.size());
            return distance_outside(sector, cell, periodic_unturn(Vec3d{p.x, p.y, p.z}, wheel->turns[copy]));
        };
    }
    const auto points = draw_agreement_points(mesh, surface, agreement);
    const AgreementReport r = run_agreement(cells, rays, points, locators, agreement);

    if (r.oracle_disagreements != 0)
        add_validate_finding(report, "O003", std::to_string(r.oracle_disagreements) + " of " + std::to_string(r.points) +
                                                 " points: the surface oracle and the cell oracle disagree");
    nlohmann::json structures = nlohmann::json::array();
    for (const LocatorReport& lr : r.locators) {
        const std::uint64_t cell_mismatches = lr.cell_mismatches(), surface_mismatches = lr.surface_mismatch_total();
        std::string examples;
        for (std::size_t i = 0; i < lr.listed.size() && i < 3; ++i) {
            const Mismatch& m = lr.listed[i];
            examples += (examples.empty() ? "; " : ", ") + std::string(outcome_name(m.outcome)) + " at " + point_text(m.p) +
                        " (" + sample_kind_name(m.kind) + ", located " +
                        (m.located ? std::to_string(*m.located) : std::string("none")) + ")";
        }
        if (cell_mismatches != 0)
            add_validate_finding(report, "O001", lr.name + ": " + std::to_string(cell_mismatches) + " of " +
                                                     std::to_string(r.points) + " points" + examples);
        if (surface_mismatches != 0)
            add_validate_finding(report, "O002", lr.name + ": " + std::to_string(surface_mismatches) + " judged points" +
                                                     (cell_mismatches == 0 ? examples : std::string()));
        const double agreement_rate = r.points == 0 ? 1.0 : 1.0 - double(cell_mismatches) / double(r.points);
        std::ostringstream summary;
        summary << lr.name << ": " << r.points << " points, agreement " << agreement_rate * 100.0 << "%, "
                << lr.queries_per_second << " queries/s vs cell oracle " << r.cell_oracle_qps_single
                << " queries/s (one thread each); " << lr.count(Outcome::face_tie)
                << " face ties excused, the farthest " << lr.max_excused_distance << " m outside its cell ("
                << lr.max_excused_share * 100.0 << "% of the error model's allowance)";
        if (wheel)
            summary << "; on the wheel, " << lr.wheel_ties << " misses within " << agreement.wheel_rounding
                    << " m of their copy's cell excused (the copies' rounding), the farthest " << lr.max_wheel_tie_distance
                    << " m";
        add_validate_finding(report, "O004", summary.str());
        nlohmann::json outcomes = nlohmann::json::object();
        for (std::size_t o = 0; o < kOutcomeCount; ++o)
            outcomes[outcome_name(static_cast<Outcome>(o))] = lr.count(static_cast<Outcome>(o));
        nlohmann::json listed = nlohmann::json::array();
        for (const Mismatch& m : lr.listed) listed.push_back(mismatch_json(m));
        structures.push_back({{"structure", lr.name},
                              {"agreement", agreement_rate},
                              {"cell_mismatches", cell_mismatches},
                              {"surface_mismatches", surface_mismatches},
                              {"outcomes", outcomes},
                              {"excused", {{"face_ties", lr.count(Outcome::face_tie)},
                                           {"max_distance_m", lr.max_excused_distance},
                                           {"max_share_of_allowance", lr.max_excused_share},
                                           {"wheel_seam_misses", lr.wheel_ties},
                                           {"max_wheel_seam_distance_m", lr.max_wheel_tie_distance}}},
                              {"seconds", lr.seconds},
                              {"queries_per_second", lr.queries_per_second},
                              {"mismatches", listed}});
    }
    nlohmann::json per_kind = nlohmann::json::object();
    for (std::size_t k = 0; k < kSampleKindCount; ++k)
        per_kind[sample_kind_name(static_cast<SampleKind>(k))] = r.points_per_kind[k];
    return {{"points", r.points},
            {"periodic_wheel", wheel ? nlohmann::json{{"copies", wheel->copies},
                                                      {"cells", wheel->mesh.hexes.size()},
                                                      {"welded_vertices", wheel->welded_vertices},
                                                      {"max_weld_shift_m", wheel->max_weld_shift},
                                                      {"miss_allowance_m", agreement.wheel_rounding}}
                                     : nlohmann::json(nullptr)},
            {"points_per_kind", per_kind},
            {"seed", config.seed},
            {"oracle_threads", r.oracle_threads},
            {"cell_oracle_seconds", r.cell_oracle_seconds},
            {"cell_oracle_queries_per_second", r.cell_oracle_qps},
            {"cell_oracle_queries_per_second_single", r.cell_oracle_qps_single},
            {"surface_oracle_seconds", r.surface_oracle_seconds},
            {"oracle_disagreements", r.oracle_disagreements},
            {"boundary_closed", surface.stats.closed()},
            {"structures", structures}};
}

}  // namespace cylacc
