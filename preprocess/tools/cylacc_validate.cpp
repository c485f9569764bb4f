// cylacc-validate: checks a .cylacc archive from the bytes up.
#include <iostream>

#include "format/common/command_line.h"
#include "format/common/exit_status.h"
#include "preprocess/validate/archive_validator.h"

namespace cylacc {
namespace {

const ValidateConfig kDefaults;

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
            option::flag("--exact", "Check the stored bounds against exact (CGAL) bounds."),
            option::integer("--exact-cells", "N", "Check at most N cells exactly, an evenly strided sample beyond; 0 = all.", 0)
                .with_default(kDefaults.exact_max_cells),
            option::integer("--oracle", "N", "Locate N points through every structure and compare with the oracles.", 1,
                            100'000'000),
            option::choice("--structure", "The oracle pass checks only this structure.",
                           choice_names(kAllStructures, structure_name)),
            option::integer("--seed", "K", "Seed of the oracle pass's points.", 0).with_default(kDefaults.seed),
            option::threads("Threads for the content and oracle passes; 0 = all.", kDefaults.threads),
            option::flag("--container-only", "Run only the container pass (header and section table)."),
            option::flag("--json", "Print the report as JSON (schemas/validate-report.schema.json) on stdout."),
        },
    .min_positionals = 1,
    .max_positionals = 1,
};

int validate(const ParsedArgs& args) {
    ValidateConfig config;
    config.container_only = args.has("--container-only");
    config.exact = args.has("--exact");
    config.exact_max_cells = args.integer<std::size_t>("--exact-cells");
    if (args.has("--oracle")) config.oracle_points = args.integer<std::size_t>("--oracle");
    if (args.has("--structure")) config.structure = parse_structure_name(args.text("--structure"));
    config.seed = args.integer<std::uint64_t>("--seed");
    config.threads = args.integer<unsigned>("--threads");

    const ValidateResult result = validate_scene_archive(args.positionals()[0], config);
    if (args.has("--json")) std::cout << result.to_json().dump(2) << "\n";
    else std::cout << result.to_text();
    return result.ok() ? kExitOk : kExitFailure;
}

}  // namespace
}  // namespace cylacc

int main(int argc, char** argv) { return cylacc::run_tool(cylacc::kValidate, argc, argv, cylacc::validate); }
