#pragma once
// The command-line conventions every robogame program shares, on CLI11:
// - `--help` (and `-h`) prints the help of the command it follows on stdout and exits 0; `--version`,
//   where a program has one, prints "NAME VERSION" and exits 0;
// - a usage error prints one line on stderr, "PROGRAM [SUBCOMMAND]: what is wrong", naming the option, and
//   exits 2 (process::kExitUsage);
// - numbers are read whole (no trailing text), finite and inside their documented range: inf, nan and
//   1e308 are refused where they would overflow a duration.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace robogame::cli {

inline constexpr int kExitUsage = 2;

// Gives app the project's help flag and, when version is not empty, a `--version` flag printing
// "name version". An option given twice keeps the last value; call before adding options and subcommands
// (they take it at creation) and mark repeatable options
// ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll).
void configure(CLI::App& app, const std::string& version = {});

// Parses argv into app. Returns nullopt when the program should run, otherwise the exit code to return
// now: 0 after --help or --version (printed on stdout), 2 after a usage error (one line on stderr).
std::optional<int> parse(CLI::App& app, int argc, const char* const* argv);

// The same on args (the words after the program's name) for a caller that reports errors itself: on a
// usage error error is set to the one line (without a newline) and 2 is returned.
std::optional<int> parse_args(CLI::App& app, const std::vector<std::string>& args, std::string& error);

// The one line of a usage error: "robogame-tool track: --scans is required". Returns it (no newline).
std::string usage_error_line(const CLI::App& app, const CLI::Error& error);

// A number inside [min, max], or (min, max] when min_open is set: finite, read whole. what names the
// quantity in the message ("a number of seconds"). Returns the validator.
CLI::Validator number_in(double min, double max, const std::string& what, bool min_open = false);

// An integer in [min, max], decimal digits only (no 0x; "010" is ten), read whole. Returns the validator;
// attach it with ->transform(), not ->check(): it rewrites the value as plain decimal, since CLI11 alone
// would read "010" as octal and "0x10" as hex.
CLI::Validator integer_in(std::int64_t min, std::int64_t max);

// One of the words in choices, named in the refusal: "'loud' is not one of trace, debug, info". Returns
// the validator.
CLI::Validator one_of(const std::vector<std::string>& choices);

// A non-negative integer up to 2^64 - 1, decimal digits only; attach with ->transform() as integer_in.
CLI::Validator unsigned_integer();

}  // namespace robogame::cli
