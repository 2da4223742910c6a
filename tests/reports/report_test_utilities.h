#pragma once
// Helpers shared by the report tests: fixture loading and a small XML well-formedness check
// (enough for our generated SVG/XHTML-compatible output; not a general XML parser).
#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fbv::reports::test {

inline std::string FixturePath(const std::string& name) {
  return std::string(FBV_SOURCE_DIR) + "/tests/reports/fixtures/" + name;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream s;
  s << file.rdbuf();
  return s.str();
}

inline nlohmann::json LoadFixture(const std::string& name) {
  return nlohmann::json::parse(ReadText(FixturePath(name)));
}

inline const std::vector<std::string>& FixtureNames() {
  static const std::vector<std::string> names = {
      "certify_e1_certified.json", "certify_e2_refuted.json", "certify_endi_partial.json",
      "verify_endi.json", "simulate_endi.json", "reproduce_endi.json",
      // Written by the commands themselves: `bounds-check --method obc --problem e1 --json`,
      // `verify --problem e2 --samples 300`, `simulate --problem endi --delta 0.5 --ebar 0.1
      // --qbar 0.01 --runs 8 --T 10`.
      "certify_e1_real.json", "verify_e2_real.json", "simulate_endi_real.json",
      // `bounds-check --method obc --problem e1 --max-boxes 100000 --json` (the deterministic budget).
      "certify_e1_boxes_real.json"};
  return names;
}

/// Number of non-overlapping occurrences of `needle`.
inline int Count(const std::string& haystack, const std::string& needle) {
  int n = 0;
  for (auto p = haystack.find(needle); p != std::string::npos; p = haystack.find(needle, p + needle.size())) ++n;
  return n;
}

/// Checks that `text` is well-formed XML-style markup: balanced, properly nested tags; quoted
/// attribute values without '<'; no bare '&' or '<' in text or attributes (only &amp; &lt;
/// &gt; &quot; &#39; &#N; and &#xH; references). A leading <!DOCTYPE ...> is skipped.
inline ::testing::AssertionResult IsWellFormed(const std::string& text) {
  std::vector<std::string> stack;
  std::size_t i = 0;
  auto fail = [&](const std::string& why) {
    return ::testing::AssertionFailure() << why << " at offset " << i << ": \""
                                         << text.substr(i > 40 ? i - 40 : 0, 80) << "\"";
  };
  auto check_entity = [&](std::size_t at) -> bool {
    const auto semi = text.find(';', at);
    if (semi == std::string::npos || semi - at > 10) return false;
    const std::string ref = text.substr(at + 1, semi - at - 1);
    if (ref == "amp" || ref == "lt" || ref == "gt" || ref == "quot" || ref == "apos") return true;
    if (ref.size() >= 2 && ref[0] == '#') {
      for (std::size_t k = 1; k < ref.size(); ++k) {
        if (!std::isxdigit(static_cast<unsigned char>(ref[k])) && !(k == 1 && ref[k] == 'x')) return false;
      }
      return true;
    }
    return false;
  };
  if (text.rfind("<!DOCTYPE", 0) == 0) i = text.find('>') + 1;
  bool in_raw = false;  // inside <style>: raw text until </style>
  while (i < text.size()) {
    const char c = text[i];
    if (in_raw) {
      const auto end = text.find("</style>", i);
      if (end == std::string::npos) return fail("unterminated <style>");
      i = end;
      in_raw = false;
      continue;
    }
    if (c == '&') {
      if (!check_entity(i)) return fail("bare '&'");
      ++i;
      continue;
    }
    if (c != '<') {
      ++i;
      continue;
    }
    const auto close = text.find('>', i);
    if (close == std::string::npos) return fail("unterminated tag");
    std::string tag = text.substr(i + 1, close - i - 1);
    if (tag.empty()) return fail("empty tag");
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name) {
        return fail("closing </" + name + "> but open is <" + (stack.empty() ? "" : stack.back()) + ">");
      }
      stack.pop_back();
      i = close + 1;
      continue;
    }
    const bool self_closing = tag.back() == '/';
    if (self_closing) tag.pop_back();
    std::size_t k = 0;
    while (k < tag.size() && !std::isspace(static_cast<unsigned char>(tag[k]))) ++k;
    const std::string name = tag.substr(0, k);
    if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) return fail("bad tag name");
    // Attributes: name="value" pairs.
    while (k < tag.size()) {
      while (k < tag.size() && std::isspace(static_cast<unsigned char>(tag[k]))) ++k;
      if (k >= tag.size()) break;
      const auto eq = tag.find('=', k);
      if (eq == std::string::npos || eq + 1 >= tag.size() || tag[eq + 1] != '"') {
        return fail("attribute without a quoted value in <" + name + ">");
      }
      const auto end = tag.find('"', eq + 2);
      if (end == std::string::npos) return fail("unterminated attribute value");
      const std::string value = tag.substr(eq + 2, end - eq - 2);
      if (value.find('<') != std::string::npos) return fail("'<' inside an attribute value");
      for (std::size_t a = value.find('&'); a != std::string::npos; a = value.find('&', a + 1)) {
        const std::size_t at = i + 1 + eq + 2 + a;
        if (!check_entity(at)) return fail("bare '&' in an attribute value");
      }
      k = end + 1;
    }
    if (!self_closing) {
      stack.push_back(name);
      if (name == "style") in_raw = true;
    }
    i = close + 1;
  }
  if (!stack.empty()) return ::testing::AssertionFailure() << "unclosed <" << stack.back() << ">";
  return ::testing::AssertionSuccess();
}

}  // namespace fbv::reports::test
