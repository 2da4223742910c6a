// ENDI throughput (goals of issue 2): double L >= 1e6/s per core, interval enclosures of L over a
// small box >= 1e5/s; the same for the decay rate (double DecayAt, interval EncloseDini with a fixed
// u). Run with --benchmark_repetitions=3 for the noise.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "bounds/decay.h"
#include "clf/endi_problem.h"

namespace {

using fbv::bounds::Interval;
using fbv::bounds::IVec;
using fbv::bounds::Vec;

std::vector<Vec> Points(int n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> U(-1.2, 1.2);
  std::vector<Vec> pts;
  for (int k = 0; k < n; ++k) {
    Vec x(5);
    for (int i = 0; i < 5; ++i) x[i] = U(rng);
    pts.push_back(x);
  }
  return pts;
}

/// Boxes of half-width `w` around random points of the case-study ball.
std::vector<IVec> Boxes(int n, double w) {
  std::vector<IVec> boxes;
  for (const Vec& c : Points(n)) {
    IVec b(5);
    for (int i = 0; i < 5; ++i) b[i] = Interval(c[i] - w, c[i] + w);
    boxes.push_back(b);
  }
  return boxes;
}

void BM_EndiL_Double(benchmark::State& state) {
  const fbv::clf::EndiProblem p;
  const std::vector<Vec> pts = Points(1024);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(p.L(pts[i++ & 1023]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EndiL_Double);

void BM_EndiEvalL_AllMinimizers(benchmark::State& state) {
  const fbv::clf::EndiProblem p;
  const std::vector<Vec> pts = Points(1024);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(p.EvalL(pts[i++ & 1023]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EndiEvalL_AllMinimizers);

void BM_EndiEncloseL_Box(benchmark::State& state) {
  const fbv::clf::EndiProblem p;
  const double w = state.range(0) * 1e-4;  // half-width
  const std::vector<IVec> boxes = Boxes(256, w);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(p.EncloseL(boxes[i++ & 255]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EndiEncloseL_Box)->Arg(1)->Arg(10)->Arg(100);
// Both cores, as the branch and bound uses them (items per second summed over the threads).
BENCHMARK(BM_EndiEncloseL_Box)->Arg(1)->Arg(100)->Threads(2)->UseRealTime();

void BM_EndiDecayAt_Double(benchmark::State& state) {
  const fbv::clf::EndiProblem p;
  const std::vector<Vec> pts = Points(1024);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(fbv::bounds::DecayAt(p, pts[i++ & 1023]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EndiDecayAt_Double);

void BM_EndiEncloseDini_BoxFixedU(benchmark::State& state) {
  const fbv::clf::EndiProblem p;
  const double w = state.range(0) * 1e-4;
  const std::vector<IVec> boxes = Boxes(256, w);
  IVec u(2);
  u << Interval(1.0), Interval(-1.0);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(p.EncloseDini(boxes[i++ & 255], u));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EndiEncloseDini_BoxFixedU)->Arg(1)->Arg(10);

}  // namespace
