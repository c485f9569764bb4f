// cylacc-render: memory-maps a .cylacc archive and ray-casts it.
#include "format/command_line.h"
#include "format/error.h"
#include "format/exit_status.h"

namespace cylacc {
namespace {

const ToolSpec kRender{
    .name = "cylacc-render",
    .summary = "ray-cast a .cylacc archive on a Vulkan device (or the CPU) into EXR and PNG",
    .usage = "ARCHIVE [options]",
    .description = "Memory-maps the archive and renders one field of one frame.",
    .options = {},
    .min_positionals = 1,
    .max_positionals = 1,
};

int render(const ParsedArgs& args) {
    throw InputError(args.positionals()[0], "this build of cylacc-render cannot read archives yet");
}

}  // namespace
}  // namespace cylacc

int main(int argc, char** argv) { return cylacc::run_tool(cylacc::kRender, argc, argv, cylacc::render); }
