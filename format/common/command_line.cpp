#include "format/common/command_line.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <new>
#include <sstream>
#include <stdexcept>

#include "format/common/error.h"
#include "format/common/exit_status.h"
#include "format/common/version.h"

namespace cylacc {
namespace {

const OptionSpec kHelpOption = option::flag("--help", "Show this help and exit.").with_alias("-h");
const OptionSpec kVersionOption = option::flag("--version", "Show the cylacc version and exit.");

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

// " (did you mean X?)" for the candidate nearest to `word`, or nothing. Beyond three edits, or
// when the edits are half the word ("fpga" is not a misspelt "gpu"), a suggestion is noise.
template <class Candidates, class NameOf>
std::string suggestion(std::string_view word, const Candidates& candidates, NameOf name_of) {
    std::string_view best;
    std::size_t best_distance = 4;
    for (const auto& c : candidates) {
        const std::size_t d = edit_distance(word, name_of(c));
        if (d < best_distance && 2 * d < word.size()) best_distance = d, best = name_of(c);
    }
    return best.empty() ? std::string() : " (did you mean " + std::string(best) + "?)";
}

const OptionSpec* find_option(const std::vector<OptionSpec>& options, std::string_view name) {
    for (const OptionSpec& o : options)
        if (o.name == name || (!o.alias.empty() && o.alias == name)) return &o;
    return nullptr;
}

// "a", "a or b", "a, b or c".
std::string alternatives(const std::vector<std::string_view>& words) {
    std::string text;
    for (std::size_t i = 0; i < words.size(); ++i) {
        if (i) text += i + 1 == words.size() ? " or " : ", ";
        text += words[i];
    }
    return text;
}

std::vector<std::string> split_items(const std::string& text) {
    std::vector<std::string> items;
    std::size_t begin = 0;
    while (true) {
        const std::size_t comma = text.find(',', begin);
        items.push_back(text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
        if (comma == std::string::npos) return items;
        begin = comma + 1;
    }
}

bool is_one_of(std::string_view word, const std::vector<std::string_view>& words) {
    return std::find(words.begin(), words.end(), word) != words.end();
}

// Reads the whole of `text` as a number; nullopt when it is not one.
std::optional<double> read_number(const std::string& text) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size()) return std::nullopt;
    return v;
}

long long read_integer(std::string_view option, const std::string& text) {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size())
        throw UsageError(std::string(option) + " expects an integer, got '" + text + "'");
    if (errno == ERANGE) throw InputError(std::string(option), "the integer " + text + " is out of range");
    return v;
}

double read_number_or_throw(std::string_view option, const std::string& text) {
    const std::optional<double> v = read_number(text);
    if (!v) throw UsageError(std::string(option) + " expects a number, got '" + text + "'");
    return *v;
}

// What a number of each NumberSign must be, in the order of the enumeration.
constexpr std::string_view kSignWords[] = {"a finite number", "a finite number >= 0", "a positive number"};

std::string_view sign_words(NumberSign sign) { return kSignWords[static_cast<std::size_t>(sign)]; }

bool has_sign(double v, NumberSign sign) {
    if (!std::isfinite(v)) return false;
    return sign == NumberSign::any || (sign == NumberSign::non_negative ? v >= 0 : v > 0);
}

std::string integer_range(const OptionSpec& o) {
    if (o.max == std::numeric_limits<long long>::max()) return ">= " + option_value_text(o.min);
    return "in [" + option_value_text(o.min) + ", " + option_value_text(o.max) + "]";
}

void check_integer(const OptionSpec& o, const std::string& text) {
    const long long v = read_integer(o.name, text);
    if (v < o.min || v > o.max) throw InputError(std::string(o.name), "must be " + integer_range(o) + ", got " + text);
}

void check_number(const OptionSpec& o, const std::string& text) {
    if (!has_sign(read_number_or_throw(o.name, text), o.sign))
        throw InputError(std::string(o.name), "must be " + std::string(sign_words(o.sign)) + ", got " + text);
}

