// A certified point of the local construction (docs/theory.md 10.3) simulated with its certified
// input table under worst-case-like noise: the claim (L <= c + Delta_t throughout, Omega_{ell +
// Delta} reached within N = ceil((c - ell) / gamma) samples, then |x(t)| <= s for good) is never
// violated. A simulated violation at a certified point is a bug of the certificate.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "bounds/constructions/local/local_construction.h"
#include "clf/registry.h"
#include "verify/simulate.h"
#include "verify/table_controller.h"

namespace fbv::verify {
namespace {

using bounds::Interval;

std::unique_ptr<bounds::Problem> SinProblem() {
  const auto path = std::filesystem::temp_directory_path() / "fbv_local_sinx.yaml";
  std::ofstream(path) << "name: sinx\nstate: [x]\ninput: [u]\ninput_box: [[-1, 1]]\n"
                         "dynamics:\n  - sin(x) + u\nclf:\n  expression: x^2\n"
                         "defaults: {S: 0.8, s: 0.4, delta: 0.1}\n";
  return clf::MakeProblem(path.string());
}

/// Worst-case-like noise: e and q pushing away from the origin (against the decay), or with
/// random signs, or the opposite; q piecewise constant on quarters of the period.
void CheckClaim(const bounds::Problem& p, const bounds::local::LocalResult& r, double ebar, double qbar,
                int runs, unsigned seed) {
  const double delta = r.result.delta.upper();
  const auto& table = r.table;
  std::atomic<long> outside{0};
  TableController kappa(table, &outside);
  const double c = r.c, ell = r.ell, Delta = r.Delta, Dt = r.Delta_t, s = r.result.region.s.upper();
  const int N = static_cast<int>(std::ceil((c - ell) / r.gamma));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const double S = r.result.region.S.upper();
  long violations = 0;
  for (int run = 0; run < runs; ++run) {
    Vec x(1);
    x[0] = (run % 4 == 0) ? S * (run % 8 == 0 ? 1.0 : -1.0) : S * uni(rng);
    const int mode = run % 3;
    bool reached = false;
    int after = 0;  // steps simulated after reaching Omega_{ell + Delta} (60 suffice to test "for good")
    for (int k = 0; k < N + 60 && after < 60; ++k) {
      if (reached) ++after;
      const double away = x[0] >= 0 ? 1.0 : -1.0;
      const double e = mode == 0 ? ebar * away : (mode == 1 ? -ebar * away : ebar * (uni(rng) > 0 ? 1 : -1));
      Vec xhat = x;
      xhat[0] += e;
      const Vec u = kappa.Compute(xhat).u;
      if (p.L(x) <= ell + Delta + 1e-12) reached = true;
      if (k >= N && !reached) ++violations;
      for (int piece = 0; piece < 4; ++piece) {
        Vec q(1);
        q[0] = mode == 2 ? qbar * (uni(rng) > 0 ? 1 : -1) : qbar * (x[0] >= 0 ? 1.0 : -1.0);
        x = FlowOneStep(p, x, u, q, delta / 4, Integrator::kOdeint);
        const double L = p.L(x);
        if (L > c + Dt + 1e-9) ++violations;
        if (reached && std::abs(x[0]) > s + 1e-9) ++violations;
      }
    }
    EXPECT_TRUE(reached) << "run " << run;
  }
  EXPECT_EQ(violations, 0);
  EXPECT_EQ(outside.load(), 0);
}

TEST(LocalTableSimulation, CertifiedSinPointNeverViolated) {
  const auto p = SinProblem();
  bounds::local::LocalOptions o;
  o.S = Interval(0.8);
  o.s = Interval(0.4);
  o.ebar = Interval(0.05);
  o.qbar = Interval(0.05);
  o.max_cells = 20000;
  const auto best = bounds::local::LargestCertifiedDelta(*p, o, 0.02, 1.0, 5);
  ASSERT_TRUE(best.has_value());
  ASSERT_EQ(best->result.certificate.verdict, bounds::Verdict::kCertified);
  // The paper's construction gives delta <= 0.0036 here (issue 12); the local one much more.
  EXPECT_GT(best->result.delta.lower(), 0.05);
  CheckClaim(*p, *best, 0.05, 0.05, 3000, 7);
}

TEST(LocalTableSimulation, TableRoundTripsThroughJsonAndSimulate) {
  const auto p = SinProblem();
  bounds::local::LocalOptions o;
  o.S = Interval(0.8);
  o.s = Interval(0.4);
  o.ebar = Interval(0.05);
  o.qbar = Interval(0.05);
  o.delta = Interval(0.1);
  o.max_cells = 20000;
  const auto r = bounds::local::CertifyLocal(*p, o);
  ASSERT_EQ(r.result.certificate.verdict, bounds::Verdict::kCertified) << r.result.certificate.reason;
  const auto table = ParseInputTable(r.table.ToJson(), "test");
  ASSERT_EQ(table.cells.size(), r.table.cells.size());
  for (size_t i = 0; i < table.cells.size(); ++i) {
    EXPECT_EQ(table.cells[i].u, r.table.cells[i].u);
    EXPECT_EQ(table.cells[i].box[0].lower(), r.table.cells[i].box[0].lower());
    EXPECT_EQ(table.cells[i].box[0].upper(), r.table.cells[i].box[0].upper());
  }
  SimulationOptions so;
  so.controller.delta = 0.1;
  so.ebar = 0.05;
  so.qbar = 0.05;
  so.noise_on_sphere = true;
  so.runs = 1000;
  so.T = 10.0;
  so.S = 0.8;
  so.threads = 2;
  std::atomic<long> outside{0};
  so.make_controller = [&] { return std::make_unique<TableController>(table, &outside); };
  const SimulationResult sim = Simulate(*p, so);
  for (const RunResult& run : sim.runs) {
    EXPECT_LE(run.final_norm, 0.4);
    for (double L : run.L) EXPECT_LE(L, r.c + r.Delta_t + 1e-9);
  }
  EXPECT_EQ(outside.load(), 0);
}

}  // namespace
}  // namespace fbv::verify
