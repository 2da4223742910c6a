// The compiled expression language against the hand-written templated ENDI model (issue 6:
// "no slower than 3x the hand-written templated ENDI model"). Every pair below runs the SAME work
// over the SAME scalar type; only the source of G differs:
//  - file:    examples/endi.yaml, i.e. a clf::Program interpreted over the scalar type, or for
//             double its native code (clf/native_program.h; compiled before timing);
//  - file_interpreted (Gscalar/double only): the same program, always interpreted;
//  - written: the templates of clf/endi.h.
// Gcall/EvalG/file and L_double/file run the loaded file's own program, which the warm-up
// (WarmUpFile) has pushed past kNativeCompileThreshold; run with FBV_NO_NATIVE=1 for their
// interpreted figures.
// Groups:
//  - Gscalar/<type>/{file,written}: one evaluation of G(x; lambda) over double, FastInterval
//    (inside one bounds::UpwardScope), Interval (reference), Dual<double, 5> (value and gradient
//    in x) and Dual<FastInterval, 5> (gradient enclosure). The file side calls Program::Eval with
//    the slots reused across calls, the written side endi::G(x, cos lambda, sin lambda).
//  - Gcall/<member>/{file,written}: the clf::MinTypeProblem members EvalG, EvalGradXG,
//    EvalDGDLambda, EncloseG, EncloseGradXG, EncloseDGDLambda of the loaded problem file and of
//    WrittenEndi below (which forwards to clf/endi.h, in FastInterval for enclosures, like the
//    file; its gradients are the closed forms endi::GradXG and endi::DGDLambda).
//  - L_double, EncloseL: the generic MinTypeProblem algorithms (EvalL, EncloseCover) with the
//    file's G and with WrittenEndi, which does not override EvalL, L, EncloseCover or EncloseL;
//    `builtin_exact` is clf::EndiProblem's specialised method, for reference only.
// Run with --benchmark_repetitions=3 --benchmark_report_aggregates_only=true for the noise.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <random>

#include "bounds/dual.h"
#include "clf/endi.h"
#include "clf/endi_problem.h"
#include "clf/expression.h"
#include "clf/min_type_problem.h"
#include "clf/native_program.h"
#include "clf/problem_file.h"

namespace {

using fbv::bounds::FastInterval;
using fbv::bounds::Interval;
using fbv::bounds::IVec;
using fbv::bounds::Vec;
namespace endi = fbv::clf::endi;
namespace bounds = fbv::bounds;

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

/// The hand-written G of clf/endi.h behind the MinTypeProblem interface, with none of
/// EndiProblem's specialised L algorithms: EvalL, L, EncloseL and EncloseCover are the generic
/// ones of the base class. Enclosures are computed in FastInterval inside an UpwardScope, as the
/// problem file does. The system members forward to EndiProblem (they are not timed here).
class WrittenEndi final : public fbv::clf::MinTypeProblem, public fbv::bounds::ControlAffine {
 public:
  std::string name() const override { return "endi-written"; }
  std::string description() const override { return "clf/endi.h through the generic algorithms"; }
  int n() const override { return 5; }
  int m() const override { return 2; }
  const std::vector<Interval>& input_box() const override { return Builtin().input_box(); }
  bounds::Mat InputMatrix(const Vec& x) const override { return Builtin().InputMatrix(x); }
  bounds::ProblemDefaults defaults() const override { return Builtin().defaults(); }
  Vec F(const Vec& x, const Vec& u) const override { return Builtin().F(x, u); }
  IVec F(const IVec& x, const IVec& u) const override { return Builtin().F(x, u); }
  bounds::IMat JacobianFx(const IVec& x, const IVec& u) const override { return Builtin().JacobianFx(x, u); }

