// The problem-file format of docs/problem_files.md (issue 13, item 5): messages that list the
// functions, input bounds enclosed inward, ehat/qhat defaults, the quadratic CLF by its matrix,
// norm-type CLFs with Clarke gradients, and the document itself.
#include <gtest/gtest.h>
#include <mpfr.h>

#include <cmath>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>

#include "bounds/errors.h"
#include "clf/expression.h"
#include "clf/problem_file.h"
#include "clf/registry.h"
#include "tests/test_utilities/problem_texts.h"

namespace fbv::clf {
namespace {

using test::kPendulum;
using test::Edit;

using bounds::Interval;
using bounds::IVec;
using bounds::Vec;

const std::string kExamples = std::string(FBV_SOURCE_DIR) + "/examples/";



/// The InputError of loading `text` (fails the test when there is none).
bounds::InputError ErrorOf(const std::string& text) {
  try {
    LoadProblemText(text, "bad.yaml");
  } catch (const bounds::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return bounds::InputError("bad.yaml", 0, 0, "none");
}

// ---- messages ----------------------------------------------------------------------------------

TEST(ProblemFormatTest, UnknownFunctionListsTheFunctionsWithFileAndLine) {
  // Line 8 is "  - -a*sin(x1) + u"; the text starts at column 5, sinh at offset 3.
  const auto e = ErrorOf(Edit(kPendulum, "-a*sin(x1) + u", "-a*sinh(x1) + u"));
  EXPECT_EQ(e.line(), 8);
  EXPECT_EQ(e.col(), 5 + 3);
  const std::string what = e.what();
  EXPECT_NE(what.find("unknown function 'sinh'"), std::string::npos) << what;
  for (const std::string& f : FunctionNames()) EXPECT_NE(what.find(f), std::string::npos) << f << ": " << what;
  EXPECT_NE(what.find("(exp(x) - exp(-x))/2"), std::string::npos) << what;
  EXPECT_EQ(FunctionNames().size(), 11u);
}

TEST(ProblemFormatTest, UnknownNameAlsoListsTheFunctions) {
  const auto e = ErrorOf(Edit(kPendulum, "-a*sin(x1) + u", "-a*sin(x1) + y"));
  EXPECT_EQ(e.line(), 8);
  EXPECT_TRUE(std::regex_search(e.what(), std::regex("unknown name 'y' \\(known names: a, pi, u, x1, x2\\); "
                                                     "functions: sin, cos, tan, exp, log, sqrt, abs, atan, tanh, min, max")))
      << e.what();
}

TEST(ProblemFormatTest, DoubleStarSaysCaretIsThePowerOperator) {
  const auto e = ErrorOf(Edit(kPendulum, "x1^2 + x1*x2", "x1**2 + x1*x2"));
  EXPECT_EQ(e.line(), 10);
  EXPECT_EQ(e.col(), 15 + 2);
  EXPECT_NE(std::string(e.what()).find("the power operator is '^'"), std::string::npos) << e.what();
  // A product stays a product.
  EXPECT_NO_THROW(LoadProblemText(Edit(kPendulum, "x1^2 + x1*x2", "x1 * x1 + x1*x2"), "ok.yaml"));
}

// ---- input bounds ------------------------------------------------------------------------------

/// Compares a double with the real number `text` (a decimal) or pi ("pi", "-pi") at 256 bits.
int CompareWithReal(double d, const std::string& text) {
  mpfr_t x;
  mpfr_init2(x, 256);
  if (text == "pi" || text == "-pi") {
    mpfr_const_pi(x, MPFR_RNDN);
    if (text[0] == '-') mpfr_neg(x, x, MPFR_RNDN);
  } else {
    mpfr_set_str(x, text.c_str(), 10, MPFR_RNDN);
  }
  const int c = -mpfr_cmp_d(x, d);  // sign of d - x
  mpfr_clear(x);
  return c;
}

TEST(ProblemFormatTest, NonDyadicInputBoundsAreEnclosedInward) {
  for (const auto& [lo, hi] : std::vector<std::pair<std::string, std::string>>{
           {"-0.1", "0.1"}, {"-pi", "pi"}, {"-0.3", "0.7"}}) {
    const auto p = LoadProblemText(Edit(kPendulum, "[[-1, 1]]", "[[" + lo + ", " + hi + "]]"), "u.yaml");
    const Interval U = p->input_box()[0];
    // Inside the real interval (never enlarged), and the closest doubles inside it.
    EXPECT_GT(CompareWithReal(U.lower(), lo), 0) << lo;
    EXPECT_LT(CompareWithReal(U.upper(), hi), 0) << hi;
    EXPECT_LT(CompareWithReal(std::nextafter(U.lower(), -1e9), lo), 0) << lo;
    EXPECT_GT(CompareWithReal(std::nextafter(U.upper(), 1e9), hi), 0) << hi;
  }
  // Dyadic ends stay exact.
  const auto p = LoadProblemText(Edit(kPendulum, "[[-1, 1]]", "[[-0.5, 0.25]]"), "u.yaml");
  EXPECT_EQ(p->input_box()[0].lower(), -0.5);
  EXPECT_EQ(p->input_box()[0].upper(), 0.25);
  const auto e = ErrorOf(Edit(kPendulum, "[[-1, 1]]", "[[0.1, 0.1]]"));
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(std::string(e.what()).find("narrower than the spacing of doubles"), std::string::npos) << e.what();
}

// ---- defaults ----------------------------------------------------------------------------------

TEST(ProblemFormatTest, DefaultsAcceptEhatAndQhat) {
  const auto p = LoadProblemText(Edit(kPendulum, "delta: 0.1}", "delta: 0.1, ehat: 0.03, qhat: 0.02}"), "d.yaml");
  const auto* d = bounds::FindCapability<FileDisturbanceDefaults>(*p);
  ASSERT_NE(d, nullptr);
  ASSERT_TRUE(d->default_ehat().has_value());
  ASSERT_TRUE(d->default_qhat().has_value());
  EXPECT_LE(d->default_ehat()->lower(), 0.03);
  EXPECT_GE(d->default_ehat()->upper(), 0.03);
  EXPECT_LT(d->default_ehat()->lower(), d->default_ehat()->upper());  // 0.03 is enclosed, not rounded
  EXPECT_LE(d->default_qhat()->lower(), 0.02);
  EXPECT_GE(d->default_qhat()->upper(), 0.02);
  // Absent: nullopt (the main job takes s/8).
  const auto q = LoadProblemText(kPendulum, "d.yaml");
  const auto* dq = bounds::FindCapability<FileDisturbanceDefaults>(*q);
  ASSERT_NE(dq, nullptr);
  EXPECT_FALSE(dq->default_ehat().has_value());
  EXPECT_FALSE(dq->default_qhat().has_value());
  // ehat + qhat must leave shat = s - ehat - qhat > 0; both positive.
  auto e = ErrorOf(Edit(kPendulum, "delta: 0.1}", "delta: 0.1, ehat: 0.2, qhat: 0.2}"));
  EXPECT_EQ(e.line(), 11);
  EXPECT_NE(std::string(e.what()).find("ehat + qhat must be smaller than the target radius s"), std::string::npos);
  e = ErrorOf(Edit(kPendulum, "delta: 0.1}", "delta: 0.1, qhat: 0}"));
  EXPECT_NE(std::string(e.what()).find("defaults.qhat must be positive"), std::string::npos) << e.what();
  e = ErrorOf(Edit(kPendulum, "delta: 0.1}", "delta: 0.1, ebar: 0.1}"));
  EXPECT_NE(std::string(e.what()).find("unknown key 'ebar'"), std::string::npos) << e.what();
}

// ---- quadratic CLF -----------------------------------------------------------------------------

TEST(ProblemFormatTest, QuadraticMatrixEqualsTheExpressionForm) {
  // x^T P x with P = [[1, 0.5], [0.5, 1]] is the pendulum's x1^2 + x1*x2 + x2^2.
  const auto expr = LoadProblemText(kPendulum, "e.yaml");
  const auto quad = LoadProblemText(
      Edit(kPendulum, "expression: x1^2 + x1*x2 + x2^2", "quadratic: [[1, 0.5], [0.5, 1]]"), "q.yaml");
  std::mt19937_64 rng(13);
  std::normal_distribution<double> N;
  for (int k = 0; k < 300; ++k) {
    const Vec x{{N(rng), N(rng)}};
    const double exact = x[0] * x[0] + x[0] * x[1] + x[1] * x[1];
    EXPECT_NEAR(quad->L(x), expr->L(x), 1e-14 * (1 + exact));
    IVec box(2);
    for (int i = 0; i < 2; ++i) box[i] = Interval(x[i] - 1e-3, x[i] + 1e-3);
    const Interval eq = quad->EncloseL(box), ee = expr->EncloseL(box);
    EXPECT_TRUE(eq.lower() <= exact && exact <= eq.upper());
    EXPECT_TRUE(ee.lower() <= quad->L(x) && quad->L(x) <= ee.upper());
    const auto gq = quad->EncloseGradients(box);
    ASSERT_EQ(gq.size(), 1u);
    const double g0 = 2 * x[0] + x[1], g1 = x[0] + 2 * x[1];
    EXPECT_TRUE(gq[0][0].lower() <= g0 && g0 <= gq[0][0].upper());
    EXPECT_TRUE(gq[0][1].lower() <= g1 && g1 <= gq[0][1].upper());
    EXPECT_NEAR(quad->EvalL(x).active_gradients.at(0)[0], g0, 1e-13 * (1 + std::abs(g0)));
  }
  // Parameters and constant expressions as entries.
  EXPECT_NO_THROW(LoadProblemText(
      Edit(kPendulum, "expression: x1^2 + x1*x2 + x2^2", "quadratic: [[2*a, a/2], [a/2, 1]]"), "q.yaml"));
}

TEST(ProblemFormatTest, QuadraticMatrixMustBeSymmetricPositiveDefinite) {
  const auto with = [](const std::string& m) {
    return Edit(kPendulum, "expression: x1^2 + x1*x2 + x2^2", "quadratic: " + m);
  };
  // Indefinite (eigenvalues 3, -1), singular (eigenvalues 2, 0), negative definite.
  for (const char* m : {"[[1, 2], [2, 1]]", "[[1, 1], [1, 1]]", "[[-1, 0], [0, -2]]"}) {
    const auto e = ErrorOf(with(m));
    EXPECT_EQ(e.line(), 10) << m;
    EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos) << e.what();
  }
  auto e = ErrorOf(with("[[1, 0.5], [0.4, 1]]"));
  EXPECT_NE(std::string(e.what()).find("not symmetric: P(2,1) = 0.40000000000000002 but P(1,2) = 0.5"),
            std::string::npos)
      << e.what();
  e = ErrorOf(with("[[1, 0.5]]"));
  EXPECT_NE(std::string(e.what()).find("list of 2 rows"), std::string::npos) << e.what();
  e = ErrorOf(with("[[1, 0.5], [0.5]]"));
  EXPECT_NE(std::string(e.what()).find("row 2 of clf.quadratic must have 2 entries"), std::string::npos) << e.what();
  e = ErrorOf(Edit(kPendulum, "expression: x1^2 + x1*x2 + x2^2", "quadratic: [[1, 0], [0, 1]]\n  expression: x1^2"));
  EXPECT_NE(std::string(e.what()).find("cannot be combined"), std::string::npos) << e.what();
  // Positive definite but close to singular: eigenvalues 2 - 1e-9 and 1e-9 (still proved).
  EXPECT_NO_THROW(LoadProblemText(with("[[1, 0.999999999], [0.999999999, 1]]"), "q.yaml"));
}

// ---- norm-type CLF -----------------------------------------------------------------------------

TEST(ProblemFormatTest, NormClfHasFiniteClarkeGradientsOnTheAxis) {
  const auto p = LoadProblemFile(kExamples + "ni.yaml");
  EXPECT_NE(p->description().find("norm-type"), std::string::npos) << p->description();
  // Boxes around points of the phi3 axis (rho = 0) and around the origin: before, sqrt's
  // derivative made these unbounded. The Clarke gradient of L at (0, 0, p3) contains
  // -2 |p3| (cos a, sin a) in its first two components for every angle a (rho - |p3| < 0).
  for (double p3 : {0.0, 0.3, -0.7}) {
    IVec box(3);
    box[0] = Interval(-1e-3, 1e-3);
    box[1] = Interval(-2e-3, 1e-3);
    box[2] = Interval(p3 - 1e-3, p3 + 1e-3);
    const auto g = p->EncloseGradients(box);
    ASSERT_EQ(g.size(), 1u);
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(bounds::IsFinite(g[0][i])) << i << " at p3 = " << p3;
    for (int a = 0; a < 16; ++a) {
      const double c = std::cos(a * M_PI / 8), s = std::sin(a * M_PI / 8);
      EXPECT_TRUE(g[0][0].lower() <= -2 * std::abs(p3) * c && -2 * std::abs(p3) * c <= g[0][0].upper());
      EXPECT_TRUE(g[0][1].lower() <= -2 * std::abs(p3) * s && -2 * std::abs(p3) * s <= g[0][1].upper());
    }
    // Bounded by the Lipschitz constant there: |dL/dphi_i| <= 2 |p3| + small.
    EXPECT_LE(g[0][0].upper(), 2 * std::abs(p3) + 0.02);
  }
  // Away from the axis: the exact gradient (docs/theory.md 6.2) is enclosed, and the double
  // gradient matches it.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N;
  for (int k = 0; k < 200; ++k) {
    const Vec x{{N(rng), N(rng), N(rng)}};
    const double rho = std::hypot(x[0], x[1]), a3 = std::abs(x[2]);
    const double sg = x[2] > 0 ? 1.0 : -1.0;
    const double exact[3] = {2 * x[0] * (1 - a3 / rho), 2 * x[1] * (1 - a3 / rho), 4 * x[2] - 2 * rho * sg};
    IVec box(3);
    for (int i = 0; i < 3; ++i) box[i] = Interval(x[i] - 1e-6, x[i] + 1e-6);
    const auto g = p->EncloseGradients(box);
    const auto pt = p->EvalL(x);
    ASSERT_EQ(pt.active_gradients.size(), 1u);
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(g[0][i].lower() <= exact[i] && exact[i] <= g[0][i].upper()) << i;
      EXPECT_NEAR(pt.active_gradients[0][i], exact[i], 1e-9 * (1 + std::abs(exact[i])));
    }
  }
  // At the axis the double evaluation reports finite representative gradients.
  const auto axis = p->EvalL(Vec{{0.0, 0.0, 0.5}});
  EXPECT_EQ(axis.active_gradients.size(), 16u);
  for (const Vec& g : axis.active_gradients) EXPECT_TRUE(g.allFinite());
  EXPECT_DOUBLE_EQ(axis.value, 0.5);
}

TEST(ProblemFormatTest, OnlyNormsOfStateCoordinatesAreNormType) {
  // sqrt of something else keeps the plain forward-mode gradient.
  const std::string t = Edit(kPendulum, "expression: x1^2 + x1*x2 + x2^2",
                             "let: {q: sqrt(1 + x1^2 + x2^2)}\n  expression: q - 1 + x1^2 + x2^2");
  const auto p = LoadProblemText(t, "s.yaml");
  EXPECT_EQ(p->description().find("norm-type"), std::string::npos) << p->description();
}

// ---- the document ------------------------------------------------------------------------------

TEST(ProblemFormatTest, DocumentNamesEveryKeyAndFunction) {
  std::ifstream in(std::string(FBV_SOURCE_DIR) + "/docs/problem_files.md");
  ASSERT_TRUE(in.good());
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string doc = buf.str();
  for (const std::string& f : FunctionNames()) EXPECT_NE(doc.find("`" + f + "`"), std::string::npos) << f;
  for (const char* key : {"name", "description", "state", "input", "input_box", "parameters", "dynamics", "clf",
                          "defaults", "expression", "min_over", "let", "piecewise_affine", "quadratic", "periodic",
                          "range", "ehat", "qhat", "alpha", "delta"})
    EXPECT_NE(doc.find("`" + std::string(key) + "`"), std::string::npos) << key;
  EXPECT_NE(doc.find("precedence"), std::string::npos);
}

}  // namespace
}  // namespace fbv::clf
