// cylacc-validate: checks a .cylacc archive from the bytes up.
#include "format/command_line.h"
#include "format/error.h"
#include "format/exit_status.h"

namespace cylacc {
namespace {

const ToolSpec kValidate{
    .name = "cylacc-validate",
    .summary = "check a .cylacc archive: container, sections, content, exact bounds, point location",
    .usage = "FILE [options]",
    .description = "Runs its checks in passes and exits 0 only when the archive is valid.",
    .options = {},
    .min_positionals = 1,
    .max_positionals = 1,
};

int validate(const ParsedArgs& args) {
    throw InputError(args.positionals()[0], "this build of cylacc-validate cannot read archives yet");
}

}  // namespace
}  // namespace cylacc

int main(int argc, char** argv) { return cylacc::run_tool(cylacc::kValidate, argc, argv, cylacc::validate); }
