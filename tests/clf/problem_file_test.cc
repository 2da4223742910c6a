#include "clf/problem_file.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <random>
#include <regex>
#include <string>

#include "bounds/errors.h"
#include "clf/endi_problem.h"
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



/// Expects loading `text` to throw InputError "bad.yaml:LINE:COL: ..." matching `pattern`
/// (line/col 0: not checked).
void ExpectInputError(const std::string& text, int line, int col, const std::string& pattern) {
  try {
    LoadProblemText(text, "bad.yaml");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const bounds::InputError& e) {
    EXPECT_EQ(e.file(), "bad.yaml") << e.what();
    if (line > 0) EXPECT_EQ(e.line(), line) << e.what();
    if (col > 0) EXPECT_EQ(e.col(), col) << e.what();
    EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern))) << e.what();
  }
}

bool Contains(const Interval& x, double v) { return x.lower() <= v && v <= x.upper(); }

IVec Box(const Vec& c, double r) {
  IVec b(c.size());
  for (int i = 0; i < c.size(); ++i) b[i] = Interval(c[i] - r, c[i] + r);
  return b;
}
IVec Point(const Vec& c) { return Box(c, 0.0); }

TEST(ProblemFileTest, PendulumFromTheIssue) {
  const auto p = LoadProblemText(kPendulum, "pendulum.yaml");
  EXPECT_EQ(p->name(), "pendulum");
  EXPECT_EQ(p->n(), 2);
  EXPECT_EQ(p->m(), 1);
  ASSERT_EQ(p->input_box().size(), 1u);
  EXPECT_EQ(p->input_box()[0].lower(), -1.0);
  EXPECT_EQ(p->input_box()[0].upper(), 1.0);
  EXPECT_TRUE(p->control_affine());
  EXPECT_EQ(p->defaults().S, 1.0);
  EXPECT_EQ(p->defaults().s, 0.4);
  EXPECT_EQ(p->defaults().delta, 0.1);
  EXPECT_EQ(p->defaults().alpha, bounds::ProblemDefaults{}.alpha);
  EXPECT_NE(p->description().find("x2' = -a*sin(x1) + u"), std::string::npos) << p->description();

  const Vec x(Vec{{0.3, -0.7}}), u(Vec{{0.25}});
  const Vec f = p->F(x, u);
  EXPECT_EQ(f[0], -0.7);
  EXPECT_DOUBLE_EQ(f[1], -0.5 * std::sin(0.3) + 0.25);
  const IVec fi = p->F(Box(x, 1e-3), Point(u));
  EXPECT_TRUE(Contains(fi[0], f[0]) && Contains(fi[1], f[1]));
  EXPECT_LT(bounds::Width(fi[1]), 2e-3);

  const bounds::IMat J = p->JacobianFx(Box(x, 1e-3), Point(u));
  EXPECT_EQ(J(0, 0).lower(), 0.0);
  EXPECT_EQ(J(0, 1).lower(), 1.0);
  EXPECT_EQ(J(0, 1).upper(), 1.0);
  EXPECT_TRUE(Contains(J(1, 0), -0.5 * std::cos(0.3)));
  EXPECT_EQ(J(1, 1).upper(), 0.0);
  const bounds::Mat G = p->InputMatrix(x);
  EXPECT_EQ(G(0, 0), 0.0);
  EXPECT_EQ(G(1, 0), 1.0);

  const bounds::ClfPoint L = p->EvalL(x);
  EXPECT_DOUBLE_EQ(L.value, 0.09 - 0.21 + 0.49);
  EXPECT_DOUBLE_EQ(p->L(x), L.value);
  ASSERT_EQ(L.active_gradients.size(), 1u);
  EXPECT_DOUBLE_EQ(L.active_gradients[0][0], 2 * 0.3 - 0.7);
  EXPECT_DOUBLE_EQ(L.active_gradients[0][1], 0.3 - 1.4);
  const Interval Li = p->EncloseL(Box(x, 0.01));
  EXPECT_TRUE(Contains(Li, L.value));
  const auto grads = p->EncloseGradients(Box(x, 0.01));
  ASSERT_EQ(grads.size(), 1u);
  EXPECT_TRUE(Contains(grads[0][0], -0.1) && Contains(grads[0][1], -1.1));
  const Interval dini = p->EncloseDini(Box(x, 0.01), Point(u));
  const double dini_true = L.active_gradients[0].dot(f);
  EXPECT_TRUE(Contains(dini, dini_true));
}