  Interval lambda_range() const override { return Builtin().lambda_range(); }
  Interval lambda_inner_range() const override { return Builtin().lambda_inner_range(); }
  bool lambda_periodic() const override { return true; }
  double EvalG(const Vec& x, double lambda) const override {
    return endi::G(State(x), std::cos(lambda), std::sin(lambda));
  }
  Vec EvalGradXG(const Vec& x, double lambda) const override {
    const auto g = endi::GradXG(State(x), std::cos(lambda), std::sin(lambda));
    return Eigen::Map<const Vec>(g.data(), 5);
  }
  double EvalDGDLambda(const Vec& x, double lambda) const override {
    return endi::DGDLambda(State(x), std::cos(lambda), std::sin(lambda));
  }
  Interval EncloseG(const IVec& box, const Interval& lambda) const override {
    bounds::UpwardScope upward;
    const FastInterval l = bounds::ToFast(lambda);
    return bounds::ToInterval(endi::G(FastState(box), cos(l), sin(l)));
  }
  IVec EncloseGradXG(const IVec& box, const Interval& lambda) const override {
    IVec r(5);
    bounds::UpwardScope upward;
    const FastInterval l = bounds::ToFast(lambda);
    const auto g = endi::GradXG(FastState(box), cos(l), sin(l));
    for (int i = 0; i < 5; ++i) r[i] = bounds::ToInterval(g[i]);
    return r;
  }
  Interval EncloseDGDLambda(const IVec& box, const Interval& lambda) const override {
    bounds::UpwardScope upward;
    const FastInterval l = bounds::ToFast(lambda);
    return bounds::ToInterval(endi::DGDLambda(FastState(box), cos(l), sin(l)));
  }