std::string choice_hint(std::string_view word, const std::vector<std::string_view>& choices) {
    return suggestion(word, choices, [](std::string_view c) { return c; });
}

void check_choice(const OptionSpec& o, const std::string& text) {
    if (is_one_of(text, o.choices)) return;
    throw InputError(std::string(o.name),
                     "expected " + alternatives(o.choices) + ", got '" + text + "'" + choice_hint(text, o.choices));
}

// What a list must be, for its errors and its help: "a comma-separated list of cart-grid,
// cyl-grid, cart-bvh, cyl-bvh, or all".
std::string list_wanted(const OptionSpec& o) {
    std::string wanted = "a comma-separated list of ";
    if (o.item == OptionType::choice) {
        for (std::size_t i = 0; i < o.choices.size(); ++i) wanted.append(i ? ", " : "").append(o.choices[i]);
    } else if (o.item == OptionType::number) {
        wanted += o.sign == NumberSign::positive ? "positive numbers" : o.sign == NumberSign::non_negative ? "numbers >= 0" : "numbers";
    } else {
        wanted += "names";
    }
    if (!o.words.empty()) wanted += ", or " + alternatives(o.words);
    return wanted;
}

bool list_item_accepted(const OptionSpec& o, const std::string& item) {
    if (o.item == OptionType::choice) return is_one_of(item, o.choices);
    if (o.item == OptionType::number) {
        const std::optional<double> v = read_number(item);
        return v && has_sign(*v, o.sign);
    }
    return true;
}

void check_list(const OptionSpec& o, const std::string& text) {
    if (is_one_of(text, o.words)) return;
    const std::string option(o.name);
    const std::vector<std::string> items = split_items(text);
    for (const std::string& item : items) {
        if (item.empty())
            throw InputError(option, "expected a comma-separated list without empty items, got '" + text + "'");
        if (!list_item_accepted(o, item)) {
            const std::string hint = o.item == OptionType::choice ? choice_hint(item, o.choices) : "";
            throw InputError(option, "expected " + list_wanted(o) + ", got '" + item + "'" + hint);
        }
        if (o.distinct && std::count(items.begin(), items.end(), item) > 1)
            throw InputError(option, "'" + item + "' is listed twice");
    }
}

// Throws as the top of command_line.h lists when `o` does not accept `text`.
void check_value(const OptionSpec& o, const std::string& text) {
    switch (o.type) {
    case OptionType::flag:
    case OptionType::text: return;
    case OptionType::integer: return check_integer(o, text);
    case OptionType::number: return check_number(o, text);
    case OptionType::choice: return check_choice(o, text);
    case OptionType::list: return check_list(o, text);
    }
}

// A table whose default its own option refuses is a bug of the tool, not of the user.
void check_defaults(const ToolSpec& spec) {
    for (const OptionSpec& o : spec.options) {
        if (!o.default_value) continue;
        try {
            check_value(o, *o.default_value);
        } catch (const std::exception& e) {
            throw std::logic_error(std::string(spec.name) + ": the default of " + std::string(o.name) +
                                   " is not a value it accepts: " + e.what());
        }
    }
}

std::string capitalized(std::string text) {
    if (!text.empty()) text[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
    return text;
}

// What the help says a value must be, beyond the option's own help text.
std::string accepted_values(const OptionSpec& o) {
    switch (o.type) {
    case OptionType::flag:
    case OptionType::text:
    case OptionType::choice: return {};
    case OptionType::integer:
        if (o.min == std::numeric_limits<long long>::min() && o.max == std::numeric_limits<long long>::max()) return "An integer.";
        return "An integer " + integer_range(o) + ".";
    case OptionType::number: return capitalized(std::string(sign_words(o.sign))) + ".";
    case OptionType::list: return capitalized(list_wanted(o)) + (o.distinct ? "; no item twice." : ".");
    }
    return {};
}

void print_option(std::ostream& out, const OptionSpec& o) {
    std::string left("  ");
    if (!o.alias.empty()) left.append(o.alias).append(", ");
    left += o.name;
    if (!o.value_name.empty()) left.append(" ").append(o.value_name);
    out << left;
    if (left.size() < 28) out << std::string(28 - left.size(), ' ');
    else out << "\n" << std::string(28, ' ');
    out << o.help;
    if (const std::string accepted = accepted_values(o); !accepted.empty()) out << ' ' << accepted;
    if (o.default_value) out << " [default: " << *o.default_value << "]";
    else if (!o.default_text.empty()) out << " [default: " << o.default_text << "]";
    out << "\n";
}

}  // namespace

