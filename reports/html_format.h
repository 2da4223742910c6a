#pragma once
/// @file
/// Text helpers shared by the HTML, SVG and Markdown renderers: escaping, safe lookups in a
/// result document, and number formatting.
///
/// Rules the renderers rely on:
///  - every string taken from the JSON goes through EscapeHtml (HTML and SVG) or
///    EscapeMarkdown before it is written;
///  - a missing key is never an error: lookups return nullptr / nullopt and the caller renders
///    nothing, or "—" where a table cell would otherwise be empty;
///  - no number is invented: a value is printed only when the document carries it;
///  - certified numbers are printed rounded outward (bounds/float_io.h): an enclosure [lo, hi]
///    with lo rounded down and hi rounded up, an upper bound rounded up, a lower bound rounded
///    down, an admissible upper limit (ē ≤ …, δ ≤ …) rounded down. Numbers that are not bounds
///    (sample points, simulation statistics, times) are printed to nearest with FormatApprox.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fbv::reports {

/// Significant digits of the numbers shown to people (the JSON keeps the exact values).
inline constexpr int kShownDigits = 6;

/// Escapes & < > " ' for HTML text and attribute values (also valid for SVG/XML).
std::string EscapeHtml(std::string_view text);

/// Escapes text for Markdown: backslash-escapes \ ` * _ [ ] # | and writes < > & as entities;
/// newlines become spaces (so the text can sit in a table cell).
std::string EscapeMarkdown(std::string_view text);

/// The value at a dotted path ("quantities.wbar.lo"), or nullptr when any step is missing or
/// is not an object. Never throws.
const nlohmann::json* Find(const nlohmann::json& doc, std::string_view dotted_path);

/// The number at `path`, or nullopt when it is missing or not a number.
std::optional<double> FindNumber(const nlohmann::json& doc, std::string_view dotted_path);

/// The string at `path`, or nullopt when it is missing or not a string.
std::optional<std::string> FindString(const nlohmann::json& doc, std::string_view dotted_path);

/// A JSON number as double; strings "inf", "+inf", "infinity", "-inf", "nan" (any case) map to the
/// corresponding special values, since JSON cannot hold them; nullopt for anything else.
std::optional<double> AsNumber(const nlohmann::json& value);

/// True for an interval object {"lo": ..., "hi": ...} (exactly those two keys), the form the
/// result documents use for enclosures of inputs and bounds; null ends stand for non-finite values.
bool IsEnclosure(const nlohmann::json& value);

/// The ends of an interval object (nullopt for a null or non-numeric end).
std::pair<std::optional<double>, std::optional<double>> EnclosureEnds(const nlohmann::json& value);

/// What a number at DBL_MAX or +inf that limits nothing prints as (admissible upper limits,
/// budgets): never "1.79769e+308".
inline constexpr const char* kNoLimit = "no limit";

/// True for DBL_MAX and +inf: the values that stand for "no limit".
bool IsNoLimit(double x);

/// A number rounded to nearest with `digits` significant digits (not a bound). DBL_MAX (the
/// sentinel of an absent limit) prints as kNoLimit.
std::string FormatApprox(double x, int digits = kShownDigits);

/// The shortest decimal that reads back to x exactly (for tooltips and lossless tables).
std::string FormatLossless(double x);

/// A JSON scalar for people: numbers via FormatApprox, strings as they are, true/false,
/// "—" for null; arrays of scalars as "(a, b, c)"; interval objects as FormatEnclosure, or as
/// the single exact number when lo == hi; other objects as compact JSON. Not escaped.
std::string FormatScalar(const nlohmann::json& value);

/// Which way a printed number may be rounded so that the printed statement still holds.
enum class Rounding {
  kNearest,  ///< not a bound
  kDown,     ///< a lower bound, or an admissible upper limit (every p ≤ limit is admissible)
  kUp,       ///< an upper bound, or an admissible lower limit
};

/// x printed with kShownDigits in the given direction ("inf", "-inf", "nan" for specials).
/// DBL_MAX and +inf print as kNoLimit unless rounded up (an upper bound: "inf").
std::string FormatRounded(double x, Rounding rounding);

/// "[lo, hi]" with lo rounded down and hi rounded up; a missing (non-finite) end prints as "?",
/// an end at +-DBL_MAX or +-inf as "inf" / "-inf".
std::string FormatEnclosure(std::optional<double> lo, std::optional<double> hi);

/// Exactly `digits` significant digits in the given direction, trailing zeros kept, so that a
/// column of a table reads evenly ("0.2500", "0.008100", "1.400e+09"); kNoLimit as FormatRounded.
std::string FormatSignificant(double x, int digits, Rounding rounding);

/// `number` (a decimal as printed by the functions here) padded with zeros to `digits`
/// significant digits; returned unchanged when it has as many or more, or is not a decimal.
std::string PadSignificant(const std::string& number, int digits);

/// An input as the user typed it: for the tight enclosure [lo, hi] of a decimal (at most two
/// doubles apart) the shortest decimal inside it ("0.8", not [0.799999, 0.800001]); the double
/// itself when lo == hi; FormatEnclosure otherwise. For inputs only: a computed enclosure one
/// ulp wide is not the number that a short decimal inside it names.
std::string FormatTyped(double lo, double hi);

/// "a, b, c" of the numbers in a JSON array (FormatApprox; non-numbers via FormatScalar).
std::string FormatVector(const nlohmann::json& array);

/// An input box from a JSON array of [lo, hi] pairs (or {lo, hi} objects): "[-1, 1] × [-1, 1]".
/// Other values via FormatScalar.
std::string FormatBox(const nlohmann::json& box);

/// Euclidean norm of a JSON array of numbers; nullopt if it is not such an array.
std::optional<double> VectorNorm(const nlohmann::json& array);

}  // namespace fbv::reports