TEST(ProblemFileTest, ExamplesLoadFromDisk) {
  for (const char* name : {"pendulum.yaml", "endi.yaml", "ni.yaml", "pwa2d.yaml", "pwa3d.yaml"}) {
    const auto p = MakeProblem(kExamples + name);
    EXPECT_GT(p->n(), 0) << name;
    EXPECT_FALSE(p->description().empty());
  }
}

TEST(ProblemFileTest, NonDyadicParametersAreEnclosed) {
  const auto p = LoadProblemText(Edit(kPendulum, "a: 0.5", "a: 0.1"), "p.yaml");
  // f2 at x1 = pi/2 exactly representable? Use x1 = 1: -0.1 sin(1) must be enclosed with width > 0.
  const IVec f = p->F(Point(Vec{{1.0, 0.0}}), Point(Vec{{0.0}}));
  EXPECT_LT(f[1].lower(), f[1].upper());
  EXPECT_TRUE(Contains(f[1], -0.1 * std::sin(1.0)));
}

TEST(ProblemFileTest, ControlAffineIsDetectedFromTheExpressions) {
  EXPECT_TRUE(LoadProblemText(Edit(kPendulum, "-a*sin(x1) + u", "-a*sin(x1) + u*cos(x1)/(2 + x2^2)"), "p.yaml")
                  ->control_affine());
  const auto p = LoadProblemText(Edit(kPendulum, "-a*sin(x1) + u", "-a*sin(x1) + u^3"), "p.yaml");
  EXPECT_FALSE(p->control_affine());
  EXPECT_THROW(p->InputMatrix(Vec::Zero(2)), std::logic_error);
  EXPECT_FALSE(LoadProblemText(Edit(kPendulum, "-a*sin(x1) + u", "sin(u)"), "p.yaml")->control_affine());
}

