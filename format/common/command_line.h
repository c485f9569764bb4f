#pragma once
// Table-driven command lines for the three tools and the benchmark programs (after ninja's
// kTools table): one list of OptionSpec gives parsing, the checks of every value, --help text
// and "did you mean" suggestions. Each option has a type, and a typed default where it has one:
// --help prints that default and the accessors of ParsedArgs return it, so the help can never
// drift from what the parser does.
//
// Mistakes, each with one message that names the option (exit codes of format/common/exit_status.h):
//   UsageError (2): the command line cannot be read as the table says: an unknown option
//     ("unknown option --structure (did you mean --structures?)"), a missing value, a value
//     given to a flag, a scalar value not of the option's type ("--threads expects an integer,
//     got 'x'"), a wrong number of positional arguments.
//   InputError (1), subject the option: a value of the right form that the option does not
//     accept: "--threads: must be in [0, 1024], got 2000", "--step: must be a positive number,
//     got -1", "--device: expected gpu or cpu, got 'gpx' (did you mean gpu?)", a list with an
//     empty, repeated or unaccepted item.
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace cylacc {

enum class OptionType {
    flag,     // takes no value
    text,     // any text: a path, a name, a specification the tool parses itself
    integer,  // a decimal integer within [min, max]
    number,   // a finite number of the sign `sign` asks for
    choice,   // one of `choices`
    list,     // comma-separated items of type `item`, or one of `words` instead of a list
};

enum class NumberSign { any, non_negative, positive };

// Threads options accept 0 (all hardware threads) up to this many.
inline constexpr long long kMaxThreads = 1024;

struct OptionSpec {
    std::string_view name;        // "--output"; every option has a long name
    std::string value_name{};     // "FILE.cylacc"; empty for a flag; a choice's is "gpu|cpu"
    std::string_view help = {};   // one or two sentences; accepted values and default are added
    OptionType type = OptionType::flag;
    std::string_view alias = {};  // "-o": the same option by another name
    long long min = std::numeric_limits<long long>::min();  // integer
    long long max = std::numeric_limits<long long>::max();
    NumberSign sign = NumberSign::any;        // number, and list items of type number
    std::vector<std::string_view> choices{};  // choice, and list items of type choice
    OptionType item = OptionType::text;       // list: text, number or choice
    std::vector<std::string_view> words{};    // list: whole values in place of a list ("all")
    bool distinct = false;                    // list: no item twice
    bool repeatable = false;                  // given several times, every value counts
    // The value when the option is not given, as the parser reads it; set from a typed value
    // by with_default.
    std::optional<std::string> default_value{};
    // A default that depends on the input ("the archive's first"): shown in the help only; the
    // tool decides it when has() is false.
    std::string_view default_text = {};

    OptionSpec with_alias(std::string_view short_name) const;
    template <class T>
    OptionSpec with_default(const T& value) const;
    OptionSpec with_default_text(std::string_view text) const;
    OptionSpec with_words(std::vector<std::string_view> whole_values) const;
    OptionSpec with_distinct_items() const;
    OptionSpec with_repeats() const;
};

// The option table's entries, one constructor per type.
namespace option {
OptionSpec flag(std::string_view name, std::string_view help);
OptionSpec text(std::string_view name, std::string_view value_name, std::string_view help);
OptionSpec integer(std::string_view name, std::string_view value_name, std::string_view help, long long min,
                   long long max = std::numeric_limits<long long>::max());
OptionSpec number(std::string_view name, std::string_view value_name, std::string_view help,
                  NumberSign sign = NumberSign::any);
OptionSpec choice(std::string_view name, std::string_view help, std::vector<std::string_view> choices);
OptionSpec text_list(std::string_view name, std::string_view value_name, std::string_view help);
OptionSpec number_list(std::string_view name, std::string_view value_name, std::string_view help, NumberSign sign);
OptionSpec choice_list(std::string_view name, std::string_view value_name, std::string_view help,
                       std::vector<std::string_view> choices);
// --threads N, N in [0, kMaxThreads], 0 meaning all hardware threads.
OptionSpec threads(std::string_view help, unsigned default_threads);
}  // namespace option

// The names of an enumeration's values, in the order of `values`, for a choice's `choices`:
// choice_names(kAllStructures, structure_name).
template <class Values, class NameOf>
std::vector<std::string_view> choice_names(const Values& values, NameOf name_of) {
    std::vector<std::string_view> names;
    for (const auto& v : values) names.emplace_back(name_of(v));
    return names;
}

// The value of `values` that `name` names: the inverse of choice_names for a value the option
// has accepted (std::logic_error for any other name).
template <class Values, class NameOf>
auto named_value(std::string_view name, const Values& values, NameOf name_of) {
    for (const auto& v : values)
        if (name == name_of(v)) return v;
    throw std::logic_error("no value is named '" + std::string(name) + "'");
}

// The text a typed default is stored and shown as: integers in decimal, numbers in the
// shortest form that reads back to the same double (0.0625, 4, 1e-05).
std::string option_value_text(long long value);
std::string option_value_text(double value);

template <class T>
OptionSpec OptionSpec::with_default(const T& value) const {
    static_assert(!std::is_same_v<T, bool>, "a flag's default is that it is not given");
    OptionSpec o = *this;
    if constexpr (std::is_integral_v<T> || std::is_enum_v<T>) o.default_value = option_value_text(static_cast<long long>(value));
    else if constexpr (std::is_floating_point_v<T>) o.default_value = option_value_text(static_cast<double>(value));
    else o.default_value = std::string(value);
    return o;
}

struct ToolSpec {
    std::string_view name;         // "cylacc-bake"
    std::string_view summary;      // one line
    std::string_view usage;        // "INPUT [options]"
    std::string_view description;  // paragraphs shown after the usage line: what, how, examples
    std::vector<OptionSpec> options;
    std::size_t min_positionals = 0;
    std::size_t max_positionals = 0;
};

// The options of one command line, checked against their table. Every accessor takes an
// option's name or alias; the typed ones return the value given or else the table's default,
// and it is a programming error (std::logic_error) to ask for a value an option has neither of,
// or for a name the table does not hold.
class ParsedArgs {
public:
    bool has(std::string_view option) const;
    const std::vector<std::string>& positionals() const { return positionals_; }

    std::string text(std::string_view option) const;
    // As T, which must hold every value the table's range allows (std::logic_error otherwise).
    template <class T = long long>
    T integer(std::string_view option) const {
        const long long v = integer_value(option);
        if (!std::in_range<T>(v)) throw std::logic_error(std::string(option) + ": a value the table accepts does not fit the type read");
        return static_cast<T>(v);
    }
    double number(std::string_view option) const;
    // A list's items (a whole-value word such as "all" is the one item).
    std::vector<std::string> list(std::string_view option) const;
    std::vector<double> numbers(std::string_view option) const;
    // Every value of a repeatable option, in the order given.
    std::vector<std::string> all(std::string_view option) const;

    // The raw text of an option that was given, or `fallback`.
    std::string value(std::string_view option, std::string fallback = {}) const;
    std::optional<std::string> optional_value(std::string_view option) const;
    // The raw text read as a number, whatever the option's type, or `fallback` when it was not
    // given; UsageError naming the option on malformed text.
    double number(std::string_view option, double fallback) const;
    long long integer(std::string_view option, long long fallback) const;

private:
    friend ParsedArgs parse_command_line(const ToolSpec&, const std::vector<std::string>&);
    const OptionSpec& spec(std::string_view option) const;
    long long integer_value(std::string_view option) const;
    // The value given last, else the default; nullopt when there is neither.
    std::optional<std::string> given_or_default(const OptionSpec& spec) const;
    std::string required(std::string_view option, OptionType type) const;

    std::vector<OptionSpec> options_;
    std::map<std::string, std::vector<std::string>, std::less<>> values_;  // by long name
    std::vector<std::string> positionals_;
};

// Parses arguments (argv[1..]). --help and --version are handled by run_tool before this.
// Throws UsageError and InputError as listed at the top of this file, and std::logic_error
// when a default of the table is not a value its option accepts.
ParsedArgs parse_command_line(const ToolSpec& spec, const std::vector<std::string>& args);

std::string format_help(const ToolSpec& spec);

// The shared main(): prints help or version, parses, runs `body`, and maps exceptions to the
// named exit codes of format/common/exit_status.h with one line on stderr:
//   cylacc-bake: error: mesh.vtu: cell 12 refers to vertex 99, but the mesh has 50 vertices
int run_tool(const ToolSpec& spec, int argc, char** argv, const std::function<int(const ParsedArgs&)>& body);

}  // namespace cylacc
