// A parametric minimum over a range whose ends are not doubles (issue 11, item 1; docs/theory.md 2.3):
// lower bounds of L = min over lambda in [a, b] of G cover the outward enclosure [down(a), up(b)],
// upper bounds and the double minimisation use only lambdas proven inside [a, b]. The adversarial
// files switch a term of G off exactly at the doubles just outside the real range, so any G taken
// there is below L. Both files are also in fuzz/corpus_problem.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

#include "clf/endi_problem.h"
#include "clf/min_type_problem.h"
#include "clf/problem_file.h"

namespace fbv::clf {
namespace {

using bounds::Interval;
using bounds::IVec;
using bounds::Vec;

// G = x^2 + 5 for every real lam in [0.1, 0.3]: `below` >= (0.1 - d0) 2^60 = 9.6 and
// `above` >= (u3 - 0.3) 2^60 = 51 there, with d0 = down(0.1) and u3 = up(0.3) written as exact
// decimals; at lam = d0 or lam = u3 the term `on` is exactly 0 (in double and in intervals).
// Hence L(x) = x^2 + 5 and L(0) = 5 (x' = u, U = [-1, 1]: with L = x^2 the main job certifies).
const char* kWideRange = R"(# min_over whose range ends 0.1 and 0.3 are not doubles (issue 11, item 1): G = x^2 + 5
# for every lam in the real range, G = x^2 at down(0.1) and up(0.3), so L(x) = x^2 + 5, L(0) = 5.
name: min-over-outside-range
state: [x]
input: [u]
input_box: [[-1, 1]]
dynamics:
  - u
clf:
  min_over: {name: lam, range: [0.1, 0.3]}
  let:
    below: (lam - 0.09999999999999999167332731531132594682276248931884765625) * 2^60
    above: (0.3000000000000000444089209850062616169452667236328125 - lam) * 2^60
    on: min(1, min(max(0, below), max(0, above)))
  expression: x^2 + 5*on
defaults: {S: 1.0, s: 0.4, delta: 0.01}
)";

// The same over [0.1, 0.10000000000000002]: the real range lies strictly between d0 = down(0.1)
// and d3 = up(0.10000000000000002), three ulps apart, so cells of the outer range [d0, d3] are a
// few ulps wide and their midpoints round onto d0 or d3.
const char* kNarrowRange = R"(# min_over over a range three doubles wide whose ends are not doubles (issue 11, item 1):
# G = x^2 + 5 on the real range [0.1, 0.10000000000000002], G = x^2 at the doubles just
# outside it, so L(x) = x^2 + 5 and L(0) = 5. On main the main job ended CERTIFIED.
name: min-over-narrow-range
state: [x]
input: [u]
input_box: [[-1, 1]]
dynamics:
  - u
clf:
  min_over: {name: lam, range: [0.1, 0.10000000000000002]}
  let:
    below: (lam - 0.09999999999999999167332731531132594682276248931884765625) * 2^70
    above: (0.100000000000000033306690738754696212708950042724609375 - lam) * 2^70
    on: min(1, min(max(0, below), max(0, above)))
  expression: x^2 + 5*on
defaults: {S: 1.0, s: 0.4, delta: 0.01}
)";

// The doubles of the real ranges: [up(0.1), down(0.3)] and [up(0.1), down(0.10000000000000002)].
constexpr double kUp01 = 0.1;  // the double nearest 0.1 is above it
constexpr double kDown03 = 0.3;  // the double nearest 0.3 is below it

IVec PointBox(const Vec& x) {
  IVec b(x.size());
  for (int i = 0; i < x.size(); ++i) b[i] = Interval(x[i]);
  return b;
}

bool Contains(const Interval& x, double v) { return x.lower() <= v && v <= x.upper(); }

const MinTypeProblem& AsMinType(const bounds::Problem& p) {
  const auto* m = dynamic_cast<const MinTypeProblem*>(&p);
  EXPECT_NE(m, nullptr);
  return *m;
}

TEST(MinOverRangeTest, RangesAreTheOuterAndInnerEnclosures) {
  static_assert(kUp01 > 0.0 && kDown03 > 0.0);
  ASSERT_LT(0.1L, static_cast<long double>(kUp01));   // the nearest double to 0.1 lies above it
  ASSERT_GT(0.3L, static_cast<long double>(kDown03));  // ... and to 0.3 below it
  const auto p = LoadProblemText(kWideRange, "wide.yaml");
  const MinTypeProblem& m = AsMinType(*p);
  EXPECT_EQ(m.lambda_range().lower(), std::nextafter(kUp01, 0.0));
  EXPECT_EQ(m.lambda_range().upper(), std::nextafter(kDown03, 1.0));
  EXPECT_EQ(m.lambda_inner_range().lower(), kUp01);
  EXPECT_EQ(m.lambda_inner_range().upper(), kDown03);
}