TEST(ProblemFileTest, InputMatrixOfAffineDynamics) {
  const auto p = LoadProblemText(Edit(kPendulum, "-a*sin(x1) + u", "-a*sin(x1) + u*cos(x1)"), "p.yaml");
  const bounds::Mat G = p->InputMatrix(Vec{{0.4, 2.0}});
  EXPECT_EQ(G(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(G(1, 0), std::cos(0.4));
}

// ---- ENDI and NI as files against the built-in problems -----------------------------------------

TEST(ProblemFileTest, EndiFileMatchesBuiltin) {
  const auto file = LoadProblemFile(kExamples + "endi.yaml");
  const EndiProblem builtin;
  EXPECT_EQ(file->n(), 5);
  EXPECT_EQ(file->m(), 2);
  EXPECT_TRUE(file->control_affine());
  EXPECT_DOUBLE_EQ(file->defaults().S, builtin.defaults().S);
  EXPECT_EQ(file->defaults().delta, builtin.defaults().delta);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N;
  for (int k = 0; k < 60; ++k) {
    Vec x(5), u(2);
    for (int i = 0; i < 5; ++i) x[i] = N(rng) * 0.6;
    u << std::tanh(N(rng)), std::tanh(N(rng));
    const double a = file->L(x), b = builtin.L(x);
    EXPECT_NEAR(a, b, 1e-9 * (1 + std::abs(b))) << k;
    EXPECT_NEAR(file->EvalL(x).value, b, 1e-9 * (1 + std::abs(b)));
    EXPECT_EQ(file->F(x, u), builtin.F(x, u));
    EXPECT_EQ(file->InputMatrix(x), builtin.InputMatrix(x));
    // Enclosures of each contain the other's point values.
    const IVec box = Box(x, 1e-3);
    const Interval ef = file->EncloseL(box), eb = builtin.EncloseL(box);
    ASSERT_TRUE(bounds::IsFinite(ef) && bounds::IsFinite(eb));
    EXPECT_TRUE(Contains(ef, b)) << k << ": [" << ef.lower() << ", " << ef.upper() << "] vs " << b;
    EXPECT_TRUE(Contains(eb, a));
    EXPECT_LT(bounds::Width(ef), 0.2 * (1 + std::abs(b)));
    // Gradients: the built-in's active gradients lie in the file problem's gradient enclosures.
    const auto gf = file->EncloseGradients(box);
    for (const Vec& g : builtin.EvalL(x).active_gradients) {
      bool inside = false;
      for (const IVec& G : gf) {
        bool all = true;
        for (int i = 0; i < 5; ++i) all = all && Contains(G[i], g[i]);
        inside = inside || all;
      }
      EXPECT_TRUE(inside) << k;
    }
    const bounds::IMat Jf = file->JacobianFx(box, Point(u)), Jb = builtin.JacobianFx(box, Point(u));
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j)
        EXPECT_TRUE(Contains(Jf(i, j), bounds::Mid(Jb(i, j))) && Contains(Jb(i, j), bounds::Mid(Jf(i, j))));
  }
}

TEST(ProblemFileTest, NiFileMatchesTheClosedFormAndTheBuiltin) {
  const auto file = LoadProblemFile(kExamples + "ni.yaml");
  std::unique_ptr<bounds::Problem> builtin;
  const auto names = BuiltinProblemNames();
  if (std::find(names.begin(), names.end(), "ni") != names.end()) builtin = MakeProblem("ni");
  // docs/theory.md section 8, E5: at (0.3, 0.4, -0.5), rho = 0.5, L = 0 + 0.25.
  EXPECT_NEAR(file->L(Vec{{0.3, 0.4, -0.5}}), 0.25, 1e-15);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N;
  for (int k = 0; k < 200; ++k) {
    Vec x(3), u(2);
    for (int i = 0; i < 3; ++i) x[i] = N(rng);
    u << std::tanh(N(rng)), std::tanh(N(rng));
    const double rho = std::hypot(x[0], x[1]);
    const double exact = (rho - std::abs(x[2])) * (rho - std::abs(x[2])) + x[2] * x[2];
    EXPECT_NEAR(file->L(x), exact, 1e-14 * (1 + exact));
    const Interval e = file->EncloseL(Box(x, 1e-4));
    EXPECT_TRUE(Contains(e, exact));
    if (builtin) {
      EXPECT_NEAR(file->L(x), builtin->L(x), 1e-12 * (1 + exact));
      EXPECT_TRUE(Contains(builtin->EncloseL(Box(x, 1e-4)), file->L(x)));
      EXPECT_TRUE(Contains(e, builtin->L(x)));
      EXPECT_EQ(file->F(x, u), builtin->F(x, u));
    }
  }
}

// ---- bad input ------------------------------------------------------------------------------------

TEST(ProblemFileErrorTest, YamlSyntaxError) {
  ExpectInputError("name: x\nstate: [x1, x2\n", 3, 0, "YAML syntax error");
}

TEST(ProblemFileErrorTest, ExpressionErrorsPointIntoTheFile) {
  // Line 8 is "  - -a*sin(x1) + u"; the text starts at column 5.
  ExpectInputError(Edit(kPendulum, "-a*sin(x1) + u", "-a*sin(x1) + y"), 8, 5 + 13, "unknown name 'y'");
  ExpectInputError(Edit(kPendulum, "-a*sin(x1) + u", "-a*sin(x1) + * u"), 8, 5 + 13, "expected a number");
  ExpectInputError(Edit(kPendulum, "-a*sin(x1) + u", "\"-a*sin(x1) + y\""), 8, 6 + 13, "unknown name 'y'");
  ExpectInputError(Edit(kPendulum, "x1^2 + x1*x2 + x2^2", "x1^2 + x1*x2 + x2^2.5"), 10, 15 + 18,
                   "exponent of '\\^' must be an integer");
  ExpectInputError(Edit(kPendulum, "-a*sin(x1) + u", "-a*sin(x1) + 1e999*u"), 8, 5 + 13, "not finite");
  ExpectInputError(Edit(kPendulum, "{a: 0.5}", "{a: 0.5/0}"), 5, 0, "undefined or not finite");
  ExpectInputError(Edit(kPendulum, "{a: 0.5}", "{a: x1}"), 5, 0, "unknown name 'x1'");
}

TEST(ProblemFileErrorTest, DimensionMismatches) {
  ExpectInputError(Edit(kPendulum, "  - x2\n", ""), 7, 3, "dynamics has 1 components but the state has 2");
  ExpectInputError(Edit(kPendulum, "[[-1, 1]]", "[[-1, 1], [0, 1]]"), 4, 12, "input_box has 2 intervals but there are 1 inputs");
  ExpectInputError(Edit(kPendulum, "state: [x1, x2]", "state: []"), 2, 8, "at least one component");
  ExpectInputError(Edit(kPendulum, "state: [x1, x2]", "state: [x1, x1]"), 2, 13, "'x1' is already defined");
  ExpectInputError(Edit(kPendulum, "input: [u]", "input: [x2]"), 3, 9, "'x2' is already defined");
}

TEST(ProblemFileErrorTest, InputSetMustBeABox) {
  ExpectInputError(Edit(kPendulum, "input_box: [[-1, 1]]", "input_box: {ball: 1}"), 4, 12, "must be a box");
  ExpectInputError(Edit(kPendulum, "[[-1, 1]]", "[[-1, 0, 1]]"), 4, 13, "must be a box");
  ExpectInputError(Edit(kPendulum, "[[-1, 1]]", "[-1]"), 4, 13, "must be a box");
  ExpectInputError(Edit(kPendulum, "input_box: [[-1, 1]]\n", ""), 1, 1, "missing key 'input_box'");
  ExpectInputError(Edit(kPendulum, "[[-1, 1]]", "[[1, -1]]"), 4, 13, "empty input interval");
  // Issue 13: an end that is not a double is no longer an error; it is enclosed inward (U is never
  // enlarged; tests/clf/problem_format_test.cc checks the ends against the real numbers).
  const auto inward = LoadProblemText(Edit(kPendulum, "[[-1, 1]]", "[[-0.1, 1]]"), "ok.yaml");
  EXPECT_GT(inward->input_box()[0].lower(), -0.1);
  EXPECT_EQ(inward->input_box()[0].upper(), 1.0);
  ExpectInputError(Edit(kPendulum, "[[-1, 1]]", "[[-1, u]]"), 4, 18, "unknown name 'u'");
}

TEST(ProblemFileErrorTest, LambdaRangeMustBeNonEmpty) {
  const std::string endi = [] {
    std::ifstream in(kExamples + "endi.yaml");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  ASSERT_FALSE(endi.empty());
  ExpectInputError(Edit(endi, "range: [0, 2*pi]", "range: [1, 1]"), 0, 0, "empty lambda range \\[1, 1\\]");
  ExpectInputError(Edit(endi, "range: [0, 2*pi]", "range: [pi, 1]"), 0, 0, "empty lambda range");
  ExpectInputError(Edit(endi, "range: [0, 2*pi]", "range: [0]"), 0, 0, "must be \\[lower, upper\\]");
  ExpectInputError(Edit(endi, "range: [0, 2*pi]", "range: [0, p1]"), 0, 0, "unknown name 'p1'");
  ExpectInputError(Edit(endi, "{name: lam, range: [0, 2*pi]}", "{name: p1, range: [0, 2*pi]}"), 0, 0,
                   "'p1' is already defined");
  ExpectInputError(Edit(endi, "s: sin(lam)", "p1: sin(lam)"), 0, 0, "'p1' is already defined");
}

TEST(ProblemFileErrorTest, ClfMustBePositiveDefinite) {
  ExpectInputError(Edit(kPendulum, "expression: x1^2 + x1*x2 + x2^2", "expression: x1^2 + x2^2 + 0.1"), 10, 3,
                   "not positive definite: L\\(0\\) = 0.1 != 0");
  ExpectInputError(Edit(kPendulum, "expression: x1^2 + x1*x2 + x2^2", "expression: x1^2 - x2^2"), 10, 3,
                   "not positive definite: L\\(x\\) = .* <= 0 at x = ");
  ExpectInputError(Edit(kPendulum, "expression: x1^2 + x1*x2 + x2^2", "expression: x1^2"), 10, 3,
                   "not positive definite");
  ExpectInputError(Edit(kPendulum, "expression: x1^2 + x1*x2 + x2^2", "expression: (x1 + x2)^2 - x2^2/100"), 10, 3,
                   "not positive definite");
  ExpectInputError(Edit(kPendulum, "expression: x1^2 + x1*x2 + x2^2", "expression: log(x1^2 + x2^2)"), 10, 3,
                   "undefined at the origin");
  // Min-type: min over lam in [0, 1] of (x1 - lam)^2 + x2^2 is 0 on a segment, not only at 0.
  ExpectInputError(Edit(kPendulum, "  expression: x1^2 + x1*x2 + x2^2",
                        "  min_over: {name: lam, range: [0, 1]}\n  expression: (x1 - lam)^2 + x2^2"),
                   10, 3, "not positive definite");
}

TEST(ProblemFileErrorTest, StructureErrors) {
  ExpectInputError("- a\n- b\n", 1, 1, "must be a mapping");
  ExpectInputError("", 0, 0, "empty problem file");
  ExpectInputError(Edit(kPendulum, "dynamics:", "dynamic:"), 6, 1, "unknown key 'dynamic'");
  ExpectInputError(Edit(kPendulum, "clf:\n  expression: x1^2 + x1*x2 + x2^2\n", ""), 1, 1, "missing key 'clf'");
  ExpectInputError(Edit(kPendulum, "  expression:", "  expr:"), 10, 3, "unknown key 'expr' in clf");
  ExpectInputError(Edit(kPendulum, "delta: 0.1", "delta: -0.1"), 11, 0, "defaults.delta must be positive");
  ExpectInputError(Edit(kPendulum, "delta: 0.1", "dt: 0.1"), 11, 0, "unknown key 'dt' in defaults");
  ExpectInputError(Edit(kPendulum, "s: 0.4", "s: 2"), 11, 0, "target radius s must be smaller");
  ExpectInputError(Edit(kPendulum, "  - x2\n", "  - [x2]\n"), 7, 5, "must be a single value");
  ExpectInputError(Edit(kPendulum, "  expression: x1^2 + x1*x2 + x2^2",
                        "  piecewise_affine: no_such_mesh.txt"), 10, 21, "cannot open the piecewise-affine mesh");
}

TEST(ProblemFileErrorTest, DuplicateKeysAreRejectedAtEveryLevel) {
  // Issue 11: a second `dynamics:` that makes the system uncontrollable was silently ignored.
  ExpectInputError(kPendulum + std::string("dynamics: [x2, 0]\n"), 12, 1,
                   "duplicate key 'dynamics' \\(first given at line 6, column 1\\)");
  ExpectInputError(Edit(kPendulum, "clf:\n", "clf:\n  expression: x1^2 + x2^2\n"), 11, 3, "duplicate key 'expression'");
  ExpectInputError(Edit(kPendulum, "{a: 0.5}", "{a: 0.5, a: 5}"), 5, 22, "duplicate key 'a'");
  ExpectInputError(Edit(kPendulum, "delta: 0.1}", "delta: 0.1, delta: 1}"), 11, 40, "duplicate key 'delta'");
  ExpectInputError(Edit(kPendulum, "name: pendulum", "name: pendulum\n'name': other"), 2, 1, "duplicate key 'name'");
  ExpectInputError(Edit(kPendulum, "name: pendulum", "name: pendulum\nname: pendulum"), 2, 1, "duplicate key 'name'");
  const std::string min_type = Edit(kPendulum, "  expression: x1^2 + x1*x2 + x2^2",
                                    "  min_over: {name: lam, range: [0, 1], range: [0, 2]}\n"
                                    "  expression: x1^2 + x2^2 + lam");
  ExpectInputError(min_type, 10, 40, "duplicate key 'range'");
  ExpectInputError(Edit(kPendulum, "  expression: x1^2 + x1*x2 + x2^2",
                        "  let: {q: x1^2, q: x2^2}\n  expression: q + x2^2"), 10, 18, "duplicate key 'q'");
  // A list or mapping as a key.
  ExpectInputError(Edit(kPendulum, "name: pendulum", "? [a, b]\n: c"), 1, 3, "a key must be a name");
}

TEST(ProblemFileErrorTest, BooleansAreTrueOrFalse) {
  const std::string with = "  min_over: {name: lam, range: [0, 2*pi], periodic: PERIODIC}\n"
                           "  expression: x1^2 + x2^2 + (1 - cos(lam))";
  const auto file = [&](const std::string& value) {
    return Edit(kPendulum, "  expression: x1^2 + x1*x2 + x2^2", Edit(with, "PERIODIC", value));
  };
  for (const char* bad : {"maybe", "yes", "on", "1", "\"true\"", "[true]", "y"})
    ExpectInputError(file(bad), 10, 53, bad[0] == '[' ? "periodic must be a single value" : "periodic must be true or false");
  EXPECT_NO_THROW(LoadProblemText(file("true"), "ok.yaml"));
  EXPECT_NO_THROW(LoadProblemText(file("False"), "ok.yaml"));
}

TEST(ProblemFileErrorTest, KeysOfTheWrongType) {
  ExpectInputError(Edit(kPendulum, "name: pendulum", "name: [pendulum]"), 1, 7, "name must be a single value");
  ExpectInputError(Edit(kPendulum, "name: pendulum", "name: {a: b}"), 1, 7, "name must be a single value");
  ExpectInputError(Edit(kPendulum, "name: pendulum", "description: [a, b]"), 1, 14, "description must be a single value");
  ExpectInputError(Edit(kPendulum, "state: [x1, x2]", "state: x1"), 2, 8, "state must be a list");
  ExpectInputError(Edit(kPendulum, "state: [x1, x2]", "state: {x1: 1, x2: 2}"), 2, 8, "state must be a list");
  ExpectInputError(Edit(kPendulum, "state: [x1, x2]", "state: [1, 2]"), 2, 9, "'1' is not a valid name");
  ExpectInputError(Edit(kPendulum, "state: [x1, x2]", "state: [x1, ~]"), 2, 13, "must be a single value");
  ExpectInputError(Edit(kPendulum, "input: [u]", "input: [[u]]"), 3, 9, "must be a single value");
  ExpectInputError(Edit(kPendulum, "{a: 0.5}", "[a, 0.5]"), 5, 13, "parameters must be a mapping");
  ExpectInputError(Edit(kPendulum, "{a: 0.5}", "{a: [0.5]}"), 5, 17, "parameter 'a' must be a single value");
  ExpectInputError(Edit(kPendulum, "dynamics:\n  - x2\n  - -a*sin(x1) + u", "dynamics: {x1: x2, x2: u}"), 6, 11,
                   "dynamics must be a list");
  ExpectInputError(Edit(kPendulum, "  - x2\n", "  - {x2: 1}\n"), 7, 5, "must be a single value");
  ExpectInputError(Edit(kPendulum, "clf:\n  expression: x1^2 + x1*x2 + x2^2", "clf: x1^2 + x2^2"), 9, 6,
                   "clf must be a mapping");
  ExpectInputError(Edit(kPendulum, "expression: x1^2 + x1*x2 + x2^2", "expression: [x1^2, x2^2]"), 10, 15,
                   "clf.expression must be a single value");
  ExpectInputError(Edit(kPendulum, "defaults: {S: 1.0, s: 0.4, delta: 0.1}", "defaults: [1.0, 0.4]"), 11, 11,
                   "defaults must be a mapping");
  ExpectInputError(Edit(kPendulum, "S: 1.0", "S: [1.0]"), 11, 15, "defaults.S must be a single value");
  ExpectInputError(Edit(kPendulum, "S: 1.0", "S: one"), 11, 15, "unknown name 'one'");
  ExpectInputError(Edit(kPendulum, "  expression: x1^2 + x1*x2 + x2^2",
                        "  min_over: [lam, 0, 1]\n  expression: x1^2 + x2^2 + lam"), 10, 13, "clf.min_over must be a mapping");
  ExpectInputError(Edit(kPendulum, "  expression: x1^2 + x1*x2 + x2^2",
                        "  min_over: {name: [lam], range: [0, 1]}\n  expression: x1^2 + x2^2 + lam"), 10, 20,
                   "clf.min_over.name must be a single value");
  ExpectInputError(Edit(kPendulum, "  expression: x1^2 + x1*x2 + x2^2",
                        "  let: [q]\n  expression: x1^2 + x2^2"), 10, 8, "clf.let must be a mapping");
  ExpectInputError(Edit(kPendulum, "  expression: x1^2 + x1*x2 + x2^2",
                        "  piecewise_affine: [a.txt]"), 10, 21, "clf.piecewise_affine must be a single value");
  // Unknown keys (rejected before this issue as well, kept as regressions).
  ExpectInputError(kPendulum + std::string("extra: 1\n"), 12, 1, "unknown key 'extra' in the problem file");
  ExpectInputError(Edit(kPendulum, "  expression: x1^2 + x1*x2 + x2^2",
                        "  min_over: {name: lam, range: [0, 1], step: 1}\n  expression: x1^2 + x2^2 + lam"), 10, 40,
                   "unknown key 'step' in clf.min_over");
}

TEST(ProblemFileErrorTest, NonUtf8BytesAreRejectedWithLineAndColumn) {
  // Issue 11: a Latin-1 byte in the name was accepted, the verdict printed, and the JSON writer
  // then failed (exit 70, a 0-byte JSON file).
  ExpectInputError(Edit(kPendulum, "name: pendulum", "name: pend\xE9lum"), 1, 11, "byte 0xE9 is not valid UTF-8");
  ExpectInputError(Edit(kPendulum, "x1^2 + x1*x2", "x1^2 + x1*x2 # \xFF"), 10, 30, "byte 0xFF is not valid UTF-8");
  ExpectInputError(Edit(kPendulum, "name: pendulum", "name: p\xC3\xA9ndule \xC0\xAF"), 1, 15, "byte 0xC0");  // overlong '/'
  ExpectInputError(Edit(kPendulum, "name: pendulum", "name: \xED\xA0\x80"), 1, 7, "byte 0xED");           // surrogate
  ExpectInputError(Edit(kPendulum, "name: pendulum", "name: \xF4\x90\x80\x80"), 1, 7, "byte 0xF4");       // > U+10FFFF
  ExpectInputError(kPendulum + std::string("# \xE2\x82"), 12, 3, "byte 0xE2");                             // truncated
  ExpectInputError(Edit(kPendulum, "name: pendulum", std::string("name: pend\0lum", 14)), 1, 11, "NUL byte");
  ExpectInputError(std::string("\xFF\xFEn\0a\0m\0e\0", 10), 1, 1, "byte 0xFF");                            // UTF-16
  // Well-formed UTF-8 (2-, 3- and 4-byte sequences and a byte order mark) loads.
  EXPECT_EQ(LoadProblemText(Edit(kPendulum, "name: pendulum", "name: p\xC3\xA9ndule \xE2\x88\x9A \xF0\x9F\x98\x80"), "ok.yaml")->name(),
            "p\xC3\xA9ndule \xE2\x88\x9A \xF0\x9F\x98\x80");
  EXPECT_NO_THROW(LoadProblemText("\xEF\xBB\xBF" + std::string(kPendulum), "ok.yaml"));
}

TEST(ProblemFileErrorTest, AliasesThatExpandToHugeDocumentsAreRejected) {
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int k = 1; k <= 8; ++k) {
    const std::string p = "*a" + std::to_string(k - 1);
    text += "a" + std::to_string(k) + ": &a" + std::to_string(k) + " [" + p + ", " + p + ", " + p + ", " + p + ", " +
            p + ", " + p + ", " + p + ", " + p + ", " + p + ", " + p + "]\n";
  }
  ExpectInputError(text, 0, 0, "more than 100000 nodes");
  // Nesting deeper than yaml-cpp's parser allows, and deeper than a problem file needs.
  ExpectInputError(std::string(3000, '[') + std::string(3000, ']'), 1, 0, "YAML nested too deeply");
  ExpectInputError(std::string(100, '[') + std::string(100, ']'), 0, 0, "nested more than 64 levels deep");
  // An alias inside its own anchor: yaml-cpp builds a cyclic node graph.
  ExpectInputError("state: &a [x1, *a]\n", 0, 0, "nested more than 64 levels deep");
  ExpectInputError(Edit(kPendulum, "parameters: {a: 0.5}", "parameters: &p {a: 0.5, b: *p}"), 0, 0,
                   "nested more than 64 levels deep");
}

TEST(ProblemFileLimitsTest, LoadingHonoursTheDeadline) {
  // Issue 11: a 2,000-term min_over CLF took 32 s to load (the positive-definiteness check
  // minimises G over lambda at 400+ states, 2,000 cosines per G) under --budget-seconds 1.
  std::string G = "x1^2 + x2^2 + (1 - cos(lam))";
  for (int k = 1; k <= 2000; ++k) G += " + " + std::to_string(k % 7 + 1) + "e-6*x1^2*cos(" + std::to_string(k) + "*x1 + lam)^2";
  const std::string text = Edit(kPendulum, "  expression: x1^2 + x1*x2 + x2^2",
                                "  min_over: {name: lam, range: [0, 2*pi]}\n  expression: " + G);
  LoadLimits limits;
  const auto t0 = std::chrono::steady_clock::now();
  limits.deadline = t0 + std::chrono::milliseconds(300);
  try {
    LoadProblemText(text, "big.yaml", limits);
    ADD_FAILURE() << "loaded within 0.3 s";
  } catch (const LoadBudgetExhausted& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("^big.yaml: time-limit: .*positive-definiteness check"))) << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  // A deadline already passed stops before any work; no deadline loads as before.
  limits.deadline = t0;
  EXPECT_THROW(LoadProblemText(kPendulum, "p.yaml", limits), LoadBudgetExhausted);
  EXPECT_NO_THROW(LoadProblemText(kPendulum, "p.yaml"));
}

TEST(ProblemFileErrorTest, MissingFile) {
  EXPECT_THROW(LoadProblemFile("/nonexistent/problem.yaml"), bounds::InputError);
  EXPECT_THROW(MakeProblem("/nonexistent/problem.yaml"), bounds::InputError);
}

}  // namespace
}  // namespace fbv::clf
