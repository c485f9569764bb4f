#include "format/command_line.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <new>
#include <sstream>

#include "cylacc_version.h"
#include "format/error.h"
#include "format/exit_status.h"

namespace cylacc {
namespace {

const OptionSpec kHelpOption{"--help", "", "Show this help and exit."};
const OptionSpec kVersionOption{"--version", "", "Show the cylacc version and exit."};

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = above;
        }
    }
    return row[b.size()];
}

const OptionSpec* find_option(const ToolSpec& spec, std::string_view name) {
    for (const OptionSpec& o : spec.options)
        if (o.name == name) return &o;
    return nullptr;
}

std::string suggestion(const ToolSpec& spec, std::string_view name) {
    std::string_view best;
    std::size_t best_distance = 4;  // beyond three edits a suggestion is noise
    for (const OptionSpec& o : spec.options) {
        const std::size_t d = edit_distance(name, o.name);
        if (d < best_distance) best_distance = d, best = o.name;
    }
    return best.empty() ? std::string() : " (did you mean " + std::string(best) + "?)";
}

}  // namespace

std::string ParsedArgs::value(std::string_view option, std::string fallback) const {
    const auto it = values_.find(std::string(option));
    return it == values_.end() ? fallback : it->second;
}

std::optional<std::string> ParsedArgs::optional_value(std::string_view option) const {
    const auto it = values_.find(std::string(option));
    if (it == values_.end()) return std::nullopt;
    return it->second;
}

double ParsedArgs::number(std::string_view option, double fallback) const {
    const auto text = optional_value(option);
    if (!text) return fallback;
    char* end = nullptr;
    const double v = std::strtod(text->c_str(), &end);
    if (text->empty() || end != text->c_str() + text->size())
        throw UsageError(std::string(option) + " expects a number, got '" + *text + "'");
    return v;
}

long long ParsedArgs::integer(std::string_view option, long long fallback) const {
    const auto text = optional_value(option);
    if (!text) return fallback;
    char* end = nullptr;
    const long long v = std::strtoll(text->c_str(), &end, 10);
    if (text->empty() || end != text->c_str() + text->size())
        throw UsageError(std::string(option) + " expects an integer, got '" + *text + "'");
    return v;
}

ParsedArgs parse_command_line(const ToolSpec& spec, const std::vector<std::string>& args) {
    ParsedArgs parsed;
    bool options_done = false;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& arg = args[i];
        if (options_done || arg.size() < 2 || arg[0] != '-' || arg == "-") {
            parsed.positionals_.push_back(arg);
            continue;
        }
        if (arg == "--") {
            options_done = true;
            continue;
        }
        const std::size_t eq = arg.find('=');
        const std::string name = arg.substr(0, eq);
        const OptionSpec* option = find_option(spec, name);
        if (!option) throw UsageError("unknown option " + name + suggestion(spec, name));
        std::string value;
        if (option->value_name.empty()) {
            if (eq != std::string::npos) throw UsageError(name + " takes no value");
        } else if (eq != std::string::npos) {
            value = arg.substr(eq + 1);
        } else if (i + 1 < args.size()) {
            value = args[++i];
        } else {
            throw UsageError(name + " needs a value (" + std::string(option->value_name) + ")");
        }
        parsed.values_[name] = value;
    }
    const std::size_t n = parsed.positionals_.size();
    if (n < spec.min_positionals)
        throw UsageError("missing " + std::string(spec.usage.substr(0, spec.usage.find(' '))));
    if (n > spec.max_positionals)
        throw UsageError("unexpected argument '" + parsed.positionals_[spec.max_positionals] + "'");
    return parsed;
}

std::string format_help(const ToolSpec& spec) {
    std::ostringstream out;
    out << spec.name << " — " << spec.summary << "\n\nUsage: " << spec.name << ' ' << spec.usage << "\n\n";
    if (!spec.description.empty()) out << spec.description << "\n\n";
    out << "Options:\n";
    std::vector<OptionSpec> all = spec.options;
    all.push_back(kHelpOption);
    all.push_back(kVersionOption);
    for (const OptionSpec& o : all) {
        std::string left("  ");
        left += o.name;
        if (!o.value_name.empty()) left.append(" ").append(o.value_name);
        out << left;
        if (left.size() < 28) out << std::string(28 - left.size(), ' ');
        else out << "\n" << std::string(28, ' ');
        out << o.help;
        if (!o.default_text.empty()) out << " [default: " << o.default_text << "]";
        out << "\n";
    }
    out << "\nExit status: 0 success, 1 failure (bad input, failed check), 2 wrong command line.\n";
    return out.str();
}

int run_tool(const ToolSpec& spec, int argc, char** argv, const std::function<int(const ParsedArgs&)>& body) {
    const std::vector<std::string> args(argv + 1, argv + argc);
    for (const std::string& a : args) {
        if (a == "--") break;
        if (a == "--help" || a == "-h") {
            std::cout << format_help(spec);
            return kExitOk;
        }
        if (a == "--version") {
            std::cout << spec.name << " " << CYLACC_VERSION_STRING << "\n";
            return kExitOk;
        }
    }
    const std::string tool(spec.name);
    try {
        return body(parse_command_line(spec, args));
    } catch (const UsageError& e) {
        std::cerr << tool << ": error: " << e.what() << "\nTry '" << tool << " --help'.\n";
        return kExitUsage;
    } catch (const InputError& e) {
        std::cerr << tool << ": error: " << e.what() << "\n";
        return kExitFailure;
    } catch (const std::bad_alloc&) {
        std::cerr << tool << ": error: out of memory\n";
        return kExitFailure;
    } catch (const std::exception& e) {
        std::cerr << tool << ": error: " << e.what() << "\n";
        return kExitFailure;
    }
}

}  // namespace cylacc
