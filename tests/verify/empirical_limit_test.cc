// The empirical limit and the worst-case noise (verify/empirical_limit.h): the closed form on E1,
// worst-case noise never weaker than random noise, determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "clf/problem_file.h"
#include "clf/registry.h"
#include "verify/empirical_limit.h"

namespace fbv::verify {
namespace {

EmpiricalLimitOptions E1Options(LimitParameter parameter, double delta, double ebar, double qbar) {
  EmpiricalLimitOptions o;
  o.parameter = parameter;
  o.simulation.method = Method::kObc;
  o.simulation.controller.delta = delta;
  o.simulation.ebar = ebar;
  o.simulation.qbar = qbar;
  o.simulation.T = 40;
  o.simulation.runs = 4;
  o.simulation.S = 1.0;
  o.simulation.worst_case_noise = true;
  o.s = 0.4;
  return o;
}

// E1 under OBC: the worst case one step reaches is |x_{k+1}| = ebar + delta qbar (the file comment of
// verify/empirical_limit.h), so the runs stay in B_s iff ebar + delta qbar <= s.
TEST(EmpiricalLimitTest, E1DeltaLimitIsTheClosedForm) {
  const auto p = clf::MakeProblem("e1");
  const EmpiricalLimit r = FindEmpiricalLimit(*p, E1Options(LimitParameter::kDelta, 0.1, 0.05, 0.1));
  const double exact = (0.4 - 0.05) / 0.1;  // 3.5
  ASSERT_TRUE(r.bracketed);
  EXPECT_FALSE(r.lo_fails);
  EXPECT_LE(r.limit, exact + 1e-9);
  EXPECT_GE(r.failing, exact - 1e-9);
  EXPECT_LE(r.failing - r.limit, 1e-3 * r.limit + 1e-12);
  EXPECT_EQ(r.noise, "worst-case");
  EXPECT_EQ(r.runs, 4);
}

TEST(EmpiricalLimitTest, E1EbarLimitIsTheClosedForm) {
  const auto p = clf::MakeProblem("e1");
  const EmpiricalLimit r = FindEmpiricalLimit(*p, E1Options(LimitParameter::kEbar, 1.0, 0.0, 0.1));
  const double exact = 0.4 - 1.0 * 0.1;  // 0.3
  ASSERT_TRUE(r.bracketed);
  EXPECT_LE(r.limit, exact + 1e-9);
  EXPECT_GE(r.failing, exact - 1e-9);
  EXPECT_LE(r.failing - r.limit, 1e-3 * r.limit + 1e-12);
}

// Without disturbance E1's OBC loop is deadbeat on the measurement and converges for every delta:
// the search reports no limit up to the end of its scan (T/4 = 10).
TEST(EmpiricalLimitTest, E1WithoutDisturbanceHasNoDeltaLimit) {
  const auto p = clf::MakeProblem("e1");
  const EmpiricalLimit r = FindEmpiricalLimit(*p, E1Options(LimitParameter::kDelta, 0.1, 0.05, 0.0));
  EXPECT_FALSE(r.bracketed);
  EXPECT_FALSE(r.lo_fails);
  EXPECT_DOUBLE_EQ(r.limit, 10.0);
  EmpiricalSummary sum;
  AddToSummary(r, &sum);
  EXPECT_DOUBLE_EQ(sum.delta_limit, 10.0);
  EXPECT_TRUE(sum.delta_is_lower_bound);
  EXPECT_TRUE(std::isnan(sum.ebar_limit));
}

// ebar = 0.5 > s = 0.4: the deadbeat step lands at |x| = ebar, outside B_s, at every delta.
TEST(EmpiricalLimitTest, NoiseLargerThanTheTargetFailsAtOnce) {
  const auto p = clf::MakeProblem("e1");
  EmpiricalLimitOptions o = E1Options(LimitParameter::kDelta, 0.1, 0.5, 0.0);
  const EmpiricalLimit r = FindEmpiricalLimit(*p, o);
  EXPECT_TRUE(r.lo_fails);
  EXPECT_DOUBLE_EQ(r.limit, 0.0);
}

std::vector<double> FinalL(const bounds::Problem& p, const SimulationResult& r) {
  std::vector<double> out;
  for (const RunResult& run : r.runs) out.push_back(p.L(run.samples.back()));
  return out;
}

// On E1 every step from near the target lands at |x| <= ebar + delta qbar whatever the noise, and the
// worst case lands exactly there: its final L is never below random noise's on the same seeds.
TEST(EmpiricalLimitTest, WorstCaseNoiseIsNeverWeakerThanRandomOnE1) {
  const auto p = clf::MakeProblem("e1");
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    for (bool sphere : {false, true}) {
      SimulationOptions o;
      o.method = Method::kObc;
      o.controller.delta = 0.5;
      o.ebar = 0.05, o.qbar = 0.1, o.T = 10, o.runs = 6, o.seed = seed, o.S = 1.0;
      o.noise_on_sphere = sphere;
      const auto random = FinalL(*p, Simulate(*p, o));
      o.worst_case_noise = true;
      const auto worst = FinalL(*p, Simulate(*p, o));
      for (std::size_t i = 0; i < worst.size(); ++i) {
        EXPECT_GE(worst[i], random[i] - 1e-12) << "seed " << seed << " run " << i;
        EXPECT_NEAR(std::sqrt(worst[i]), 0.05 + 0.5 * 0.1, 1e-9);
      }
    }
  }
}

// x' = sin x + u, L = x^2 (issue 12's example): the worst case ends at least as far out as random
// noise on the same seeds, in every run.
TEST(EmpiricalLimitTest, WorstCaseNoiseIsNeverWeakerThanRandomOnSine) {
  const auto p = clf::LoadProblemText(
      "name: sine\nstate: [x]\ninput: [u]\ninput_box: [[-1, 1]]\ndynamics: [sin(x) + u]\n"
      "clf:\n  expression: x^2\ndefaults: {S: 0.8, s: 0.4, delta: 0.1}\n",
      "sine.yaml");
  for (double delta : {0.1, 0.4}) {
    SimulationOptions o;
    o.method = Method::kObc;
    o.controller.delta = delta;
    o.ebar = 0.05, o.qbar = 0.05, o.T = 8, o.runs = 6, o.seed = 5;
    const auto random = FinalL(*p, Simulate(*p, o));
    o.worst_case_noise = true;
    const auto worst = FinalL(*p, Simulate(*p, o));
    for (std::size_t i = 0; i < worst.size(); ++i) EXPECT_GE(worst[i], random[i] - 1e-12) << delta << " " << i;
  }
}

TEST(EmpiricalLimitTest, IsDeterministic) {
  const auto p = clf::MakeProblem("e1");
  const EmpiricalLimitOptions o = E1Options(LimitParameter::kDelta, 0.1, 0.05, 0.1);
  const EmpiricalLimit a = FindEmpiricalLimit(*p, o);
  const EmpiricalLimit b = FindEmpiricalLimit(*p, o);
  EXPECT_EQ(a.limit, b.limit);
  EXPECT_EQ(a.failing, b.failing);
  ASSERT_EQ(a.evaluations.size(), b.evaluations.size());
  for (std::size_t i = 0; i < a.evaluations.size(); ++i) {
    EXPECT_EQ(a.evaluations[i].value, b.evaluations[i].value);
    EXPECT_EQ(a.evaluations[i].max_final_norm, b.evaluations[i].max_final_norm);
  }
  SimulationOptions s;
  s.worst_case_noise = true;
  s.ebar = 0.1, s.qbar = 0.1, s.runs = 3, s.T = 2, s.controller.delta = 0.25;
  const auto endi = clf::MakeProblem("endi");
  s.threads = 1;
  const SimulationResult r1 = Simulate(*endi, s);
  s.threads = 2;
  const SimulationResult r2 = Simulate(*endi, s);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(r1.runs[i].samples.back(), r2.runs[i].samples.back());
}

TEST(EmpiricalLimitTest, ConservatismRatio) {
  EXPECT_DOUBLE_EQ(ConservatismRatio(0.35, 3.5), 0.1);
  EXPECT_TRUE(std::isnan(ConservatismRatio(0.0, 3.5)));
  EXPECT_TRUE(std::isnan(ConservatismRatio(0.1, std::numeric_limits<double>::infinity())));
}

TEST(EmpiricalLimitTest, CountTargetReachUsesTheTail) {
  SimulationResult r;
  r.times = {0, 1, 2, 3, 4};
  RunResult in, out_late, oscillating;
  for (double v : {1.0, 0.5, 0.3, 0.2, 0.1}) in.samples.push_back(Vec::Constant(1, v));
  for (double v : {1.0, 0.5, 0.3, 0.2, 0.5}) out_late.samples.push_back(Vec::Constant(1, v));
  for (double v : {1.0, 0.2, 0.3, 0.5, 0.3}) oscillating.samples.push_back(Vec::Constant(1, v));
  for (auto* run : {&in, &out_late, &oscillating}) run->final_norm = run->samples.back().norm();
  r.runs = {in, out_late, oscillating};
  const TargetReach t = CountTargetReach(r, 0.4, 0.5);  // tail: samples 2, 3, 4
  EXPECT_EQ(t.reached, 1);
  EXPECT_EQ(t.first_failing_run, 1);
  EXPECT_DOUBLE_EQ(t.max_final_norm, 0.5);
}

}  // namespace
}  // namespace fbv::verify