TEST(MinOverRangeTest, DoubleMinimumUsesOnlyLambdasInsideTheRange) {
  const auto p = LoadProblemText(kWideRange, "wide.yaml");
  for (const Vec& x : {Vec(Vec::Zero(1)), Vec(Vec::Constant(1, 0.5)), Vec(Vec::Constant(1, -1.0))}) {
    const bounds::ClfPoint c = p->EvalL(x);
    EXPECT_EQ(c.value, x.squaredNorm() + 5.0) << "at |x|^2 = " << x.squaredNorm();
    EXPECT_EQ(p->L(x), x.squaredNorm() + 5.0);
    ASSERT_FALSE(c.lambda_minimizers.empty());
    for (double l : c.lambda_minimizers) {
      EXPECT_GE(l, kUp01);
      EXPECT_LE(l, kDown03);
    }
  }
}

TEST(MinOverRangeTest, EnclosureContainsTheTrueMinimum) {
  for (const char* text : {kWideRange, kNarrowRange}) {
    const auto p = LoadProblemText(text, "range.yaml");
    for (const Vec& x : {Vec(Vec::Zero(1)), Vec(Vec::Constant(1, 0.25))}) {
      const double exact = x.squaredNorm() + 5.0;
      const Interval L = p->EncloseL(PointBox(x));
      EXPECT_TRUE(Contains(L, exact)) << p->name() << ": L in [" << L.lower() << ", " << L.upper()
                                      << "] misses L(x) = " << exact;
      IVec box(1);
      for (int i = 0; i < 1; ++i) box[i] = Interval(x[i] - 1e-3, x[i] + 1e-3);
      const Interval Lb = p->EncloseL(box);
      EXPECT_GE(Lb.upper(), exact) << p->name() << ": upper end below L at the box's point";
      // The double value is G at lambdas of the real range: at least L(x), up to rounding.
      EXPECT_GE(p->L(x), exact * (1.0 - 1e-15)) << p->name();
    }
  }
}

// The inner range, checked directly on the generic cover: G(x; lambda) = x^2 + 1e20 (d3 - lambda)
// over [0.1, 0.3], d3 = down(0.3) = kDown03, has L(0) = 1e20 (d3 - 0.3) = -1110.22..., attained at
// the real end 0.3, which is no double. The cover refines the last cell of the outer range down
// to [d3, up(0.3)] (G varies steeply there), whose midpoint rounds (to even) onto up(0.3), where
// G = 1e20 (d3 - up(0.3)) = -5551.1 < L(0): no upper bound of L.
class LinearInLambda final : public MinTypeProblem {
 public:
  std::string name() const override { return "linear-in-lambda"; }
  std::string description() const override { return "G(x; lambda) = x^2 + 1e20 (down(0.3) - lambda)"; }
  int n() const override { return 1; }
  int m() const override { return 1; }
  const std::vector<Interval>& input_box() const override { return U_; }
  bounds::ProblemDefaults defaults() const override { return {}; }
  Vec F(const Vec&, const Vec& u) const override { return u; }
  IVec F(const IVec&, const IVec& u) const override { return u; }
  bounds::IMat JacobianFx(const IVec&, const IVec&) const override { return bounds::IMat::Constant(1, 1, Interval(0.0)); }
  Interval lambda_range() const override { return Interval(std::nextafter(kUp01, 0.0), std::nextafter(kDown03, 1.0)); }
  Interval lambda_inner_range() const override { return Interval(kUp01, kDown03); }
  double EvalG(const Vec& x, double l) const override { return x[0] * x[0] + 1e20 * (kDown03 - l); }
  Vec EvalGradXG(const Vec& x, double) const override { return Vec::Constant(1, 2.0 * x[0]); }
  Interval EncloseG(const IVec& x, const Interval& l) const override {
    return bounds::Square(x[0]) + Interval(1e20) * (Interval(kDown03) - l);
  }
  IVec EncloseGradXG(const IVec& x, const Interval&) const override { return IVec::Constant(1, Interval(2.0) * x[0]); }
  Interval EncloseDGDLambda(const IVec&, const Interval&) const override { return Interval(-1e20); }

