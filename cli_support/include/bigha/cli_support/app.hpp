#pragma once
// What every command line of the project shares: CLI11 (libcli11-dev) parsing that prints --help and
// --version on stdout with exit status 0 and a one-line error with the usage status otherwise, and
// validators whose messages name the unit (CLI11's own say "not in range 0.000000 to 1.79e308").
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace bigha::cli_support {

// "0.1.0 (git 7e8e478abcd1)": the project version and the commit the binary was built from.
std::string version_text();

// What every program has: --version (printing `<name> <version_text()>`), and an option given twice
// takes its last value (scripts and tests append overrides: `--domain-id 0 ... --domain-id 7`). Call it
// before adding options and subcommands, which inherit it.
void set_common_options(CLI::App& app);

// Parses argv. Returns std::nullopt when the program should go on; otherwise the status to exit with:
// 0 after --help or --version (printed on stdout), `usage_status` after a mistake, which is handed to
// `report` as "--flag: what is wrong" (default: "<app name>: <message>" on stderr, one line).
std::optional<int> parse(CLI::App& app, int argc, char** argv, int usage_status = 2,
                         const std::function<void(const std::string&)>& report = {});
// The same for words already split off (argv[0] excluded).
std::optional<int> parse(CLI::App& app, std::vector<std::string> words, int usage_status = 2,
                         const std::function<void(const std::string&)>& report = {});

// Validators. `unit` is what the number is, plural: "seconds", "metres per cell".
CLI::Validator positive(const std::string& unit);      // a finite number > 0
CLI::Validator non_negative(const std::string& unit);  // a finite number >= 0
CLI::Validator count(const std::string& what, uint64_t min = 0);  // an integer >= min
// A comma-separated list of `min_values`..`max_values` finite numbers, e.g. "x,y,theta" (`format`
// names the fields and their units in the message); `non_negative` refuses values below 0.
CLI::Validator number_list(std::size_t min_values, std::size_t max_values, const std::string& format,
                           bool non_negative = false);
// One of the listed words, naming them all when the value is none of them.
CLI::Validator one_of(const std::vector<std::string>& words);
// A comma-separated list of at least one of the listed words.
CLI::Validator list_of(const std::vector<std::string>& words);
// Any text but the empty one (an empty --security would silently mean plain mode); `what` says what is needed.
CLI::Validator non_empty(const std::string& what);
// A DDS domain id, 0..232.
CLI::Validator domain_id();

// The numbers of a list that number_list() accepted.
std::vector<double> numbers(const std::string& list);

}  // namespace bigha::cli_support
