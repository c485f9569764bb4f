// cylacc-bake: mesh in, .cylacc archive out (or, with --dry-run, statistics only).
#include <iostream>

#include "format/common/command_line.h"
#include "preprocess/bake/bake_command.h"
#include "preprocess/bake/interrupt_cleanup.h"

namespace cylacc {
namespace {

int bake(const ParsedArgs& args) {
    // Before any thread exists, so that every thread inherits the blocked signals.
    install_interrupt_cleanup(bake_targets(args));
    return run_bake(args, std::cout);
}

}  // namespace
}  // namespace cylacc

int main(int argc, char** argv) { return cylacc::run_tool(cylacc::bake_tool_spec(), argc, argv, cylacc::bake); }
