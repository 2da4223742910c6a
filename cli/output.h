#pragma once
/// @file
/// What every command does the same way with its outputs and its numeric options:
///  - output paths (`--json FILE|-`, `--report FILE.html` and the FILE.md beside it, `report -o`)
///    are checked before any computation, so that a long search is not lost to a typo in a
///    directory name (bounds::OutputError, exit 73, names the option and the path);
///  - `--json -` sends the document to stdout, and the readable text then goes to stderr
///    (TextStream), so that stdout parses as JSON;
///  - numeric options are validated when the command line is parsed, by the validators below:
///    CLI11 puts the option's own name in front of the message, and main exits 64.

#include <CLI/CLI.hpp>
#include <limits>
#include <ostream>
#include <string>

namespace fbv::cli {

/// The largest value of an int option (counts of runs, samples).
inline constexpr long long kMaxIntOption = std::numeric_limits<int>::max();
/// The most worker threads an option may ask for.
inline constexpr long long kMaxThreads = 1024;

/// Throws bounds::OutputError "OPTION: cannot create PATH: REASON" unless a file can be created
/// (or overwritten) at `path`: its directory exists and is writable, and an existing `path` is a
/// writable regular file. Creates nothing. "-" (stdout) passes when `stdout_allowed` and is a
/// bounds::UsageError otherwise; so is an empty path.
void CheckWritable(const std::string& option, const std::string& path, bool stdout_allowed);

/// The outputs of a command, checked before it computes anything: `json_path` ("" for none,
/// "-" for stdout) and `report_path` ("" for none; the HTML file, with the Markdown summary
/// reports::MarkdownPathFor(report_path) beside it). Each must be writable (CheckWritable, exit
/// 73), and no two of them, nor `input_path` (a file the command reads, when given), may be the
/// same file (bounds::UsageError, exit 64): one would overwrite the other.
void CheckOutputPaths(const std::string& json_option, const std::string& json_path,
                      const std::string& report_option, const std::string& report_path,
                      const std::string& input_path = "");

/// Where a command prints its readable text: std::cerr when the JSON document goes to stdout
/// (`json_path` is "-"), std::cout otherwise.
std::ostream& TextStream(const std::string& json_path);

/// Validators for numeric options, given as ->check(...). Each accepts a finite number in
/// strtod syntax ("inf", "nan" and overflowing decimals are refused) in the stated range.
CLI::Validator PositiveNumber();     ///< finite, > 0
CLI::Validator NonNegativeNumber();  ///< finite, >= 0
/// Finite, lower < value < upper.
CLI::Validator NumberBetween(double lower, double upper);
/// A decimal integer (digits, optional leading '-') in [lower, upper].
CLI::Validator IntegerBetween(long long lower, long long upper);
/// A decimal integer in [0, 2^64 - 1] (seeds: "-1" is refused, not wrapped around).
CLI::Validator UnsignedInteger();

/// The one spelling of the thread option on every command: `--threads N`, N in [1, kMaxThreads],
/// stored in `*threads` (left unchanged when absent, so the caller's value is the default).
/// `meaning` completes the help text, e.g. "default: all cores" or "accepted for uniformity;
/// this command runs on one thread".
CLI::Option* AddThreadsOption(CLI::App* sub, int* threads, const std::string& meaning);

/// The radius options `--S` and `--s`, typed the same way on every command: a positive finite
/// decimal, kept as typed in `*text` (the command encloses it or takes its nearest double).
CLI::Option* AddRadiusOption(CLI::App* sub, const std::string& name, std::string* text, const std::string& help);

/// The nearest double of a decimal that a validator of this file accepted (0 for "").
double NearestOf(const std::string& text);

/// "Try 'bounds-check SUB --help'." for the subcommand of `app` that the command line names
/// (its first argument that is a subcommand's name), else "Try 'bounds-check --help'.": what a
/// parse error or usage error should point to.
std::string HelpHint(const CLI::App& app, int argc, const char* const* argv);

}  // namespace fbv::cli
