// Runs every ITF1788 test vector (tests/data/itf1788/*.itl, vendored) for the operations our
// interval type supports and checks CONTAINMENT: our result may be wider than the expected
// (tightest) one, but must contain it. Expected bounds are read inward (lower rounded up, upper
// rounded down, MPFR), arguments outward, as the data's README prescribes.
//
// Semantic mapping (bare intervals; a decoration suffix such as _com is ignored, [nai] is skipped):
//   add sub mul div neg pos  ->  + - * / unary- unary+      recip x  ->  1.0 / x
//   sqr -> Square    sqrt exp log sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh abs
//   -> the same name by ADL    pown x n -> pow(x, n)    min max -> min max    convexHull -> Hull
// An expected empty result must not be contradicted by a finite non-empty one of ours.
// Skipped, by design (counted and listed; see the file comment of bounds/interval.h):
//   - div / recip / pown with n < 0 when the divisor contains 0: ours is empty (IEEE 1788 gives
//     an unbounded result), so that an expression undefined somewhere on a box is never certified;
//   - convexHull with an empty operand: our Hull is empty (NaN is never dropped), 1788's is not.
// Operations we do not provide (pow with an interval exponent, fma, atan2, exp2, log10, the
// comparisons, mid/rad, ...) are counted per operation as unsupported.

#include <gtest/gtest.h>
#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bounds/interval.h"

namespace fbv::bounds {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// One parsed argument or result: an interval, an integer, or something we do not use.
struct Value {
  enum Kind { kInterval, kInteger, kOther } kind = kOther;
  bool empty = false;
  bool nai = false;
  std::string lo_text, hi_text;  // interval bounds as written
  long long integer = 0;
  std::string text;
};

struct Case {
  std::string file, testcase, op, line;
  std::vector<Value> args, results;
};

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

std::string StripComments(const std::string& in) {
  std::string out;
  for (size_t i = 0; i < in.size(); ++i) {
    if (in.compare(i, 2, "/*") == 0) {
      const size_t e = in.find("*/", i + 2);
      i = (e == std::string::npos) ? in.size() : e + 1;
    } else if (in.compare(i, 2, "//") == 0) {
      const size_t e = in.find('\n', i);
      i = (e == std::string::npos) ? in.size() : e;
      out += '\n';
    } else {
      out += in[i];
    }
  }
  return out;
}

/// Splits "[1, 2]_com 3 [empty]" into values.
std::vector<Value> ParseValues(const std::string& s) {
  std::vector<Value> values;
  size_t i = 0;
  while (i < s.size()) {
    if (std::isspace(static_cast<unsigned char>(s[i]))) {
      ++i;
      continue;
    }
    Value v;
    if (s[i] == '[') {
      const size_t e = s.find(']', i);
      std::string inner = Trim(s.substr(i + 1, e - i - 1));
      i = e + 1;
      while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;  // decoration
      v.kind = Value::kInterval;
      v.text = inner;
      if (inner == "empty") {
        v.empty = true;
      } else if (inner == "entire") {
        v.lo_text = "-infinity";
        v.hi_text = "infinity";
      } else if (inner == "nai") {
        v.nai = true;
      } else {
        const size_t comma = inner.find(',');
        v.lo_text = Trim(inner.substr(0, comma));
        v.hi_text = comma == std::string::npos ? v.lo_text : Trim(inner.substr(comma + 1));
      }
    } else {
      size_t e = i;
      while (e < s.size() && !std::isspace(static_cast<unsigned char>(s[e]))) ++e;
      v.text = s.substr(i, e - i);
      i = e;
      char* end = nullptr;
      const long long n = std::strtoll(v.text.c_str(), &end, 10);
      if (*end == '\0' && !v.text.empty()) {
        v.kind = Value::kInteger;
        v.integer = n;
      }
    }
    values.push_back(v);
  }
  return values;
}

std::vector<Case> ParseFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = StripComments(buf.str());
  std::vector<Case> cases;
  size_t pos = 0;
  while ((pos = text.find("testcase", pos)) != std::string::npos) {
    const size_t open = text.find('{', pos);
    const size_t close = text.find('}', open);
    const std::string name = Trim(text.substr(pos + 8, open - pos - 8));
    std::stringstream body(text.substr(open + 1, close - open - 1));
    std::string stmt;
    while (std::getline(body, stmt, ';')) {
      stmt = Trim(stmt);
      if (stmt.empty()) continue;
      Case c;
      c.file = path.filename().string();
      c.testcase = name;
      c.line = stmt;
      const size_t eq = stmt.find('=');
      const std::string lhs = Trim(stmt.substr(0, eq));
      const size_t sp = lhs.find_first_of(" \t");
      c.op = lhs.substr(0, sp);
      c.args = ParseValues(sp == std::string::npos ? "" : lhs.substr(sp));
      c.results = ParseValues(eq == std::string::npos ? "" : stmt.substr(eq + 1));
      cases.push_back(std::move(c));
    }
    pos = close;
  }
  return cases;
}

