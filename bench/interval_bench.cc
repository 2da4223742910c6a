// Operations per second of the interval scalar: Interval (a rounding-mode switch per operation)
// against FastInterval inside one UpwardScope, with double as the baseline.
//   build-<name>/bin/interval_bench --benchmark_min_time=0.2
// items_per_second is the figure to read (one item = one operation on one operand pair).

#include <benchmark/benchmark.h>

#include <optional>
#include <random>
#include <type_traits>
#include <vector>

#include "bounds/interval.h"

namespace fbv::bounds {
namespace {

constexpr int kN = 256;

template <typename T>
T Make(double lo, double hi) {
  if constexpr (std::is_same_v<T, double>) {
    return lo;
  } else {
    return T(lo, hi, true);
  }
}

template <typename T>
struct Data {
  std::vector<T> x, y, out;
  Data() {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(0.5, 2.0);
    for (int i = 0; i < kN; ++i) {
      const double a = u(rng), b = u(rng);
      x.push_back(Make<T>(a, a + 1e-3));
      y.push_back(Make<T>(b, b + 1e-3));
    }
    out.resize(kN, Make<T>(0.0, 0.0));
  }
};

/// FastInterval needs an UpwardScope for the whole timing loop; Interval and double need none.
template <typename T>
std::optional<UpwardScope> ScopeFor() {
  std::optional<UpwardScope> scope;
  if constexpr (std::is_same_v<T, FastInterval>) scope.emplace();
  return scope;
}

template <typename T, typename Op>
void Run(benchmark::State& state, Op op) {
  Data<T> d;
  auto scope = ScopeFor<T>();
  for (auto _ : state) {
    for (int i = 0; i < kN; ++i) d.out[i] = op(d.x[i], d.y[i]);
    benchmark::DoNotOptimize(d.out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kN);
}

template <typename T>
void BM_Add(benchmark::State& s) { Run<T>(s, [](const T& a, const T& b) { return a + b; }); }
template <typename T>
void BM_Mul(benchmark::State& s) { Run<T>(s, [](const T& a, const T& b) { return a * b; }); }
template <typename T>
void BM_Div(benchmark::State& s) { Run<T>(s, [](const T& a, const T& b) { return a / b; }); }
template <typename T>
void BM_Sin(benchmark::State& s) {
  Run<T>(s, [](const T& a, const T&) { using std::sin; return sin(a); });
}
template <typename T>
void BM_Exp(benchmark::State& s) {
  Run<T>(s, [](const T& a, const T&) { using std::exp; return exp(a); });
}
/// A small expression of the kind models evaluate: a*b + sin(a) * exp(-b).
template <typename T>
void BM_Expression(benchmark::State& s) {
  Run<T>(s, [](const T& a, const T& b) { using std::exp, std::sin; return a * b + sin(a) * exp(-b); });
}

#define FBV_BENCH_ALL(BM)                 \
  BENCHMARK_TEMPLATE(BM, double);         \
  BENCHMARK_TEMPLATE(BM, Interval);       \
  BENCHMARK_TEMPLATE(BM, FastInterval);

FBV_BENCH_ALL(BM_Add)
FBV_BENCH_ALL(BM_Mul)
FBV_BENCH_ALL(BM_Div)
FBV_BENCH_ALL(BM_Sin)
FBV_BENCH_ALL(BM_Exp)
FBV_BENCH_ALL(BM_Expression)

}  // namespace
}  // namespace fbv::bounds
