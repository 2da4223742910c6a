// Scaling with the dimension (issue 15, item 5), never a gate: a chain of n integrators and a random
// linear system with the LQR quadratic CLF (tests/test_utilities/linear_problems.h), n = 2, 3, 4, 6, 8.
//   build/bin/scaling_bench --benchmark_filter=Certify    time to the verdict (CLI defaults, 2 cores)
//   build/bin/scaling_bench --benchmark_filter=Wbar       the wbar search alone (radial reduction on/off)
// Counters: verdict (0 CERTIFIED, 1 REFUTED, 2 INCONCLUSIVE), seconds, wbar_lo, wbar_rel_gap, boxes.
// The enclosures themselves are checked by tests/bounds/decay_structure_test.cc.
#include <benchmark/benchmark.h>

#include <cmath>

#include "bounds/certify.h"
#include "bounds/decay.h"
#include "tests/test_utilities/linear_problems.h"

namespace {

using namespace fbv;

testing::LinearQuadratic Generated(int kind, int n) {
  return kind == 0 ? testing::IntegratorChain(n) : testing::RandomLinear(n);
}

/// Time to the verdict of `bounds-check --problem <generated>` with the CLI defaults (method obc,
/// budget 8 s, tol 1e-3) on all cores. Arguments: kind (0 chain, 1 random), n.
void BM_CertifyLinearQuadratic(benchmark::State& state) {
  const testing::LinearQuadraticProblem p(Generated(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
  bounds::CertifyOptions o;
  for (auto _ : state) {
    const bounds::CertifyResult r = bounds::Certify(p, o);
    state.counters["verdict"] = static_cast<double>(r.certificate.verdict);
    state.counters["seconds"] = r.seconds;
    const auto& w = r.quantities.wbar;
    state.counters["wbar_lo"] = w.ok() ? w.enclosure.lower() : -1.0;
    state.counters["wbar_seconds"] = w.seconds;
    state.SetLabel(p.name() + " " + bounds::ToString(r.certificate.verdict) + " " + r.certificate.reason);
  }
}
BENCHMARK(BM_CertifyLinearQuadratic)
    ->ArgsProduct({{0, 1}, {2, 3, 4, 6, 8}})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

/// The wbar search alone on sstar-like annuli 0.05 S <= |x| <= 1.2 S: Arguments: kind, n, reduction
/// (1: bounds::MinimizeDecayRate; 0: plain branch and bound of EncloseDecayRateOnBox on the annulus,
/// 2 M boxes or 10 s).
void BM_WbarLinearQuadratic(benchmark::State& state) {
  const testing::LinearQuadratic q = Generated(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const testing::LinearQuadraticProblem p(q);
  bounds::BnbOptions o;
  o.rel_tol = 1e-3;
  o.abs_tol = 0.0;
  o.max_seconds = 10.0;
  const double a = 0.05 * q.S, R = 1.2 * q.S;
  for (auto _ : state) {
    bounds::BnbResult r;
    if (state.range(2) != 0) {
      r = bounds::MinimizeDecayRate(p, a, R, o);
    } else {
      bounds::Objective f;
      f.enclose = [&p](const bounds::IVec& b) { return bounds::EncloseDecayRateOnBox(p, b); };
      r = bounds::Minimize(f, bounds::Region::Annulus(p.n(), a, R), o);
    }
    state.counters["wbar_lo"] = r.enclosure.lower();
    state.counters["wbar_rel_gap"] = (r.enclosure.upper() - r.enclosure.lower()) / std::abs(r.enclosure.upper());
    state.counters["boxes"] = static_cast<double>(r.boxes_processed);
    state.counters["seconds"] = r.seconds;
  }
}
BENCHMARK(BM_WbarLinearQuadratic)
    ->ArgsProduct({{0, 1}, {2, 3, 4, 6, 8}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
