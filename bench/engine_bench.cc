// The branch-and-bound engine (bounds/engine/) on objectives with known extrema: boxes and
// seconds for each bounding form, splitter and contractor, on 1 and 2 threads, and the break-even
// box cost below which 2 threads are slower than 1. Timing only, never a gate; the enclosures
// themselves are checked in tests/bounds/engine_test.cc.
//
//   build/bin/engine_bench --benchmark_filter=Targets     the engine targets (E4 LipL, wbar)
//   build/bin/engine_bench --benchmark_filter=BreakEven   serial versus parallel rounds
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "bounds/branch_and_bound.h"
#include "tests/bounds/engine_objectives.h"

namespace fbv::bounds {
namespace {

enum Problem { kE4LipL, kLipLCross, kWbar1D, kWbar2D, kWbar3D };
const char* Name(int p) {
  static const char* names[] = {"E4-LipL", "LipL-P2", "wbar-1D", "wbar-2D", "wbar-3D"};
  return names[p];
}

struct Case {
  Objective f;
  Region region;
  bool maximize;
};

Case Make(int p) {
  switch (p) {
    case kE4LipL: return {test::E4LipL(), Region::Ball(2, 1.0), true};
    case kLipLCross: {
      Mat P(2, 2);
      P << 1, 0.5, 0.5, 2;
      return {test::GradientNormOfQuadratic(P), Region::Ball(2, 1.0), true};
    }
    case kWbar1D: return {test::WbarIntegrator1D(), Region::Annulus(1, 0.1, 1.0), false};
    case kWbar2D: return {test::WbarDoubleIntegrator(), Region::Annulus(2, 0.1, 1.0), false};
    default: return {test::WbarChain3(), Region::Annulus(3, 0.1, 1.0), false};
  }
}

// Arguments: problem, form (0 natural, 1 centred, 2 second-order), splitter (0 widest, 1 smear),
// contractors (0 none, 1 norm, 2 norm + monotonicity, 3 and bound), threads.
void BM_Engine(benchmark::State& state) {
  const int p = static_cast<int>(state.range(0));
  const Case c = Make(p);
  BnbOptions o;
  o.rel_tol = p == kWbar3D ? 1e-4 : 1e-6;  // 3-D: a coarser gap, so that every policy finishes
  o.abs_tol = 0.0;
  o.max_boxes = p == kWbar3D ? 500000 : 2000000;
  o.max_seconds = std::numeric_limits<double>::infinity();
  o.form = static_cast<BoundingForm>(state.range(1));
  o.splitter = static_cast<Splitter>(state.range(2));
  if (state.range(3) >= 1) o.contractors.push_back(NormContractor());
  if (state.range(3) >= 2) o.contractors.push_back(MonotonicityContractor());
  if (state.range(3) >= 3) o.contractors.push_back(BoundContractor());
  const int threads = static_cast<int>(state.range(4));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  o.parallel = threads > 1;
  BnbResult r;
  for (auto _ : state) r = c.maximize ? Maximize(c.f, c.region, o) : Minimize(c.f, c.region, o);
  state.SetLabel(std::string(Name(p)) + " " + ToString(o.form) + " " + ToString(o.splitter) + " c" +
                 std::to_string(state.range(3)) + " " + ToString(r.stop));
  state.counters["boxes"] = static_cast<double>(r.boxes_processed);
  state.counters["lo"] = r.enclosure.lower();
  state.counters["hi"] = r.enclosure.upper();
  state.counters["rel_gap"] = Width(r.enclosure) / std::max(std::abs(r.enclosure.lower()), 1e-300);
  state.counters["par_rounds"] = static_cast<double>(r.parallel_rounds);
}

void EngineArgs(benchmark::internal::Benchmark* b) {
  for (int p : {kE4LipL, kLipLCross, kWbar1D, kWbar2D, kWbar3D})
    for (int form : {1, 2})
      for (int split : {0, 1})
        for (int con : {0, 2, 3})
          for (int threads : {1, 2}) b->Args({p, form, split, con, threads});
  for (int p : {kE4LipL, kWbar2D}) b->Args({p, 0, 0, 0, 1});  // natural form, for reference
}
BENCHMARK(BM_Engine)->Apply(EngineArgs)->Unit(benchmark::kMillisecond)->Iterations(1);

// The engine targets of issue 15 with the policies that reach them.
void BM_Targets(benchmark::State& state) { BM_Engine(state); }
BENCHMARK(BM_Targets)
    ->Args({kE4LipL, 2, 0, 3, 1})
    ->Args({kE4LipL, 2, 0, 3, 2})
    ->Args({kWbar1D, 1, 0, 0, 1})
    ->Args({kWbar2D, 1, 1, 2, 1})
    ->Args({kWbar2D, 1, 1, 2, 2})
    ->Args({kWbar3D, 1, 1, 3, 1})
    ->Args({kWbar3D, 1, 1, 3, 2})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// E4 LipL against the tolerance 10^-k: boxes for the centred and the second-order forms (with the
// norm contractor, and with the bound contractor too when the third argument is 1), to see the
// order of convergence. Arguments: k, form, bound.
void BM_E4Tolerance(benchmark::State& state) {
  BnbOptions o;
  o.rel_tol = std::pow(10.0, -static_cast<double>(state.range(0)));
  o.abs_tol = 0.0;
  o.max_boxes = 4000000;
  o.max_seconds = std::numeric_limits<double>::infinity();
  o.form = static_cast<BoundingForm>(state.range(1));
  o.contractors.push_back(NormContractor());
  if (state.range(2)) o.contractors.push_back(BoundContractor());
  BnbResult r;
  for (auto _ : state) r = Maximize(test::E4LipL(), Region::Ball(2, 1.0), o);
  state.SetLabel(ToString(o.form) + (state.range(2) ? " +bound " : " ") + ToString(r.stop));
  state.counters["boxes"] = static_cast<double>(r.boxes_processed);
  state.counters["hi"] = r.enclosure.upper();
}
BENCHMARK(BM_E4Tolerance)->ArgsProduct({{4, 5, 6, 7, 8}, {1, 2}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(1);

// Break-even: an objective whose evaluation costs `work` dependent multiply-adds (about 1.3 ns
// each), 20,000 boxes on a 2-D box, serial rounds (threads = 1) versus parallel rounds forced
// (parallel_min_round_seconds = 0, threads = 2). The smallest cost at which the second is faster
// is the break-even that BnbOptions::parallel_min_round_seconds encodes; us_per_box is wall time.
void BM_BreakEven(benchmark::State& state) {
  const long work = state.range(0);
  const int threads = static_cast<int>(state.range(1));
  Objective f;
  f.enclose = [work](const IVec& b) {
    volatile double seed = 1.0;
    double x = seed;
    for (long k = 0; k < work; ++k) x = x * 1.0000001 + 1e-9;
    return sin(b[0]) * cos(b[1]) + Interval(0.0) * Interval(std::min(x, 1.0));
  };
  IVec box(2);
  box << Interval(-3.0, 3.0), Interval(-3.0, 3.0);
  BnbOptions o;
  o.rel_tol = 0.0;
  o.abs_tol = 0.0;
  o.max_boxes = 20000;
  o.max_seconds = std::numeric_limits<double>::infinity();
  o.parallel = threads > 1;
  o.parallel_min_round_seconds = state.range(2) ? BnbOptions{}.parallel_min_round_seconds : 0.0;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  BnbResult r;
  for (auto _ : state) r = Maximize(f, Region::Box(box), o);
  state.counters["us_per_box"] = 1e6 * r.seconds / static_cast<double>(r.boxes_processed);
  state.counters["par_rounds"] = static_cast<double>(r.parallel_rounds);
}
BENCHMARK(BM_BreakEven)
    ->ArgsProduct({{0, 100, 300, 1000, 3000, 10000}, {1, 2}, {0}})
    ->ArgsProduct({{0, 100, 300, 1000, 3000, 10000}, {2}, {1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace fbv::bounds
