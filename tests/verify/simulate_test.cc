// Sample-and-hold simulation: exact ENDI flow against odeint, seeded noise shared by all
// methods, initial states, metrics.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "clf/registry.h"
#include "verify/simulate.h"

namespace fbv::verify {
namespace {

TEST(SimulateTest, ExactEndiFlowMatchesOdeint) {
  const auto p = clf::MakeProblem("endi");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uni(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    Vec x(5), u(2), q(5);
    for (int j = 0; j < 5; ++j) x[j] = uni(rng), q[j] = uni(rng) / 2;
    for (int j = 0; j < 2; ++j) u[j] = uni(rng) / 1.5;
    const Vec a = FlowOneStep(*p, x, u, q, 0.5, Integrator::kExact);
    const Vec b = FlowOneStep(*p, x, u, q, 0.5, Integrator::kOdeint);
    EXPECT_LT((a - b).norm(), 1e-8) << x.transpose();
  }
}

TEST(SimulateTest, NoiseIsSeededAndInTheBall) {
  for (int k = 0; k < 100; ++k) {
    const Vec e = NoiseSample(5, 7, 3, k, 0, false);
    EXPECT_LE(e.norm(), 1.0);
    EXPECT_EQ(e, NoiseSample(5, 7, 3, k, 0, false));
    EXPECT_NE(e, NoiseSample(5, 7, 3, k, 1, false));
    EXPECT_NEAR(NoiseSample(5, 7, 3, k, 1, true).norm(), 1.0, 1e-14);
  }
}

TEST(SimulateTest, InitialStatesHaveNormSAndStartWithThePaperState) {
  const double S = std::sqrt(1.31);
  const auto states = InitialStates(5, S, 20, 1);
  ASSERT_EQ(states.size(), 20u);
  for (const Vec& x : states) EXPECT_NEAR(x.norm(), S, 1e-14);
  Vec paper(5);
  paper << -1, 0.5, 0.2, 0.1, 0.1;
  EXPECT_LT((states[0] - paper).norm(), 1e-14);
  EXPECT_EQ(states, InitialStates(5, S, 20, 1));
}

TEST(SimulateTest, MetricsOfIdenticalRunsHaveZeroSpread) {
  const auto p = clf::MakeProblem("endi");
  SimulationOptions o;
  o.method = Method::kObc;
  o.controller.delta = 0.25;
  o.T = 5;
  Vec x0(5);
  x0 << -1, 0.5, 0.2, 0.1, 0.1;
  o.initial_states = {x0, x0, x0};
  o.runs = 3;
  const SimulationResult r = Simulate(*p, o);
  EXPECT_EQ(r.times.size(), 21u);
  EXPECT_NEAR(r.D, 0.0, 1e-15);
  EXPECT_NEAR(r.M, r.runs[0].final_norm, 1e-15);
  EXPECT_NEAR(r.mean_norm[0], std::sqrt(1.31), 1e-14);
}

TEST(SimulateTest, NominalObcDecreasesTheClfOnEndi) {
  const auto p = clf::MakeProblem("endi");
  SimulationOptions o;
  o.method = Method::kObc;
  o.controller.delta = 0.25;
  o.runs = 4;
  const SimulationResult r = Simulate(*p, o);
  for (const RunResult& run : r.runs) {
    EXPECT_FALSE(run.diverged);
    EXPECT_LT(p->L(run.samples.back()), 0.1 * p->L(run.samples.front()));
  }
}

TEST(SimulateTest, SameNoiseForEveryMethodAndZeroNoiseIsNominal) {
  const auto p = clf::MakeProblem("e4");
  SimulationOptions o;
  o.controller.delta = 0.1;
  o.T = 2;
  o.runs = 2;
  o.ebar = 0.05;
  o.qbar = 0.05;
  const SimulationResult a = Simulate(*p, o);
  const SimulationResult b = Simulate(*p, o);
  EXPECT_EQ(a.runs[1].samples.back(), b.runs[1].samples.back());
  o.ebar = o.qbar = 0;
  const SimulationResult c = Simulate(*p, o);
  EXPECT_NE(a.runs[1].samples.back(), c.runs[1].samples.back());
  EXPECT_EQ(c.integrator, "odeint-dopri5");
}

TEST(SimulateTest, BadOptionsAreUsageErrors) {
  const auto p = clf::MakeProblem("endi");
  SimulationOptions o;
  o.controller.delta = -1;
  EXPECT_ANY_THROW(Simulate(*p, o));
  o.controller.delta = 0.25;
  o.ebar = -0.1;
  EXPECT_ANY_THROW(Simulate(*p, o));
}

// DiA at delta = 0.5 escapes from seeded state 8 (docs/reproduction.md 3, max L 1.87e5): a bound on L
// stops the run as diverged at the first sample above it; a bounded run is not touched.
TEST(SimulateTest, DivergenceBoundOnLStopsEscapingRunsOnly) {
  const auto p = clf::MakeProblem("endi");
  SimulationOptions o;
  o.method = Method::kDia;
  o.controller.delta = 0.5;
  o.T = 20;
  const std::vector<Vec> states = InitialStates(5, p->defaults().S, 9, 1);
  o.initial_states = {states[8], states[0]};
  o.threads = 1;
  const SimulationResult free_run = Simulate(*p, o);
  o.divergence_L = 1e4;
  const SimulationResult stopped = Simulate(*p, o);
  EXPECT_FALSE(free_run.runs[0].diverged);
  ASSERT_TRUE(stopped.runs[0].diverged);
  const RunResult& r = stopped.runs[0];
  EXPECT_LT(r.samples.size(), free_run.runs[0].samples.size());
  EXPECT_GT(p->L(r.samples.back()), 1e4);
  for (std::size_t k = 0; k + 1 < r.samples.size(); ++k) EXPECT_LE(p->L(r.samples[k]), 1e4);
  for (std::size_t k = 0; k < r.samples.size(); ++k) EXPECT_EQ(r.samples[k], free_run.runs[0].samples[k]);
  EXPECT_FALSE(stopped.runs[1].diverged);
  EXPECT_EQ(stopped.runs[1].samples.back(), free_run.runs[1].samples.back());
  const TargetReach t = CountTargetReach(stopped, p->defaults().s);
  EXPECT_EQ(t.diverged, 1);
  EXPECT_EQ(t.first_failing_run, 0);
}

}  // namespace
}  // namespace fbv::verify
