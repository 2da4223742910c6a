// Regression tests on the decay inequalities of docs/theory.md section 4.
//  - Provable rows: 0 violations on 10,000 sampled states for E1-E5 and ENDI (100,000 with
//    FBV_LONG_TESTS=1), wherever their configuration-level hypotheses hold.
//  - The seed's statements that docs/theory.md section 5 shows wrong are pinned by concrete failing
//    instances (E12's negative combined qbar, P1's empty DiA set, P3 failing in E3).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "clf/registry.h"
#include "verify/constants.h"
#include "verify/lemma_checks.h"

namespace fbv::verify {
namespace {

int Samples() { return std::getenv("FBV_LONG_TESTS") ? 100000 : 10000; }

struct Config {
  const char* problem;
  double delta;
};

/// Sampling periods small enough that (H3) and (H4) hold in the examples (docs/theory.md 8: the stay
/// bound is 0.01125, 0.0075, 0.075, 0.00466, 0.000238); ENDI at the paper's 0.25 (hypotheses fail).
const Config kConfigs[] = {{"e1", 0.01}, {"e2", 0.005}, {"e3", 0.05}, {"e4", 0.004}, {"e5", 0.0002},
                           {"endi", 0.25}};

LemmaConstants ConstantsFor(const bounds::Problem& p, const LemmaCheckOptions& o) {
  const auto margin = [&](const LemmaConstants& c) {
    return EnlargementMargin(o.method, o.controller.delta, c.Mtilde, o.ebar, o.qbar, o.controller.r, o.controller.alpha,
                             c.LipL);
  };
  if (auto k = TheoryExampleConstants(p.name(), 1.0)) {
    for (int it = 0; it < 3; ++it) k = TheoryExampleConstants(p.name(), k->Sstar + margin(*k));
    return *k;
  }
  const bounds::ProblemDefaults d = p.defaults();
  LemmaConstants k = EstimateConstants(p, d.S, d.s, d.s / 8, d.s / 8, 0.5, o.ebar, 4000, 5);
  return EstimateConstants(p, d.S, d.s, d.s / 8, d.s / 8, margin(k), o.ebar, 4000, 5);
}

class ProvableRowsTest : public ::testing::TestWithParam<std::tuple<Config, Method>> {};

TEST_P(ProvableRowsTest, HoldOnSampledStates) {
  const auto [config, method] = GetParam();
  const auto p = clf::MakeProblem(config.problem);
  LemmaCheckOptions o;
  o.method = method;
  o.controller.delta = config.delta;
  o.controller.r = p->defaults().r;
  o.controller.alpha = p->defaults().alpha;
  // Noise well inside the examples' bounds (the provable rows use the drawn |e|, |q|).
  o.ebar = 1e-4;
  o.qbar = 1e-3;
  o.samples = Samples();
  o.seed = 2;
  const LemmaConstants k = ConstantsFor(*p, o);
  const LemmaCheckReport report = RunLemmaChecks(*p, k, o);
  int provable = 0;
  for (const CheckResult& c : report.checks) {
    if (c.version != "provable") continue;
    ++provable;
    if (!c.hypotheses_met) continue;
    // Pinned exception, itself an assertion: at delta = 0.25 DiA-2 (|x+ - z*| <= r) fails at every
    // ENDI state (the P1 infeasibility of docs/theory.md 3.2), so DiA-3, which presupposes DiA-2, must be
    // skipped at every state. Every other row must have been evaluated on some states.
    if (std::string(config.problem) == "endi" && method == Method::kDia && c.name == "DiA-3") {
      EXPECT_EQ(c.samples, 0) << "DiA-2 held somewhere for ENDI at delta = 0.25; revisit this pin";
      EXPECT_GT(c.skipped, 0) << c.name;
    } else {
      EXPECT_GT(c.samples, 0) << config.problem << " " << MethodName(method) << " " << c.name;
    }
    EXPECT_EQ(c.violations, 0) << config.problem << " " << MethodName(method) << " " << c.name
                               << ": min slack " << c.min_slack << " at " << c.witness.transpose()
                               << " (" << c.hypotheses << ")";
  }
  EXPECT_GE(provable, 1);
}

INSTANTIATE_TEST_SUITE_P(
    AllExamples, ProvableRowsTest,
    ::testing::Combine(::testing::ValuesIn(kConfigs),
                       ::testing::Values(Method::kDia, Method::kObc, Method::kInfc)),
    [](const auto& info) {
      return std::string(std::get<0>(info.param).problem) + "_" + MethodName(std::get<1>(info.param));
    });

// docs/theory.md section 8: the seed's combined OBC qbar (E12) is negative in every example.
TEST(PaperErrataTest, E12CombinedQbarIsNegative) {
  EXPECT_NEAR(SeedCombinedQbar(0.15, 2, 0, 0.1), -0.0375, 1e-15);
  EXPECT_NEAR(SeedCombinedQbar(0.144375, 2, 0.5, 0.1), -0.03834960937, 1e-11);
  EXPECT_NEAR(SeedCombinedQbar(1, 1, 0, 0.1), -0.5, 1e-15);
  EXPECT_NEAR(SeedCombinedQbar(0.15, 2, 1, 0.1), -0.0421875, 1e-15);
  EXPECT_NEAR(SeedCombinedQbar(0.001073990694, 10.23334547, 1.414213562, 0.1), -6.175e-5, 1e-8);
}

TEST(PaperErrataTest, E12IsReportedAsAViolatedPaperRow) {
  const auto p = clf::MakeProblem("e1");
  auto k = *TheoryExampleConstants("e1", 1.0);
  k.LipL = 2;  // the seed's constants on B_Sstar (docs/theory.md 8)
  LemmaCheckOptions o;
  o.method = Method::kObc;
  o.controller.delta = 0.1;
  o.samples = 30;
  const LemmaCheckReport report = RunLemmaChecks(*p, k, o);
  bool found = false;
  for (const CheckResult& c : report.checks)
    if (c.name == "OBC combined qbar") {
      found = true;
      EXPECT_EQ(c.version, "paper");
      EXPECT_EQ(c.violations, 1);
      EXPECT_NEAR(c.min_slack, -0.0375, 1e-15);
    }
  EXPECT_TRUE(found);
}

// P1 in E4 (docs/theory.md 8): Remark 1's root 1.77351e-5 (printed a1 = M^2 LipL) or 1.77354e-5
// (a1 = M^2 Lipf) against the required delta >= 0.6.
TEST(PaperErrataTest, P1DiniAimingRemark1IsInfeasibleInE4) {
  auto k = *TheoryExampleConstants("e4", 1.0);
  k.LipL = 2, k.Mtilde = 1 + std::sqrt(2.0);  // on B_Sstar, as the seed
  const DiaFeasibility printed = DiaRemark1(k, 0.01125, true);
  const DiaFeasibility corrected = DiaRemark1(k, 0.01125, false);
  EXPECT_NEAR(printed.root, 1.77351e-5, 1e-9);
  EXPECT_NEAR(corrected.root, 1.77354e-5, 1e-9);
  EXPECT_NEAR(printed.delta_min, 0.6, 1e-12);
  for (double r : {0.01125, 0.001125, 0.0001125}) EXPECT_LT(DiaRemark1(k, r, true).root, DiaRemark1(k, r, true).delta_min);
}

// P3 in E3 (docs/theory.md 8): |x+ - z*| <= r reduces to delta <= 2 r, so at delta = 0.1 and
// r = 0.0125 the seed's implicit DiA-2 fails at x = 0.5 (z* = 0.4875, x+ = 0.4).
TEST(PaperErrataTest, DiA2FailsInE3) {
  const auto p = clf::MakeProblem("e3");
  const LemmaConstants k = *TheoryExampleConstants("e3", 1.2);
  LemmaCheckOptions o;
  o.method = Method::kDia;
  o.controller.delta = 0.1;
  o.controller.r = 0.0125;
  o.samples = 60;
  const LemmaCheckReport report = RunLemmaChecks(*p, k, o);
  for (const CheckResult& c : report.checks) {
    if (c.name == "DiA-2" && c.version == "paper") {
      EXPECT_EQ(c.violations, c.samples);
      EXPECT_LT(c.min_slack, -0.07);
    }
    if (c.version == "provable" && c.hypotheses.empty()) EXPECT_EQ(c.violations, 0) << c.name;
  }
}

// ---- Vacuous checks (issue 11, item 3): a row whose hypotheses fail says nothing. ----

/// e1's exact constants on the OBC fixed-point ball at delta = 0.01 with noise well inside the bounds.
LemmaCheckOptions E1Obc(double ebar, double qbar) {
  LemmaCheckOptions o;
  o.method = Method::kObc;
  o.controller.delta = 0.01;
  o.ebar = ebar;
  o.qbar = qbar;
  o.samples = 60;
  o.seed = 3;
  return o;
}

LemmaConstants E1Constants(const LemmaCheckOptions& o) {
  return *TheoryExampleConstantsAtFixedPoint("e1", o.method, o.controller.delta, o.ebar, o.qbar, o.controller.r,
                                             o.controller.alpha);
}

const CheckResult* Find(const LemmaCheckReport& r, const std::string& name, const std::string& version) {
  for (const CheckResult& c : r.checks)
    if (c.name == name && c.version == version) return &c;
  return nullptr;
}

// With wbar < 0 every bound -beta delta wbar is positive and the decay inequalities hold
// trivially (endi's sampled wbar was -9,995,052 with a minimum slack of 1.2e6). Every row whose
// bound contains wbar must be "not checked" with wbar > 0 printed with its value; the seed's
// combined qbar formula, which changes sign with wbar, too.
TEST(VacuousChecksTest, NegativeWbarLeavesEveryDecayRowNotChecked) {
  const auto p = clf::MakeProblem("e1");
  const LemmaCheckOptions o = E1Obc(1e-4, 1e-3);
  LemmaConstants k = E1Constants(o);
  k.wbar = -9995052.184041994;
  const LemmaCheckReport report = RunLemmaChecks(*p, k, o);
  int with_wbar = 0;
  for (const CheckResult& c : report.checks) {
    if (c.inequality.find("wbar") == std::string::npos) continue;
    ++with_wbar;
    EXPECT_FALSE(c.hypotheses_met) << c.name << " " << c.version;
    EXPECT_EQ(c.status, CheckStatus::kNotChecked) << c.name << " " << c.version;
    EXPECT_NE(c.hypotheses.find("wbar > 0: wbar = -9.99505e+06 (FAILS)"), std::string::npos) << c.hypotheses;
    EXPECT_EQ(c.hypotheses.find("wbar > 0: 9.99505e+06"), std::string::npos) << c.hypotheses;
    EXPECT_NE(c.status_reason.find("wbar > 0: wbar = -9.99505e+06 (FAILS)"), std::string::npos) << c.status_reason;
  }
  EXPECT_GE(with_wbar, 9);
  const CheckResult* qbar = Find(report, "OBC combined qbar", "paper");
  ASSERT_NE(qbar, nullptr);
  EXPECT_GT(qbar->min_slack, 0.0);  // the sign flipped: it would "hold"
  EXPECT_EQ(qbar->status, CheckStatus::kNotChecked);
  // The rows that do not involve wbar are real checks and still hold.
  const CheckResult* flow = Find(report, "Thm 2 true flow", "provable");
  ASSERT_NE(flow, nullptr);
  EXPECT_EQ(flow->status, CheckStatus::kHeld) << flow->status_reason;
  EXPECT_EQ(Tally(report).provable_violated, 0);
}

// Without noise, L3-P1 (q = 0) and L3-P2 (e = 0) read A <= A: slack exactly 0 at every state.
TEST(VacuousChecksTest, RowsThatAreIdentitiesWithoutNoiseAreNotChecked) {
  const auto p = clf::MakeProblem("e1");
  const LemmaCheckOptions o = E1Obc(0.0, 0.0);
  const LemmaCheckReport report = RunLemmaChecks(*p, E1Constants(o), o);
  for (const char* name : {"L3-P1", "L3-P2 B1", "L3-P2 B2"}) {
    const CheckResult* c = Find(report, name, "provable");
    ASSERT_NE(c, nullptr) << name;
    EXPECT_EQ(c->min_slack, 0.0) << name;
    EXPECT_FALSE(c->hypotheses_met) << name;
    EXPECT_EQ(c->status, CheckStatus::kNotChecked) << name;
    EXPECT_NE(c->status_reason.find("the row is the identity"), std::string::npos) << c->status_reason;
  }
  // With noise the same rows are checks, and they hold.
  const LemmaCheckOptions noisy = E1Obc(1e-4, 1e-3);
  const LemmaCheckReport with_noise = RunLemmaChecks(*p, E1Constants(noisy), noisy);
  for (const char* name : {"L3-P1", "L3-P2 B1", "L3-P2 B2"})
    EXPECT_EQ(Find(with_noise, name, "provable")->status, CheckStatus::kHeld) << name;
}

// A NaN constant makes every bound that uses it NaN: such rows are not checked (no comparison
// may turn a NaN into "holds" or into a violation of a lemma).
TEST(VacuousChecksTest, NanConstantsCheckNothingThatUsesThem) {
  const auto p = clf::MakeProblem("e1");
  const LemmaCheckOptions o = E1Obc(1e-4, 1e-3);
  LemmaConstants k = E1Constants(o);
  k.LipL = std::numeric_limits<double>::quiet_NaN();
  const LemmaCheckReport report = RunLemmaChecks(*p, k, o);
  for (const CheckResult& c : report.checks) {
    if (c.inequality.find("LipL") == std::string::npos) continue;
    EXPECT_EQ(c.status, CheckStatus::kNotChecked) << c.name << " " << c.version;
    EXPECT_NE(c.status_reason.find("LipL = nan"), std::string::npos) << c.name << ": " << c.status_reason;
  }
  const LemmaCheckTally t = Tally(report);
  EXPECT_EQ(t.provable_violated, 0);
  EXPECT_EQ(t.provable_held, 0);  // every provable OBC row uses LipL or the ball
}

// An empty sampled annulus (sstar >= Sstar) leaves no state to check: nothing is checked.
TEST(VacuousChecksTest, EmptyAnnulusChecksNothing) {
  const auto p = clf::MakeProblem("e1");
  const LemmaCheckOptions o = E1Obc(1e-4, 1e-3);
  LemmaConstants k = E1Constants(o);
  k.sstar = 2 * k.Sstar;
  const LemmaCheckReport report = RunLemmaChecks(*p, k, o);
  for (const CheckResult& c : report.checks) {
    if (c.name == "OBC combined qbar") continue;  // a formula, no states
    EXPECT_EQ(c.status, CheckStatus::kNotChecked) << c.name << " " << c.version;
    EXPECT_NE(c.status_reason.find("sampled annulus not empty"), std::string::npos) << c.status_reason;
  }
  EXPECT_EQ(Tally(report).provable_held, 0);
}

// A row whose per-state precondition failed at every state has an empty sample set: "not
// checked", never "held" (E3, DiA at delta = 0.1, r = 0.0125: DiA-2 fails everywhere, so DiA-3,
// which presupposes it, is evaluated nowhere).
TEST(VacuousChecksTest, EmptySampleSetIsNotChecked) {
  const auto p = clf::MakeProblem("e3");
  LemmaCheckOptions o;
  o.method = Method::kDia;
  o.controller.delta = 0.1;
  o.controller.r = 0.0125;
  o.samples = 60;
  const LemmaConstants k = *TheoryExampleConstants("e3", 1.2);
  const LemmaCheckReport report = RunLemmaChecks(*p, k, o);
  const CheckResult* c = Find(report, "DiA-3", "provable");
  ASSERT_NE(c, nullptr);
  ASSERT_EQ(c->samples, 0);
  EXPECT_GT(c->skipped, 0);
  EXPECT_EQ(c->status, CheckStatus::kNotChecked);
  EXPECT_NE(c->status_reason.find("no state evaluated"), std::string::npos) << c->status_reason;
}

// The constants ball needs only the method's own excursions (docs/theory.md 2.4 item 1, the main
// job's "Rc fixed point"): OBC max{delta (Mtilde + qbar), ebar}; DiA adds r; InfC ebar + alpha^2 LipL.
TEST(VacuousChecksTest, EnlargementMarginFollowsTheMethod) {
  EXPECT_EQ(EnlargementMargin(Method::kObc, 0.125, 2, 0.0625, 0.5, 0.5, 1, 8), 0.3125);
  EXPECT_EQ(EnlargementMargin(Method::kDia, 0.125, 2, 0.0625, 0.5, 0.5, 1, 8), 0.5);
  EXPECT_EQ(EnlargementMargin(Method::kInfc, 0.125, 2, 0.0625, 0.5, 0.5, 1, 8), 8.0625);
  EXPECT_TRUE(std::isnan(EnlargementMargin(Method::kObc, 0.125, std::nan(""), 0, 0, 0, 0, 0)));
}

// The closed-form constants sit on a ball that satisfies the fixed point for the method.
TEST(VacuousChecksTest, TheoryConstantsSatisfyTheFixedPoint) {
  for (const char* name : {"e1", "e2", "e3", "e4", "e5"})
    for (Method m : {Method::kDia, Method::kObc, Method::kInfc}) {
      const LemmaConstants k = *TheoryExampleConstantsAtFixedPoint(name, m, 0.01, 1e-4, 1e-3, 0.01, 0.1);
      EXPECT_LE(EnlargementMargin(m, 0.01, k.Mtilde, 1e-4, 1e-3, 0.01, 0.1, k.LipL), k.Rc - k.Sstar) << name;
      EXPECT_LE(k.Rc - k.Sstar, 1.01 * EnlargementMargin(m, 0.01, k.Mtilde, 1e-4, 1e-3, 0.01, 0.1, k.LipL)) << name;
    }
}

}  // namespace
}  // namespace fbv::verify
