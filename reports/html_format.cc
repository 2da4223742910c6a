#include "reports/html_format.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

#include "bounds/float_io.h"

namespace fbv::reports {

using nlohmann::json;

std::string EscapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string EscapeMarkdown(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '\\': case '`': case '*': case '_': case '[': case ']': case '#': case '|':
        out += '\\';
        out += c;
        break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '\n': case '\r': out += ' '; break;
      default: out += c;
    }
  }
  return out;
}

const json* Find(const json& doc, std::string_view dotted_path) {
  const json* node = &doc;
  while (!dotted_path.empty()) {
    const auto dot = dotted_path.find('.');
    const std::string key(dotted_path.substr(0, dot));
    if (!node->is_object()) return nullptr;
    const auto it = node->find(key);
    if (it == node->end()) return nullptr;
    node = &*it;
    dotted_path = dot == std::string_view::npos ? std::string_view{} : dotted_path.substr(dot + 1);
  }
  return node;
}

std::optional<double> AsNumber(const json& value) {
  if (value.is_number()) return value.get<double>();
  if (!value.is_string()) return std::nullopt;
  std::string s = value.get<std::string>();
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  if (s == "inf" || s == "+inf" || s == "infinity" || s == "+infinity") {
    return std::numeric_limits<double>::infinity();
  }
  if (s == "-inf" || s == "-infinity") return -std::numeric_limits<double>::infinity();
  if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  return std::nullopt;
}

std::optional<double> FindNumber(const json& doc, std::string_view dotted_path) {
  const json* v = Find(doc, dotted_path);
  return v ? AsNumber(*v) : std::nullopt;
}

std::optional<std::string> FindString(const json& doc, std::string_view dotted_path) {
  const json* v = Find(doc, dotted_path);
  if (v == nullptr || !v->is_string()) return std::nullopt;
  return v->get<std::string>();
}

namespace {
std::string Special(double x) {
  if (std::isnan(x)) return "nan";
  return x > 0 ? "inf" : "-inf";
}
}  // namespace

bool IsNoLimit(double x) { return x >= std::numeric_limits<double>::max(); }

std::string FormatApprox(double x, int digits) {
  if (IsNoLimit(x) && std::isfinite(x)) return kNoLimit;  // DBL_MAX: a "no limit" sentinel
  if (!std::isfinite(x)) return Special(x);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", std::clamp(digits, 1, 17), x);
  std::string s = buffer;
  return s == "-0" ? "0" : s;
}

std::string FormatLossless(double x) {
  if (!std::isfinite(x)) return Special(x);
  return bounds::FormatExact(x);
}

std::string FormatRounded(double x, Rounding rounding) {
  // An admissible upper limit (or a value) at DBL_MAX or +inf restricts nothing.
  if (IsNoLimit(x) && rounding != Rounding::kUp) return kNoLimit;
  if (IsNoLimit(x)) return "inf";
  if (!std::isfinite(x)) return Special(x);
  switch (rounding) {
    case Rounding::kDown: return bounds::FormatDown(x, kShownDigits);
    case Rounding::kUp: return bounds::FormatUp(x, kShownDigits);
    case Rounding::kNearest: break;
  }
  return FormatApprox(x);
}

std::string FormatEnclosure(std::optional<double> lo, std::optional<double> hi) {
  const double kMax = std::numeric_limits<double>::max();
  const auto low = [&](double v) { return v <= -kMax ? std::string("-inf") : IsNoLimit(v) ? std::string("inf")
                                                                         : FormatRounded(v, Rounding::kDown); };
  const auto high = [&](double v) { return IsNoLimit(v) ? std::string("inf") : v <= -kMax ? std::string("-inf")
                                                                          : FormatRounded(v, Rounding::kUp); };
  return "[" + (lo ? low(*lo) : std::string("?")) + ", " + (hi ? high(*hi) : std::string("?")) + "]";
}

