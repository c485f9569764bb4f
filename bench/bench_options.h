#pragma once
// The command lines of the benchmark programs, in the option table of format/common/command_line.h:
// every program runs under run_tool, so each has --help, --version, the tools' checks and
// messages and their exit codes, and the options all of them share (--scale, --parts,
// --threads) are written here once.
#include <string>
#include <vector>

#include "format/common/command_line.h"
#include "preprocess/synthetic/synthetic_pump.h"

namespace cylacc::bench {

inline constexpr PumpPart kPumpParts[] = {PumpPart::diffuser, PumpPart::inlet, PumpPart::rotor};

// What every benchmark runs on: which parts of the synthetic pump, at which scale, on how many
// threads, and the command line that asked for it. A program's Options derive from it and read
// their own options in a constructor from ParsedArgs.
struct PumpRun {
    double scale = 1.0;            // the fraction of the paper's cell counts
    std::vector<PumpPart> parts;   // --parts; every part by default
    unsigned threads = 0;          // 0: all hardware threads
    std::string command;           // as the reports record it; set by run_program

    PumpRun() = default;
    explicit PumpRun(const ParsedArgs& args) : scale(args.number("--scale")), threads(args.integer<unsigned>("--threads")) {
        if (args.text("--parts") == "none") return;
        for (const std::string& name : args.list("--parts")) parts.push_back(named_value(name, kPumpParts, pump_part_name));
    }
};

// --parts, every part by default; a program may add words ("none") or an alias to it.
inline OptionSpec parts_option() {
    std::string every;
    for (PumpPart part : kPumpParts) every.append(every.empty() ? "" : ",").append(pump_part_name(part));
    return option::choice_list("--parts", "LIST", "Pump parts to run, in this order.", choice_names(kPumpParts, pump_part_name))
        .with_default(every);
}

// A benchmark program's table: --scale, `parts` and --threads, then the program's own options.
inline ToolSpec pump_program(std::string_view name, std::string_view summary, std::vector<OptionSpec> own,
                             OptionSpec parts = parts_option()) {
    const PumpRun defaults;
    std::vector<OptionSpec> options{
        option::number("--scale", "S", "Pump scale: the fraction of the paper's cell counts.", NumberSign::positive)
            .with_default(defaults.scale),
        std::move(parts),
        option::threads("Threads; 0 = all.", defaults.threads),
    };
    options.insert(options.end(), own.begin(), own.end());
    return {.name = name, .summary = summary, .usage = "[options]", .description = {}, .options = std::move(options)};
}

// A benchmark program's main(): its Options from the command line `spec` describes, then `run`.
template <class Options>
int run_program(const ToolSpec& spec, int argc, char** argv, int (*run)(const Options&)) {
    return run_tool(spec, argc, argv, [&](const ParsedArgs& args) {
        Options options(args);
        for (int i = 0; i < argc; ++i) options.command.append(i ? " " : "").append(argv[i]);
        return run(options);
    });
}

}  // namespace cylacc::bench
