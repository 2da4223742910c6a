// Regression tests on the decay inequalities of docs/theory.md section 4.
//  - Provable rows: 0 violations on 10,000 sampled states for E1-E5 and ENDI (100,000 with
//    FBV_LONG_TESTS=1), wherever their configuration-level hypotheses hold.
//  - The seed's statements that docs/theory.md section 5 shows wrong are pinned by concrete failing
//    instances (E12's negative combined qbar, P1's empty DiA set, P3 failing in E3).
#include <gtest/gtest.h>

#include <cstdlib>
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
    return EnlargementMargin(o.controller.delta, c.Mtilde, o.ebar, o.qbar, o.controller.r, o.controller.alpha, c.LipL);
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

}  // namespace
}  // namespace fbv::verify