/// A bound read with MPFR and rounded to a double in direction rnd (the text is decimal or hex).
double ReadBound(const std::string& text, mpfr_rnd_t rnd) {
  std::string t = text;
  if (!t.empty() && t[0] == '+') t = t.substr(1);
  if (t == "infinity") return kInf;
  if (t == "-infinity") return -kInf;
  mpfr_t v;
  mpfr_init2(v, 53);
  char* end = nullptr;
  mpfr_strtofr(v, t.c_str(), &end, 0, rnd);
  EXPECT_EQ(*end, '\0') << "cannot read bound '" << text << "'";
  const double d = mpfr_get_d(v, rnd);
  mpfr_clear(v);
  return d;
}

/// An argument interval, read outward.
template <typename I>
I ReadArgument(const Value& v) {
  if (v.empty) return I::empty();
  return I(ReadBound(v.lo_text, MPFR_RNDD), ReadBound(v.hi_text, MPFR_RNDU), true);
}

bool ContainsZero(const Value& v) {
  if (v.empty) return false;
  return ReadBound(v.lo_text, MPFR_RNDD) <= 0.0 && ReadBound(v.hi_text, MPFR_RNDU) >= 0.0;
}

/// Our result for a case, for interval type I; nullopt when the operation is not supported.
template <typename I>
std::optional<I> Evaluate(const Case& c) {
  using std::abs, std::acos, std::acosh, std::asin, std::asinh, std::atan, std::atanh, std::cos,
      std::cosh, std::exp, std::log, std::sin, std::sinh, std::sqrt, std::tan, std::tanh;
  const auto arg = [&](size_t k) { return ReadArgument<I>(c.args[k]); };
  const std::string& op = c.op;
  const size_t n = c.args.size();
  const auto all_intervals = [&](size_t count) {
    if (n != count) return false;
    for (const Value& v : c.args)
      if (v.kind != Value::kInterval) return false;
    return true;
  };
  if (all_intervals(2)) {
    if (op == "add") return arg(0) + arg(1);
    if (op == "sub") return arg(0) - arg(1);
    if (op == "mul") return arg(0) * arg(1);
    if (op == "div") return arg(0) / arg(1);
    if (op == "min") return min(arg(0), arg(1));
    if (op == "max") return max(arg(0), arg(1));
    if (op == "convexHull") return Hull(arg(0), arg(1));
  }
  if (all_intervals(1)) {
    const I x = arg(0);
    if (op == "neg") return -x;
    if (op == "pos") return +x;
    if (op == "recip") return 1.0 / x;
    if (op == "sqr") return boost::numeric::square(x);
    if (op == "sqrt") return sqrt(x);
    if (op == "exp") return exp(x);
    if (op == "log") return log(x);
    if (op == "sin") return sin(x);
    if (op == "cos") return cos(x);
    if (op == "tan") return tan(x);
    if (op == "asin") return asin(x);
    if (op == "acos") return acos(x);
    if (op == "atan") return atan(x);
    if (op == "sinh") return sinh(x);
    if (op == "cosh") return cosh(x);
    if (op == "tanh") return tanh(x);
    if (op == "asinh") return asinh(x);
    if (op == "acosh") return acosh(x);
    if (op == "atanh") return atanh(x);
    if (op == "abs") return abs(x);
  }
  if (op == "pown" && n == 2 && c.args[0].kind == Value::kInterval && c.args[1].kind == Value::kInteger) {
    return pow(arg(0), static_cast<int>(c.args[1].integer));
  }
  return std::nullopt;
}

/// Why a supported case is skipped by design, or empty when it is checked.
std::string SkipReason(const Case& c) {
  for (const Value& v : c.args)
    if (v.nai) return "NaI argument (decorations are not supported)";
  if (c.results.size() != 1 || c.results[0].kind != Value::kInterval || c.results[0].nai)
    return "result is not a bare interval";
  if ((c.op == "div" && ContainsZero(c.args[1])) || (c.op == "recip" && ContainsZero(c.args[0])))
    return "divisor contains 0: empty by design";
  if (c.op == "pown" && c.args[1].integer < 0 && ContainsZero(c.args[0])) return "pown, n < 0, base contains 0: empty by design";
  if (c.op == "convexHull" && (c.args[0].empty || c.args[1].empty)) return "convexHull with an empty operand: our Hull is empty by design";
  return "";
}

