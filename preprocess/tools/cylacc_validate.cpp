// cylacc-validate: checks a .cylacc archive from the bytes up.
#include <iostream>

#include "format/command_line.h"
#include "format/error.h"
#include "format/exit_status.h"
#include "preprocess/validate/archive_validator.h"

namespace cylacc {
namespace {

const ToolSpec kValidate{
    .name = "cylacc-validate",
    .summary = "check a .cylacc archive: container, sections, content, exact bounds, point location",
    .usage = "FILE [options]",
    .description =
        "Runs its checks in passes, each only when the ones before found no error: container\n"
        "(header and section table), sections (checksums, padding, zstd frames), content (mesh,\n"
        "bounds, fields, structures), then, when asked, exact (the stored bounds against CGAL)\n"
        "and oracle (every structure against the Embree cell oracle and the ray-parity surface\n"
        "oracle). Every finding has a stable code (schemas/ARCHIVE.md). Exits 0 only when the\n"
        "archive is valid, 1 otherwise.\n"
        "\n"
        "Examples:\n"
        "  cylacc-validate rotor.cylacc                       container, sections, content\n"
        "  cylacc-validate rotor.cylacc --exact --oracle 100000\n"
        "  cylacc-validate rotor.cylacc --json > report.json  schemas/validate-report.schema.json",
    .options =
        {
            {"--exact", "", "Check the stored bounds against exact (CGAL) bounds."},
            {"--exact-cells", "N", "Check at most N cells exactly, an evenly strided sample beyond; 0 = all.", "1000000"},
            {"--oracle", "N", "Locate N points through every structure and compare with the oracles."},
            {"--structure", "S", "The oracle pass checks only this structure (cart-grid, cyl-grid, cart-bvh, cyl-bvh)."},
            {"--seed", "K", "Seed of the oracle pass's points.", "24301"},
            {"--threads", "N", "Threads for the content and oracle passes; 0 = all.", "0"},
            {"--container-only", "", "Run only the container pass (header and section table)."},
            {"--json", "", "Print the report as JSON (schemas/validate-report.schema.json) on stdout."},
        },
    .min_positionals = 1,
    .max_positionals = 1,
};

int validate(const ParsedArgs& args) {
    ValidateConfig config;
    config.container_only = args.has("--container-only");
    config.exact = args.has("--exact");
    const long long exact_cells = args.integer("--exact-cells", 1'000'000);
    if (exact_cells < 0) throw InputError("--exact-cells", "must not be negative");
    config.exact_max_cells = static_cast<std::size_t>(exact_cells);
    const long long points = args.integer("--oracle", 0);
    if (points < 0 || points > 100'000'000)
        throw InputError("--oracle", "must be in [1, 100000000], got " + std::to_string(points));
    if (args.has("--oracle") && points == 0) throw InputError("--oracle", "needs at least one point");
    config.oracle_points = static_cast<std::size_t>(points);
    if (args.has("--structure")) {
        const auto kind = parse_structure_name(args.value("--structure"));
        if (!kind)
            throw InputError("--structure", "unknown structure '" + args.value("--structure") +
                                                "'; expected cart-grid, cyl-grid, cart-bvh or cyl-bvh");
        config.structure = kind;
    }
    const long long seed = args.integer("--seed", 0x5eed);
    if (seed < 0) throw InputError("--seed", "must not be negative");
    config.seed = static_cast<std::uint64_t>(seed);
    const long long threads = args.integer("--threads", 0);
    if (threads < 0 || threads > 1024) throw InputError("--threads", "must be in [0, 1024]");
    config.threads = static_cast<unsigned>(threads);

    const ValidateResult result = validate_scene_archive(args.positionals()[0], config);
    if (args.has("--json")) std::cout << result.to_json().dump(2) << "\n";
    else std::cout << result.to_text();
    return result.ok() ? kExitOk : kExitFailure;
}

}  // namespace
}  // namespace cylacc

int main(int argc, char** argv) { return cylacc::run_tool(cylacc::kValidate, argc, argv, cylacc::validate); }