std::string PadSignificant(const std::string& number, int digits) {
  // sign, mantissa, exponent part
  std::size_t i = 0;
  std::string sign;
  if (i < number.size() && (number[i] == '-' || number[i] == '+')) sign = number[i++];
  const std::size_t e = number.find_first_of("eE", i);
  std::string mantissa = number.substr(i, e == std::string::npos ? std::string::npos : e - i);
  const std::string exponent = e == std::string::npos ? "" : number.substr(e);
  if (mantissa.empty() || mantissa.find_first_not_of("0123456789.") != std::string::npos) return number;
  int significant = 0;
  bool started = false;
  for (char c : mantissa) {
    if (c == '.') continue;
    if (c != '0') started = true;
    if (started) ++significant;
  }
  if (!started) significant = 1;  // zero: "0" counts as one digit
  if (significant >= digits) return number;
  if (mantissa.find('.') == std::string::npos) mantissa += '.';
  mantissa.append(static_cast<std::size_t>(digits - significant), '0');
  return sign + mantissa + exponent;
}

std::string FormatSignificant(double x, int digits, Rounding rounding) {
  digits = std::clamp(digits, 1, 17);
  if (IsNoLimit(x)) return rounding == Rounding::kUp ? "inf" : kNoLimit;
  if (!std::isfinite(x)) return Special(x);
  std::string s;
  switch (rounding) {
    case Rounding::kDown: s = bounds::FormatDown(x, digits); break;
    case Rounding::kUp: s = bounds::FormatUp(x, digits); break;
    case Rounding::kNearest: s = FormatApprox(x, digits); break;
  }
  return PadSignificant(s, digits);
}

std::string FormatTyped(double lo, double hi) {
  if (lo == hi) return FormatLossless(lo);
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi) || std::nextafter(std::nextafter(lo, hi), hi) < hi)
    return FormatEnclosure(lo, hi);
  // The shortest decimal whose real value lies in [lo, hi]: what was typed.
  const double mid = lo + (hi - lo) / 2;
  for (int d = 1; d <= 17; ++d) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*g", d, mid);
    const auto e = bounds::ParseEnclosure(buffer);
    if (e && lo <= e->lower() && e->upper() <= hi) return buffer;
  }
  return FormatEnclosure(lo, hi);
}

bool IsEnclosure(const json& value) {
  return value.is_object() && value.size() == 2 && value.contains("lo") && value.contains("hi");
}

std::pair<std::optional<double>, std::optional<double>> EnclosureEnds(const json& value) {
  if (!value.is_object()) return {std::nullopt, std::nullopt};
  auto end = [&](const char* k) { return value.contains(k) ? AsNumber(value[k]) : std::nullopt; };
  return {end("lo"), end("hi")};
}

std::string FormatScalar(const json& value) {
  if (value.is_null()) return "—";
  if (IsEnclosure(value)) {
    const auto [lo, hi] = EnclosureEnds(value);
    if (lo && hi && *lo == *hi) return FormatLossless(*lo);
    return FormatEnclosure(lo, hi);
  }
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number_integer()) return value.dump();
  if (value.is_number()) return FormatApprox(value.get<double>());
  if (value.is_string()) return value.get<std::string>();
  if (value.is_array()) {
    bool scalars = std::all_of(value.begin(), value.end(),
                               [](const json& e) { return e.is_primitive(); });
    if (scalars) return "(" + FormatVector(value) + ")";
  }
  return value.dump();
}

std::string FormatVector(const json& array) {
  std::string out;
  if (!array.is_array()) return FormatScalar(array);
  for (const json& e : array) {
    if (!out.empty()) out += ", ";
    out += FormatScalar(e);
  }
  return out;
}

std::string FormatBox(const json& box) {
  if (!box.is_array()) return FormatScalar(box);
  std::string out;
  for (const json& side : box) {
    if (!out.empty()) out += " × ";
    if (side.is_array() && side.size() == 2) {
      out += "[" + FormatScalar(side[0]) + ", " + FormatScalar(side[1]) + "]";
    } else if (side.is_object() && side.contains("lo") && side.contains("hi")) {
      out += "[" + FormatScalar(side["lo"]) + ", " + FormatScalar(side["hi"]) + "]";
    } else {
      out += FormatScalar(side);
    }
  }
  return out;
}

std::optional<double> VectorNorm(const json& array) {
  if (!array.is_array() || array.empty()) return std::nullopt;
  double sum = 0.0;
  for (const json& e : array) {
    if (!e.is_number()) return std::nullopt;
    const double v = e.get<double>();
    sum += v * v;
  }
  return std::sqrt(sum);
}

}  // namespace fbv::reports