/// Empty string when `ours` is consistent with the expected result, else a description.
template <typename I>
std::string Check(const I& ours, const Value& expected) {
  std::ostringstream msg;
  msg.precision(17);
  if (expected.empty) {
    if (!IsEmpty(ours) && IsFinite(ours))
      msg << "expected empty, got finite [" << ours.lower() << ", " << ours.upper() << "]";
    return msg.str();
  }
  const double lo = ReadBound(expected.lo_text, MPFR_RNDU);  // inward
  const double hi = ReadBound(expected.hi_text, MPFR_RNDD);
  if (IsEmpty(ours) || !(ours.lower() <= lo && hi <= ours.upper())) {
    msg << "expected [" << lo << ", " << hi << "] not contained in ours [" << ours.lower() << ", "
        << ours.upper() << "]";
  }
  return msg.str();
}

TEST(Itf1788Test, EverySupportedCaseIsContained) {
  const std::filesystem::path dir = std::filesystem::path(FBV_SOURCE_DIR) / "tests" / "data" / "itf1788";
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".itl") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 5u) << "expected the five ITL files of the README";

  std::map<std::string, int> checked, unsupported, skipped_per_op;
  std::vector<std::string> skipped, failures;
  int total = 0;
  for (const auto& path : files) {
    for (const Case& c : ParseFile(path)) {
      ++total;
      // Whether the operation maps at all (NaI arguments are replaced by [empty] for this probe).
      Case probe = c;
      for (Value& v : probe.args)
        if (v.nai) {
          v.nai = false;
          v.empty = true;
        }
      if (!Evaluate<Interval>(probe).has_value()) {
        ++unsupported[c.op];
        continue;
      }
      const std::string reason = SkipReason(c);
      if (!reason.empty()) {
        ++skipped_per_op[c.op];
        skipped.push_back(c.file + " " + c.testcase + ": " + c.line + "   (" + reason + ")");
        continue;
      }
      const std::optional<Interval> ours = Evaluate<Interval>(c);
      std::optional<FastInterval> fast;
      {
        UpwardScope scope;
        fast = Evaluate<FastInterval>(c);
      }
      ++checked[c.op];
      std::string err = Check(*ours, c.results[0]);
      if (err.empty()) {
        const std::string fast_err = Check(*fast, c.results[0]);
        if (!fast_err.empty()) err = "FastInterval: " + fast_err;
      }
      if (!err.empty()) failures.push_back(c.file + " " + c.testcase + ": " + c.line + "   " + err);
    }
  }

  int n_checked = 0, n_skipped = 0, n_unsupported = 0;
  std::printf("ITF1788: %d cases in %zu files\n%-12s %8s %8s\n", total, files.size(), "operation", "checked", "skipped");
  for (const auto& [op, count] : checked) {
    std::printf("%-12s %8d %8d\n", op.c_str(), count, skipped_per_op[op]);
    n_checked += count;
  }
  for (const auto& [op, count] : skipped_per_op) {
    n_skipped += count;
    if (!checked.count(op)) std::printf("%-12s %8d %8d\n", op.c_str(), 0, count);
  }
  std::printf("unsupported operations (not run):");
  for (const auto& [op, count] : unsupported) {
    std::printf(" %s %d,", op.c_str(), count);
    n_unsupported += count;
  }
  std::printf("\nchecked %d, skipped %d, unsupported %d, containment failures %zu\n", n_checked, n_skipped,
              n_unsupported, failures.size());
  std::printf("skipped cases:\n");
  for (const std::string& s : skipped) std::printf("  %s\n", s.c_str());
  for (const std::string& f : failures) ADD_FAILURE() << f;
  EXPECT_EQ(failures.size(), 0u);
  EXPECT_EQ(n_checked + n_skipped + n_unsupported, total);
  // The parser must have found the cases (a silent parse failure would make this test vacuous).
  EXPECT_GE(checked["sin"], 200);
  EXPECT_GE(checked["div"], 150);
  EXPECT_GE(checked["pown"], 100);
  EXPECT_GE(n_checked, 2000);
}

}  // namespace
}  // namespace fbv::bounds
