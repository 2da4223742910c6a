// ENDI's shortcuts (its OBC as a 1-D search over lambda, the paper's initial state) belong to the
// built-in model, found through its clf::EndiModel capability: a problem file that calls itself
// `endi`, with ENDI's dimensions and input box but other dynamics and CLF, must not get them.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "clf/problem_file.h"
#include "clf/registry.h"
#include "verify/controllers.h"
#include "verify/endi_obc.h"
#include "verify/simulate.h"

namespace fbv::verify {
namespace {

/// A problem file called `endi` with ENDI's dimensions and input box but other dynamics and CLF.
const std::string kNamedEndi = std::string(FBV_SOURCE_DIR) + "/tests/data/named_endi.yaml";

TEST(EndiShortcutTest, ProblemFileNamedEndiGetsNoEndiShortcut) {
  const auto fake = clf::MakeProblem(kNamedEndi);
  ASSERT_EQ(fake->name(), "endi");
  ASSERT_EQ(fake->n(), 5);
  ASSERT_EQ(fake->m(), 2);
  EXPECT_FALSE(IsEndiProblem(*fake));
  EXPECT_FALSE(HasObcReduction(*fake));
  EXPECT_FALSE(PaperInitialState(*fake).has_value());
  // The structured OBC input minimises this problem's L(x + delta f(x, u)): its value is that
  // objective at the returned input, and no input of a 21 x 21 grid of U does better. ENDI's
  // reduction would minimise ENDI's objective instead.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> X(-1.0, 1.0);
  const double delta = 0.25;
  for (int k = 0; k < 20; ++k) {
    Vec x(5);
    for (int i = 0; i < 5; ++i) x[i] = X(rng);
    double value = 0;
    const Vec u = ObcInput(*fake, x, delta, SolverPath::kStructured, {}, &value);
    const auto objective = [&](const Vec& v) { return fake->L(x + delta * fake->F(x, v)); };
    EXPECT_NEAR(value, objective(u), 1e-9 * (1 + std::abs(value))) << "k = " << k;
    double grid_best = std::numeric_limits<double>::infinity();
    for (int a = 0; a <= 20; ++a)
      for (int b = 0; b <= 20; ++b) grid_best = std::min(grid_best, objective(Vec{{-1.0 + 0.1 * a, -1.0 + 0.1 * b}}));
    EXPECT_LE(value, grid_best + 1e-9 * (1 + std::abs(grid_best))) << "k = " << k;
  }
}

TEST(EndiShortcutTest, BuiltinEndiKeepsItsShortcuts) {
  const auto endi = clf::MakeProblem("endi");
  EXPECT_TRUE(IsEndiProblem(*endi));
  EXPECT_TRUE(HasObcReduction(*endi));
  ASSERT_TRUE(PaperInitialState(*endi).has_value());
  EXPECT_EQ(*PaperInitialState(*endi), (Vec(5) << -1.0, 0.5, 0.2, 0.1, 0.1).finished());
}

}  // namespace
}  // namespace fbv::verify