 private:
  std::vector<Interval> U_{Interval(-1.0, 1.0)};
};

TEST(MinOverRangeTest, GenericCoverTakesUpperBoundsInsideTheRange) {
  LinearInLambda p;
  MinTypeOptions o;  // deep refinement, so that the last cell shrinks to one ulp
  o.initial_cells = 1;
  o.max_depth = 80;
  o.max_evaluations = 100000;
  p.set_min_type_options(o);
  const Interval L = p.EncloseL(PointBox(Vec::Zero(1)));
  // 0.3 - d3 = 1.1102230246251565e-17 (exactly 2^-56 0.8), so L(0) = -1110.2230246251565...
  const double exact = -1110.2230246251565;
  EXPECT_GE(L.upper(), exact * (1.0 - 1e-12)) << "upper end " << L.upper();
  EXPECT_LE(L.lower(), exact * (1.0 + 1e-12)) << "lower end " << L.lower();
  EXPECT_EQ(p.L(Vec::Zero(1)), 0.0);  // G at d3, the largest double of Lambda
  for (double l : p.EvalL(Vec::Zero(1)).lambda_minimizers) {
    EXPECT_GE(l, kUp01);
    EXPECT_LE(l, kDown03);
  }
}

// Built-in ENDI: the inner range is [0, down(2 pi)], and every reported minimiser lies in it.
TEST(MinOverRangeTest, EndiRangesAndMinimisersInsideZeroTwoPi) {
  const EndiProblem p;
  EXPECT_EQ(p.lambda_range().lower(), 0.0);
  EXPECT_GT(p.lambda_range().upper(), 2.0 * M_PI);
  EXPECT_EQ(p.lambda_inner_range().lower(), 0.0);
  EXPECT_EQ(p.lambda_inner_range().upper(), 2.0 * M_PI);  // 2 pi_d = down(2 pi)
  for (const Vec& x : {Vec((Vec(5) << -1, 0.5, 0.2, 0.1, 0.1).finished()), Vec((Vec(5) << 0, 0, 1, 0, 0).finished()),
                       Vec((Vec(5) << 1e-3, -2e-3, -0.5, 0.3, 0).finished())}) {
    for (const bounds::ClfPoint& c : {p.EvalL(x), p.MinTypeProblem::EvalL(x)}) {
      for (double l : c.lambda_minimizers) {
        EXPECT_GE(l, 0.0);
        EXPECT_LE(l, p.lambda_inner_range().upper());
      }
    }
  }
}

// ---- the main job on the adversarial files --------------------------------------------------------

struct CliRun {
  int code = -1;
  std::string out;
};

const std::string kBinary = std::string(FBV_BINARY_DIR) + "/bin/bounds-check";

CliRun Exec(const std::string& args) {
  const std::string cmd = "'" + kBinary + "' " + args + " 2>&1";
  CliRun r;
  FILE* f = popen(cmd.c_str(), "r");
  if (f == nullptr) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), f)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(f);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = std::string(FBV_BINARY_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(MinOverRangeCliTest, EvalEnclosesTrueValueAndMainJobIsNotCertified) {
  ASSERT_TRUE(std::filesystem::exists(kBinary)) << kBinary << " is not built (build the bounds-check target)";
  for (const auto& [name, text] : {std::pair{"min_over_wide_range.yaml", kWideRange},
                                   std::pair{"min_over_narrow_range.yaml", kNarrowRange}}) {
    const std::string path = WriteFile(name, text);
    const CliRun e = Exec("eval --problem '" + path + "' --box 0:0 --json -");
    ASSERT_EQ(e.code, 0) << e.out;
    const auto j = nlohmann::json::parse(e.out);
    EXPECT_LE(j["L"]["lo"].get<double>(), 5.0) << e.out;
    EXPECT_GE(j["L"]["hi"].get<double>(), 5.0) << name << ": the rigorous enclosure misses L(0) = 5\n" << e.out;
    // L(0) = 5: a certificate for this L (not positive definite) must never be issued. On main the
    // narrow file ended CERTIFIED within this budget (5.2 s on an idle machine; a wall-clock budget).
    const CliRun m = Exec("--problem '" + path + "' --budget-seconds 8 --quiet");
    EXPECT_NE(m.code, 0) << name << ":\n" << m.out;
    EXPECT_EQ(m.out.find("CERTIFIED\n"), std::string::npos) << name << ":\n" << m.out;
  }
}

}  // namespace
}  // namespace fbv::clf
