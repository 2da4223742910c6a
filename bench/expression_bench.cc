// The compiled expression language against the hand-written templated ENDI model (issue 6):
// examples/endi.yaml (a Program interpreted over the scalar type) vs clf::EndiProblem.
//  - G: one evaluation of G(x; lambda), double and interval (the model itself);
//  - L / EncloseL through the generic MinTypeProblem algorithms, with the file's G and with the
//    hand-written G (same algorithm, so the ratio is the cost of interpretation);
//  - L / EncloseL of the built-in's exact specialised methods, for reference.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "clf/endi_problem.h"
#include "clf/min_type_problem.h"
#include "clf/problem_file.h"

namespace {

using fbv::bounds::Interval;
using fbv::bounds::IVec;
using fbv::bounds::Vec;

const fbv::clf::MinTypeProblem& File() {
  // bench/ targets get no FBV_SOURCE_DIR; the example sits beside this file's folder.
  static const auto p = fbv::clf::LoadProblemFile(
      (std::filesystem::path(__FILE__).parent_path().parent_path() / "examples" / "endi.yaml").string());
  return dynamic_cast<const fbv::clf::MinTypeProblem&>(*p);
}
const fbv::clf::EndiProblem& Builtin() {
  static const fbv::clf::EndiProblem p;
  return p;
}

std::vector<Vec> Points() {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> N(0.0, 0.5);
  std::vector<Vec> xs;
  for (int k = 0; k < 64; ++k) {
    Vec x(5);
    for (int i = 0; i < 5; ++i) x[i] = N(rng);
    xs.push_back(x);
  }
  return xs;
}

IVec Box(const Vec& x, double r) {
  IVec b(x.size());
  for (int i = 0; i < x.size(); ++i) b[i] = Interval(x[i] - r, x[i] + r);
  return b;
}

template <bool kFile>
void BM_G_Double(benchmark::State& state) {
  const auto xs = Points();
  const fbv::clf::MinTypeProblem& p = kFile ? File() : static_cast<const fbv::clf::MinTypeProblem&>(Builtin());
  std::size_t k = 0;
  for (auto _ : state) {
    const Vec& x = xs[k++ % xs.size()];
    benchmark::DoNotOptimize(p.EvalG(x, 0.1 * static_cast<double>(k % 63)));
  }
}
BENCHMARK(BM_G_Double<true>)->Name("G_double/file");
BENCHMARK(BM_G_Double<false>)->Name("G_double/builtin");

template <bool kFile>
void BM_G_Interval(benchmark::State& state) {
  const auto xs = Points();
  const fbv::clf::MinTypeProblem& p = kFile ? File() : static_cast<const fbv::clf::MinTypeProblem&>(Builtin());
  std::size_t k = 0;
  for (auto _ : state) {
    const IVec box = Box(xs[k % xs.size()], 1e-3);
    const double l = 0.1 * static_cast<double>(k++ % 63);
    benchmark::DoNotOptimize(p.EncloseG(box, Interval(l, l + 0.01)));
  }
}
BENCHMARK(BM_G_Interval<true>)->Name("G_interval/file");
BENCHMARK(BM_G_Interval<false>)->Name("G_interval/builtin");

template <int kWhich>  // 0 file (generic algorithm), 1 built-in G through the generic algorithm, 2 built-in exact
void BM_L_Double(benchmark::State& state) {
  const auto xs = Points();
  std::size_t k = 0;
  for (auto _ : state) {
    const Vec& x = xs[k++ % xs.size()];
    if constexpr (kWhich == 0) benchmark::DoNotOptimize(File().L(x));
    if constexpr (kWhich == 1) benchmark::DoNotOptimize(Builtin().MinTypeProblem::EvalL(x).value);
    if constexpr (kWhich == 2) benchmark::DoNotOptimize(Builtin().L(x));
  }
}
BENCHMARK(BM_L_Double<0>)->Name("L_double/file_generic");
BENCHMARK(BM_L_Double<1>)->Name("L_double/builtin_generic");
BENCHMARK(BM_L_Double<2>)->Name("L_double/builtin_exact");

template <int kWhich>
void BM_EncloseL(benchmark::State& state) {
  const auto xs = Points();
  std::size_t k = 0;
  for (auto _ : state) {
    const IVec box = Box(xs[k++ % xs.size()], 1e-3);
    if constexpr (kWhich == 0) benchmark::DoNotOptimize(File().EncloseL(box));
    if constexpr (kWhich == 1) benchmark::DoNotOptimize(Builtin().MinTypeProblem::EncloseL(box));
    if constexpr (kWhich == 2) benchmark::DoNotOptimize(Builtin().EncloseL(box));
  }
}
BENCHMARK(BM_EncloseL<0>)->Name("EncloseL/file_generic");
BENCHMARK(BM_EncloseL<1>)->Name("EncloseL/builtin_generic");
BENCHMARK(BM_EncloseL<2>)->Name("EncloseL/builtin_exact");

}  // namespace