std::string option_value_text(long long value) { return std::to_string(value); }

std::string option_value_text(double value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

OptionSpec OptionSpec::with_alias(std::string_view short_name) const {
    OptionSpec o = *this;
    o.alias = short_name;
    return o;
}

OptionSpec OptionSpec::with_default_text(std::string_view text) const {
    OptionSpec o = *this;
    o.default_text = text;
    return o;
}

OptionSpec OptionSpec::with_words(std::vector<std::string_view> whole_values) const {
    OptionSpec o = *this;
    o.words = std::move(whole_values);
    return o;
}

OptionSpec OptionSpec::with_distinct_items() const {
    OptionSpec o = *this;
    o.distinct = true;
    return o;
}

OptionSpec OptionSpec::with_repeats() const {
    OptionSpec o = *this;
    o.repeatable = true;
    return o;
}

namespace option {

OptionSpec flag(std::string_view name, std::string_view help) {
    return {.name = name, .value_name = {}, .help = help, .type = OptionType::flag};
}

OptionSpec text(std::string_view name, std::string_view value_name, std::string_view help) {
    return {.name = name, .value_name = std::string(value_name), .help = help, .type = OptionType::text};
}

OptionSpec integer(std::string_view name, std::string_view value_name, std::string_view help, long long min, long long max) {
    return {.name = name, .value_name = std::string(value_name), .help = help, .type = OptionType::integer, .min = min, .max = max};
}

OptionSpec number(std::string_view name, std::string_view value_name, std::string_view help, NumberSign sign) {
    return {.name = name, .value_name = std::string(value_name), .help = help, .type = OptionType::number, .sign = sign};
}

OptionSpec choice(std::string_view name, std::string_view help, std::vector<std::string_view> choices) {
    std::string value_name;
    for (std::string_view c : choices) value_name.append(value_name.empty() ? "" : "|").append(c);
    return {.name = name, .value_name = value_name, .help = help, .type = OptionType::choice, .choices = std::move(choices)};
}

OptionSpec text_list(std::string_view name, std::string_view value_name, std::string_view help) {
    return {.name = name, .value_name = std::string(value_name), .help = help, .type = OptionType::list};
}

OptionSpec number_list(std::string_view name, std::string_view value_name, std::string_view help, NumberSign sign) {
    OptionSpec o = text_list(name, value_name, help);
    o.item = OptionType::number;
    o.sign = sign;
    return o;
}

OptionSpec choice_list(std::string_view name, std::string_view value_name, std::string_view help,
                       std::vector<std::string_view> choices) {
    OptionSpec o = text_list(name, value_name, help);
    o.item = OptionType::choice;
    o.choices = std::move(choices);
    return o;
}

OptionSpec threads(std::string_view help, unsigned default_threads) {
    return integer("--threads", "N", help, 0, kMaxThreads).with_default(default_threads);
}

}  // namespace option

const OptionSpec& ParsedArgs::spec(std::string_view option) const {
    const OptionSpec* o = find_option(options_, option);
    if (!o) throw std::logic_error("the option table has no " + std::string(option));
    return *o;
}

bool ParsedArgs::has(std::string_view option) const { return values_.count(spec(option).name) != 0; }

std::optional<std::string> ParsedArgs::given_or_default(const OptionSpec& o) const {
    if (const auto it = values_.find(o.name); it != values_.end()) return it->second.back();
    return o.default_value;
}

std::string ParsedArgs::required(std::string_view option, OptionType type) const {
    const OptionSpec& o = spec(option);
    if (o.type != type) throw std::logic_error(std::string(option) + " is not of the type its accessor reads");
    std::optional<std::string> text = given_or_default(o);
    if (!text) throw std::logic_error(std::string(option) + " was not given and has no default");
    return *text;
}

std::string ParsedArgs::text(std::string_view option) const {
    const OptionType type = spec(option).type;
    if (type == OptionType::integer || type == OptionType::number || type == OptionType::flag)
        throw std::logic_error(std::string(option) + " is not read as text");
    return required(option, type);
}

long long ParsedArgs::integer_value(std::string_view option) const {
    return read_integer(option, required(option, OptionType::integer));
}

double ParsedArgs::number(std::string_view option) const {
    return read_number_or_throw(option, required(option, OptionType::number));
}

std::vector<std::string> ParsedArgs::list(std::string_view option) const {
    return split_items(required(option, OptionType::list));
}

std::vector<double> ParsedArgs::numbers(std::string_view option) const {
    std::vector<double> values;
    for (const std::string& item : list(option)) values.push_back(read_number_or_throw(option, item));
    return values;
}

std::vector<std::string> ParsedArgs::all(std::string_view option) const {
    const OptionSpec& o = spec(option);
    if (const auto it = values_.find(o.name); it != values_.end()) return it->second;
    if (o.default_value) return {*o.default_value};
    return {};
}

std::optional<std::string> ParsedArgs::optional_value(std::string_view option) const {
    const OptionSpec* o = find_option(options_, option);
    const auto it = values_.find(o ? o->name : option);
    if (it == values_.end()) return std::nullopt;
    return it->second.back();
}

std::string ParsedArgs::value(std::string_view option, std::string fallback) const {
    return optional_value(option).value_or(std::move(fallback));
}

double ParsedArgs::number(std::string_view option, double fallback) const {
    const auto text = optional_value(option);
    return text ? read_number_or_throw(option, *text) : fallback;
}

long long ParsedArgs::integer(std::string_view option, long long fallback) const {
    const auto text = optional_value(option);
    return text ? read_integer(option, *text) : fallback;
}

ParsedArgs parse_command_line(const ToolSpec& spec, const std::vector<std::string>& args) {
    check_defaults(spec);
    ParsedArgs parsed;
    parsed.options_ = spec.options;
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
        const OptionSpec* option = find_option(spec.options, name);
        if (!option)
            throw UsageError("unknown option " + name +
                             suggestion(name, spec.options, [](const OptionSpec& o) { return o.name; }));
        std::string value;
        if (option->type == OptionType::flag) {
            if (eq != std::string::npos) throw UsageError(name + " takes no value");
        } else if (eq != std::string::npos) {
            value = arg.substr(eq + 1);
        } else if (i + 1 < args.size()) {
            value = args[++i];
        } else {
            throw UsageError(name + " needs a value (" + option->value_name + ")");
        }
        check_value(*option, value);
        std::vector<std::string>& values = parsed.values_[std::string(option->name)];
        if (!option->repeatable) values.clear();  // the last one given counts
        values.push_back(std::move(value));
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
    for (const OptionSpec& o : spec.options) print_option(out, o);
    print_option(out, kHelpOption);
    print_option(out, kVersionOption);
    out << "\nExit status: 0 success, 1 failure (bad input, failed check), 2 wrong command line.\n";
    return out.str();
}

int run_tool(const ToolSpec& spec, int argc, char** argv, const std::function<int(const ParsedArgs&)>& body) {
    const std::vector<std::string> args(argv + 1, argv + argc);
    for (const std::string& a : args) {
        if (a == "--") break;
        if (a == kHelpOption.name || a == kHelpOption.alias) {
            std::cout << format_help(spec);
            return kExitOk;
        }
        if (a == kVersionOption.name) {
            std::cout << spec.name << " " << version() << "\n";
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
