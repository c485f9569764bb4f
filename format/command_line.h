#pragma once
// Table-driven command lines for the three tools (after ninja's kTools table): one list of
// OptionSpec gives parsing, --help text and "did you mean" suggestions, so help can never
// drift from what the parser accepts.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cylacc {

struct OptionSpec {
    std::string_view name;        // "--structures"; every option has a long name
    std::string_view value_name;  // "LIST"; empty for a flag that takes no value
    std::string_view help;        // one or two sentences; the default, if any, goes in `default_text`
    std::string_view default_text = {};
};

struct ToolSpec {
    std::string_view name;         // "cylacc-bake"
    std::string_view summary;      // one line
    std::string_view usage;        // "INPUT [options]"
    std::string_view description;  // paragraphs shown after the usage line: what, how, examples
    std::vector<OptionSpec> options;
    std::size_t min_positionals = 0;
    std::size_t max_positionals = 0;
};

class ParsedArgs {
public:
    bool has(std::string_view option) const { return values_.count(std::string(option)) != 0; }
    // The value of an option that was given, or `fallback`.
    std::string value(std::string_view option, std::string fallback = {}) const;
    std::optional<std::string> optional_value(std::string_view option) const;
    const std::vector<std::string>& positionals() const { return positionals_; }

    // Typed accessors that throw UsageError naming the option on a malformed value.
    double number(std::string_view option, double fallback) const;
    long long integer(std::string_view option, long long fallback) const;

private:
    friend ParsedArgs parse_command_line(const ToolSpec&, const std::vector<std::string>&);
    std::map<std::string, std::string> values_;
    std::vector<std::string> positionals_;
};

// Parses arguments (argv[1..]). --help and --version are handled by run_tool before this.
// Throws UsageError for unknown options (with a suggestion), missing values and wrong
// positional counts.
ParsedArgs parse_command_line(const ToolSpec& spec, const std::vector<std::string>& args);

std::string format_help(const ToolSpec& spec);

// The shared main(): prints help or version, parses, runs `body`, and maps exceptions to the
// named exit codes of format/exit_status.h with one line on stderr:
//   cylacc-bake: error: mesh.vtu: cell 12 refers to vertex 99, but the mesh has 50 vertices
int run_tool(const ToolSpec& spec, int argc, char** argv, const std::function<int(const ParsedArgs&)>& body);

}  // namespace cylacc