 private:
  static endi::State<double> State(const Vec& x) { return {x[0], x[1], x[2], x[3], x[4]}; }
  static endi::State<FastInterval> FastState(const IVec& b) {
    return {bounds::ToFast(b[0]), bounds::ToFast(b[1]), bounds::ToFast(b[2]), bounds::ToFast(b[3]),
            bounds::ToFast(b[4])};
  }
};

const WrittenEndi& Written() {
  static const WrittenEndi p;
  return p;
}

const fbv::clf::MinTypeProblem& Pick(bool file) {
  return file ? File() : static_cast<const fbv::clf::MinTypeProblem&>(Written());
}

std::vector<Vec> Points();

/// G of examples/endi.yaml compiled directly (inputs p1, p2, p3, e1, e2, lam; lam late), the same
/// text as the file; checked against the loaded file at a point before any timing.
const fbv::clf::Program& FileProgram() {
  static const fbv::clf::Program prog = [] {
    fbv::clf::ExpressionCompiler c;
    const fbv::clf::SourceLocation at{"bench", 1, 1};
    for (const char* v : {"p1", "p2", "p3", "e1", "e2", "lam"}) c.DeclareInput(v, at);
    const std::pair<const char*, const char*> lets[] = {
        {"c", "cos(lam)"},
        {"s", "sin(lam)"},
        {"F", "p1^2 + p2^2 + 2*p3^2 - 2*p3*(p1*c + p2*s)"},
        {"k1", "-2*p1 + 2*p3*c + 4*p2*p3 - 2*p1*p2*c - 2*p2^2*s"},
        {"k2", "-2*p2 + 2*p3*s - 4*p1*p3 + 2*p1^2*c + 2*p1*p2*s"}};
    for (const auto& [name, text] : lets) c.DefineAlias(name, c.Parse(text, at), at);
    fbv::clf::Program p =
        c.Compile({c.Parse("F + ((e1 - k1)^2 + (e2 - k2)^2) / 2", at)}, {false, false, false, false, false, true});
    const std::vector<double> in{0.3, -0.2, 0.5, 0.1, -0.4, 1.1};
    Vec x(5);
    x << 0.3, -0.2, 0.5, 0.1, -0.4;
    if (p.Eval(in)[0] != File().EvalG(x, 1.1)) std::abort();  // the bench program is the file's G
    // The native tier (clf/native_program.h) would switch in after kNativeCompileThreshold
    // evaluations, i.e. inside some benchmark's first batches; compile it now so that no timed
    // run includes the compilation (0.1-0.2 s). "file_interpreted" below times InterpretedCopy().
    // (No-op when the tier is unavailable or FBV_NO_NATIVE=1: "file" is then interpreted too.)
    p.CompileNative();
    return p;
  }();
  return prog;
}

/// The same program, always interpreted (the interpreter's figure beside the native one).
const fbv::clf::Program& FileProgramInterpreted() {
  static const fbv::clf::Program prog = FileProgram().InterpretedCopy();
  return prog;
}

/// Evaluates the loaded file's G past kNativeCompileThreshold (outside any timed loop), so that
/// its own program is compiled before the Gcall and L benchmarks time it.
void WarmUpFile() {
  static const bool done = [] {
    const auto xs = Points();
    for (int k = 0; k < 2 * fbv::clf::kNativeCompileThreshold; ++k) File().EvalG(xs[k % xs.size()], 0.01 * k);
    return true;
  }();
  (void)done;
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

double Lambda(std::size_t k) { return 0.1 * static_cast<double>(k % 63); }

// ---- Gscalar: one evaluation of G over a scalar type ------------------------------------------

/// The scalar types and how a state component / lambda becomes one.
template <typename T>
struct Lift;
template <>
struct Lift<double> {
  static double X(double v, int) { return v; }
  static double Lam(double l) { return l; }
};
template <>
struct Lift<Interval> {
  static Interval X(double v, int) { return Interval(v - 1e-3, v + 1e-3); }
  static Interval Lam(double l) { return Interval(l, l + 0.01); }
};
template <>
struct Lift<FastInterval> {
  static FastInterval X(double v, int) { return bounds::ToFast(Interval(v - 1e-3, v + 1e-3)); }
  static FastInterval Lam(double l) { return bounds::ToFast(Interval(l, l + 0.01)); }
};
template <typename S, int N>
struct Lift<bounds::Dual<S, N>> {
  using D = bounds::Dual<S, N>;
  static D X(double v, int i) { return D::Variable(Lift<S>::X(v, i), i, N); }
  static D Lam(double l) { return D(Lift<S>::Lam(l)); }
};

template <typename T>
constexpr bool kNeedsUpward = std::is_same_v<T, FastInterval> ||
                              std::is_same_v<T, bounds::Dual<FastInterval, 5>>;

/// Source of G in BM_GScalar: the file's program (native for double once compiled), the same
/// program always interpreted, or the hand-written templates of clf/endi.h.
enum Source { kWritten, kFileProgram, kFileInterpreted };

template <typename T, Source kSource>
void BM_GScalar(benchmark::State& state) {
  using std::cos, std::sin;
  const auto xs = Points();
  std::vector<std::array<T, 6>> ins;  // prepared outside the timed loop (same for both sides)
  for (std::size_t k = 0; k < 63 * 64; ++k) {
    std::array<T, 6> in;
    for (int i = 0; i < 5; ++i) in[i] = Lift<T>::X(xs[k % xs.size()][i], i);
    in[5] = Lift<T>::Lam(Lambda(k));
    ins.push_back(in);
  }
  const fbv::clf::Program& prog = kSource == kFileInterpreted ? FileProgramInterpreted() : FileProgram();
  std::vector<T> work;
  std::optional<bounds::UpwardScope> upward;
  if constexpr (kNeedsUpward<T>) upward.emplace();
  std::size_t k = 0;
  for (auto _ : state) {
    const std::array<T, 6>& in = ins[k++ % ins.size()];
    T out;
    if constexpr (kSource != kWritten) {
      prog.Eval(in.data(), &out, work);
    } else {
      out = endi::G(endi::State<T>{in[0], in[1], in[2], in[3], in[4]}, cos(in[5]), sin(in[5]));
    }
    benchmark::DoNotOptimize(out);
  }
}
using DualD5 = bounds::Dual<double, 5>;
using DualF5 = bounds::Dual<FastInterval, 5>;
BENCHMARK(BM_GScalar<double, kFileProgram>)->Name("Gscalar/double/file");
BENCHMARK(BM_GScalar<double, kFileInterpreted>)->Name("Gscalar/double/file_interpreted");
BENCHMARK(BM_GScalar<double, kWritten>)->Name("Gscalar/double/written");
BENCHMARK(BM_GScalar<FastInterval, kFileProgram>)->Name("Gscalar/FastInterval/file");
BENCHMARK(BM_GScalar<FastInterval, kWritten>)->Name("Gscalar/FastInterval/written");
BENCHMARK(BM_GScalar<Interval, kFileProgram>)->Name("Gscalar/Interval/file");
BENCHMARK(BM_GScalar<Interval, kWritten>)->Name("Gscalar/Interval/written");
BENCHMARK(BM_GScalar<DualD5, kFileProgram>)->Name("Gscalar/Dual<double,5>/file");
BENCHMARK(BM_GScalar<DualD5, kWritten>)->Name("Gscalar/Dual<double,5>/written");
BENCHMARK(BM_GScalar<DualF5, kFileProgram>)->Name("Gscalar/Dual<FastInterval,5>/file");
BENCHMARK(BM_GScalar<DualF5, kWritten>)->Name("Gscalar/Dual<FastInterval,5>/written");

// ---- Gcall: the MinTypeProblem members ---------------------------------------------------------

enum Member { kEvalG, kEvalGradXG, kEvalDGDLambda, kEncloseG, kEncloseGradXG, kEncloseDGDLambda };

template <Member kM, bool kFile>
void BM_GCall(benchmark::State& state) {
  const auto xs = Points();
  std::vector<IVec> boxes;
  for (const Vec& x : xs) boxes.push_back(Box(x, 1e-3));
  const fbv::clf::MinTypeProblem& p = Pick(kFile);
  if (kFile) WarmUpFile();
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k % xs.size();
    const double l = Lambda(k++);
    if constexpr (kM == kEvalG) benchmark::DoNotOptimize(p.EvalG(xs[i], l));
    if constexpr (kM == kEvalGradXG) benchmark::DoNotOptimize(p.EvalGradXG(xs[i], l));
    if constexpr (kM == kEvalDGDLambda) benchmark::DoNotOptimize(p.EvalDGDLambda(xs[i], l));
    if constexpr (kM == kEncloseG) benchmark::DoNotOptimize(p.EncloseG(boxes[i], Interval(l, l + 0.01)));
    if constexpr (kM == kEncloseGradXG) benchmark::DoNotOptimize(p.EncloseGradXG(boxes[i], Interval(l, l + 0.01)));
    if constexpr (kM == kEncloseDGDLambda)
      benchmark::DoNotOptimize(p.EncloseDGDLambda(boxes[i], Interval(l, l + 0.01)));
  }
}
BENCHMARK(BM_GCall<kEvalG, true>)->Name("Gcall/EvalG/file");
BENCHMARK(BM_GCall<kEvalG, false>)->Name("Gcall/EvalG/written");
BENCHMARK(BM_GCall<kEvalGradXG, true>)->Name("Gcall/EvalGradXG/file");
BENCHMARK(BM_GCall<kEvalGradXG, false>)->Name("Gcall/EvalGradXG/written");
BENCHMARK(BM_GCall<kEvalDGDLambda, true>)->Name("Gcall/EvalDGDLambda/file");
BENCHMARK(BM_GCall<kEvalDGDLambda, false>)->Name("Gcall/EvalDGDLambda/written");
BENCHMARK(BM_GCall<kEncloseG, true>)->Name("Gcall/EncloseG/file");
BENCHMARK(BM_GCall<kEncloseG, false>)->Name("Gcall/EncloseG/written");
BENCHMARK(BM_GCall<kEncloseGradXG, true>)->Name("Gcall/EncloseGradXG/file");
BENCHMARK(BM_GCall<kEncloseGradXG, false>)->Name("Gcall/EncloseGradXG/written");
BENCHMARK(BM_GCall<kEncloseDGDLambda, true>)->Name("Gcall/EncloseDGDLambda/file");
BENCHMARK(BM_GCall<kEncloseDGDLambda, false>)->Name("Gcall/EncloseDGDLambda/written");

// ---- the generic algorithms end to end ---------------------------------------------------------

template <int kWhich>  // 0 file, 1 written (same generic algorithm), 2 EndiProblem's exact method
void BM_L_Double(benchmark::State& state) {
  if (kWhich == 0) WarmUpFile();
  const auto xs = Points();
  std::size_t k = 0;
  for (auto _ : state) {
    const Vec& x = xs[k++ % xs.size()];
    if constexpr (kWhich == 0) benchmark::DoNotOptimize(File().L(x));
    if constexpr (kWhich == 1) benchmark::DoNotOptimize(Written().L(x));
    if constexpr (kWhich == 2) benchmark::DoNotOptimize(Builtin().L(x));
  }
}
BENCHMARK(BM_L_Double<0>)->Name("L_double/file");
BENCHMARK(BM_L_Double<1>)->Name("L_double/written");
BENCHMARK(BM_L_Double<2>)->Name("L_double/builtin_exact");

template <int kWhich>
void BM_EncloseL(benchmark::State& state) {
  const auto xs = Points();
  std::size_t k = 0;
  for (auto _ : state) {
    const IVec box = Box(xs[k++ % xs.size()], 1e-3);
    if constexpr (kWhich == 0) benchmark::DoNotOptimize(File().EncloseL(box));
    if constexpr (kWhich == 1) benchmark::DoNotOptimize(Written().EncloseL(box));
    if constexpr (kWhich == 2) benchmark::DoNotOptimize(Builtin().EncloseL(box));
  }
}
BENCHMARK(BM_EncloseL<0>)->Name("EncloseL/file");
BENCHMARK(BM_EncloseL<1>)->Name("EncloseL/written");
BENCHMARK(BM_EncloseL<2>)->Name("EncloseL/builtin_exact");

}  // namespace
