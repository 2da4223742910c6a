#pragma once
/// @file
/// The bodies of the fuzzers, shared by the libFuzzer harnesses (fuzz/expression_fuzzer.cc,
/// fuzz/problem_file_fuzzer.cc) and the in-process smoke test of the CI suite
/// (tests/clf/expression_fuzz_smoke_test.cc).

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bounds/errors.h"
#include "bounds/interval.h"
#include "bounds/problem.h"
#include "clf/expression.h"
#include "clf/min_type_problem.h"
#include "clf/native_program.h"
#include "clf/problem_file.h"

namespace fbv::fuzz {

/// Parses `text` as one expression over x1, x2, u, lam with parameter a. A bad expression must
/// raise bounds::InputError with a location (anything else escapes and is a finding). A good one
/// is compiled and evaluated over double, Interval and FastInterval at a point and over a box;
/// the enclosures at the point and over the box must intersect, and Interval and FastInterval
/// must agree. Returns true if the text was accepted.
inline bool FuzzOneExpression(std::string_view text) {
  clf::ExpressionCompiler c;
  const clf::SourceLocation where{"fuzz", 1, 1};
  for (const char* name : {"x1", "x2", "u", "lam"}) c.DeclareInput(name, where);
  clf::Constant a;
  clf::ParseDecimal("0.5", &a);
  c.DefineConstant("a", a, where);
  clf::ExpressionCompiler::NodeId node = 0;
  try {
    node = c.Parse(text, where);
  } catch (const bounds::InputError& e) {
    if (e.line() < 1 || e.col() < 1 || e.col() > static_cast<int>(text.size()) + 1) {
      std::fprintf(stderr, "bad error location %d:%d for: %s\n", e.line(), e.col(), e.what());
      std::abort();
    }
    return false;
  }
  const clf::Program p = c.Compile({node});
  const std::vector<double> x{0.3, -1.25, 0.75, 2.0};
  const std::vector<double> vd = p.Eval(x);
  std::vector<bounds::Interval> xi, box;
  for (double v : x) {
    xi.emplace_back(v);
    box.emplace_back(v - 0.125, v + 0.25);
  }
  const bounds::Interval at_point = p.Eval(xi)[0];
  const bounds::Interval over_box = p.Eval(box)[0];
  if (bounds::IsFinite(at_point) && bounds::IsFinite(over_box) &&
      (at_point.upper() < over_box.lower() || over_box.upper() < at_point.lower())) {
    std::fprintf(stderr, "point enclosure [%a, %a] misses box enclosure [%a, %a]\n",
                 at_point.lower(), at_point.upper(), over_box.lower(), over_box.upper());
    std::abort();
  }
  bounds::Interval fast_result;
  {
    bounds::UpwardScope upward;
    std::vector<bounds::FastInterval> xf;
    for (const bounds::Interval& v : box) xf.push_back(bounds::ToFast(v));
    fast_result = bounds::ToInterval(p.Eval(xf)[0]);
  }
  if (bounds::IsFinite(fast_result) != bounds::IsFinite(over_box) ||
      (bounds::IsFinite(over_box) && (fast_result.lower() != over_box.lower() ||
                                      fast_result.upper() != over_box.upper()))) {
    std::fprintf(stderr, "FastInterval [%a, %a] differs from Interval [%a, %a]\n",
                 fast_result.lower(), fast_result.upper(), over_box.lower(), over_box.upper());
    std::abort();
  }
  (void)vd;
  return true;
}


/// Differential check of the native tier (clf/native_program.h) against the interpreter for
/// accepted expression texts, batched so that one libgccjit compilation (tens of ms to seconds)
/// serves many inputs: Add queues a text, and once the queue holds kMaxInstructions
/// instructions (or at Flush) all queued texts are compiled as one program over x1, x2, u, lam
/// (lam late) with one output per text, compiled to native code, and evaluated by both tiers at
/// kPoints points (ordinary values, then signed zeros, infinities, NaNs, huge, tiny and negative
/// values): Eval, EvalLate for a new lam, and the mixes native Eval + interpreted EvalLate and
/// interpreted Eval + native EvalLate must give the interpreter's bits (any NaN matching any NaN:
/// the payload of a NaN from two NaN operands follows operand order, which compilers choose).
/// A difference prints the text and aborts. With `time_share` < 1, Add queues a text only while
/// the time spent compiling and checking is below that share of the time since the first Add,
/// which keeps the fuzzer's throughput; replay a single input with time_share 1 and a flush.
class NativeDifferential {
 public:
  static constexpr int kMaxInstructions = 400;
  static constexpr int kPoints = 48;

  explicit NativeDifferential(double time_share) : time_share_(time_share) {
    // Queued texts live in storage reserved once: libFuzzer runs a (slow) leak scan after every
    // input that allocates more than it frees.
    buffer_.reserve(kBufferBytes);
    spans_.reserve(kMaxInstructions);
  }

  /// Queues `text` (an expression FuzzOneExpression accepted) if the time budget allows.
  void Add(std::string_view text) {
    const auto now = std::chrono::steady_clock::now();
    if (!started_) {
      started_ = true;
      start_ = now;
    }
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (time_share_ < 1.0 && spent_ > time_share_ * elapsed) return;
    clf::ExpressionCompiler c = Compiler();
    try {
      c.Parse(text, {});
    } catch (const bounds::InputError&) {
      return;
    }
    if (buffer_.size() + text.size() > kBufferBytes || spans_.size() == spans_.capacity()) Flush();
    spans_.emplace_back(buffer_.size(), text.size());
    buffer_.append(text);
    instructions_ += c.num_nodes();
    if (instructions_ >= kMaxInstructions) Flush();
  }

  /// Checks the queued texts now.
  void Flush() {
    if (spans_.empty()) return;
    const auto t0 = std::chrono::steady_clock::now();
    clf::ExpressionCompiler c = Compiler();
    std::vector<clf::ExpressionCompiler::NodeId> nodes;
    for (std::size_t j = 0; j < spans_.size(); ++j) nodes.push_back(c.Parse(Text(j), {}));
    const clf::Program native = c.Compile(nodes, {false, false, false, true});
    if (native.CompileNative()) {
      Check(native);
      ++batches_;
      checked_ += spans_.size();
    } else if (clf::NativeTierBuilt() && !clf::NativeDisabledByEnvironment(std::getenv("FBV_NO_NATIVE"))) {
      std::fprintf(stderr, "native differential: compilation failed: %s\n", native.native_status().c_str());
      std::abort();
    }
    spans_.clear();
    buffer_.clear();
    instructions_ = 0;
    spent_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  /// Texts checked and native programs compiled so far.
  std::size_t checked() const { return checked_; }
  int batches() const { return batches_; }

 private:
  static constexpr std::size_t kBufferBytes = 1 << 16;

  std::string_view Text(std::size_t j) const {
    return std::string_view(buffer_).substr(spans_[j].first, spans_[j].second);
  }

  static clf::ExpressionCompiler Compiler() {
    clf::ExpressionCompiler c;
    const clf::SourceLocation where{"fuzz", 1, 1};
    for (const char* name : {"x1", "x2", "u", "lam"}) c.DeclareInput(name, where);
    clf::Constant a;
    clf::ParseDecimal("0.5", &a);
    c.DefineConstant("a", a, where);
    return c;
  }

  static double PointValue(int k, int i) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    static const double kEdges[] = {0.0, -0.0, kInf, -kInf, std::numeric_limits<double>::quiet_NaN(), 1e308,
                                    -1e308, 5e-324, -1e-300, -1.0, -2.5, 710.0, 0.5, 2.0, 1e16, -0.75};
    static const double kPlain[] = {0.3, -1.25, 0.75, 2.0, -0.1, 1.5, -3.0, 0.01};
    if (k < 8) return kPlain[(k + 3 * i) % 8] * (1.0 + 0.125 * k);
    return kEdges[(k * 7 + i * 5 + (k * i) % 3) % 16];
  }

  void Check(const clf::Program& native) const {
    const clf::Program interpreted = native.InterpretedCopy();
    const std::size_t m = static_cast<std::size_t>(native.num_outputs());
    std::vector<double> want(m), got(m), want_late(m);
    for (int k = 0; k < kPoints; ++k) {
      std::vector<double> in(4);
      for (int i = 0; i < 4; ++i) in[static_cast<std::size_t>(i)] = PointValue(k, i);
      std::vector<double> in2 = in;
      in2[3] = PointValue(k + 5, 3);
      std::vector<double> wi, wn;
      interpreted.Eval(in.data(), want.data(), wi);
      native.Eval(in.data(), got.data(), wn);
      Compare(want, got, "Eval", k);
      std::vector<double> wi2 = wi, wn2 = wn;
      interpreted.EvalLate(in2.data(), want_late.data(), wi);
      native.EvalLate(in2.data(), got.data(), wn);
      Compare(want_late, got, "EvalLate", k);
      interpreted.EvalLate(in2.data(), got.data(), wn2);  // after the native Eval
      Compare(want_late, got, "interpreted EvalLate after native Eval", k);
      native.EvalLate(in2.data(), got.data(), wi2);  // after the interpreted Eval
      Compare(want_late, got, "native EvalLate after interpreted Eval", k);
    }
  }

  void Compare(const std::vector<double>& want, const std::vector<double>& got, const char* what, int point) const {
    for (std::size_t j = 0; j < want.size(); ++j) {
      if (std::bit_cast<std::uint64_t>(want[j]) == std::bit_cast<std::uint64_t>(got[j]) ||
          (std::isnan(want[j]) && std::isnan(got[j])))
        continue;
      const std::string text(Text(j));
      std::fprintf(stderr, "native differential: %s at point %d: interpreter %a, native %a for: %s\n", what, point,
                   want[j], got[j], text.c_str());
      std::abort();
    }
  }

  double time_share_;
  bool started_ = false;
  std::chrono::steady_clock::time_point start_;
  double spent_ = 0.0;
  std::string buffer_;                                       // the queued texts, concatenated
  std::vector<std::pair<std::size_t, std::size_t>> spans_;  // (offset, length) of each in buffer_
  int instructions_ = 0;
  std::size_t checked_ = 0;
  int batches_ = 0;
};

namespace fuzz_detail {

[[noreturn]] inline void Finding(const char* what, double v, const bounds::Interval& box) {
  std::fprintf(stderr, "problem-file fuzzer: %s: double %a (%.17g) outside [%a, %a]\n", what, v, v,
               box.lower(), box.upper());
  std::abort();
}

/// True when the double v (an approximation computed in round-to-nearest) is consistent with the
/// rigorous enclosure e: both usable and v in e up to a relative slack for the rounding of the
/// double evaluation itself (glibc transcendentals, repeated squaring), or either unusable.
inline bool Consistent(double v, const bounds::Interval& e) {
  if (!std::isfinite(v) || !bounds::IsFinite(e)) return true;
  const double slack = 1e-9 * (1.0 + std::max({std::abs(v), std::abs(e.lower()), std::abs(e.upper())}));
  return e.lower() - slack <= v && v <= e.upper() + slack;
}

/// The harness refuses (returns without loading) a piecewise-affine mesh path that is not a plain
/// file name: a fuzzed absolute path could name /dev/zero or a FIFO and hang the run. Plain names
/// are looked up beside "fuzz.yaml", i.e. in the working directory (fuzz/run_fuzz.sh copies the
/// example meshes there).
inline bool MeshPathIsSafe(std::string_view text) {
  const std::size_t k = text.find("piecewise_affine");
  if (k == std::string_view::npos) return true;
  const std::string_view rest = text.substr(k);
  const std::size_t end = rest.find_first_of("\n}");
  const std::string_view line = rest.substr(0, end);
  return line.find('/') == std::string_view::npos && line.find('\\') == std::string_view::npos &&
         text.find("piecewise_affine", k + 1) == std::string_view::npos;
}

}  // namespace fuzz_detail

/// Loads `text` as a problem file named "fuzz.yaml". A bad file must raise bounds::InputError
/// (anything else escapes and is a finding). For an accepted file, at a state x inside the ball of
/// radius S and a small box around it (u: the centre of U):
///  - F(x, u) in double lies in the enclosure F(box, u);
///  - L(x) in double lies in EncloseL(box) (expression and piecewise-affine CLFs);
///  - for min-type CLFs, at every reported minimiser lambda* of L(x): G(x; lambda*) lies in
///    EncloseG(box, lambda*), grad_x G in EncloseGradXG, and the lower end of EncloseL(box) is
///    at most the upper end of EncloseG(box, lambda*) (L(x) <= G(x; lambda*));
/// a violation beyond rounding slack aborts. Returns true if the file was accepted.
inline bool FuzzOneProblemFile(std::string_view text) {
  using bounds::Interval;
  if (!fuzz_detail::MeshPathIsSafe(text)) return false;
  std::unique_ptr<bounds::Problem> p;
  try {
    p = clf::LoadProblemText(std::string(text), "fuzz.yaml");
  } catch (const bounds::InputError&) {
    return false;
  }
  const int n = p->n(), m = p->m();
  const double S = p->defaults().S;
  bounds::Vec x(n), u(m);
  bounds::IVec box(n), xpt(n), ubox(m);
  for (int i = 0; i < n; ++i) {
    x[i] = S * (0.375 - 0.25 * (i % 4)) / std::sqrt(static_cast<double>(n));
    const double h = 1e-3 * S;
    box[i] = Interval(x[i] - h, x[i] + h);
    xpt[i] = Interval(x[i]);
  }
  for (int j = 0; j < m; ++j) {
    const Interval& U = p->input_box()[j];
    u[j] = 0.5 * U.lower() + 0.5 * U.upper();
    ubox[j] = Interval(u[j]);
  }
  const bounds::Vec f = p->F(x, u);
  const bounds::IVec fb = p->F(box, ubox), fp = p->F(xpt, ubox);
  for (int i = 0; i < n; ++i) {
    if (!fuzz_detail::Consistent(f[i], fb[i])) fuzz_detail::Finding("F(x, u) vs F(box, u)", f[i], fb[i]);
    if (!fuzz_detail::Consistent(f[i], fp[i])) fuzz_detail::Finding("F(x, u) vs F([x], u)", f[i], fp[i]);
  }
  const Interval Lbox = p->EncloseL(box);
  if (const auto* mt = dynamic_cast<const clf::MinTypeProblem*>(p.get())) {
    const bounds::ClfPoint cp = mt->EvalL(x);
    for (double lam : cp.lambda_minimizers) {
      const double g = mt->EvalG(x, lam);
      const Interval gb = mt->EncloseG(box, Interval(lam));
      if (!fuzz_detail::Consistent(g, gb)) fuzz_detail::Finding("G(x; lambda*) vs EncloseG(box, lambda*)", g, gb);
      if (bounds::IsFinite(gb) && bounds::IsFinite(Lbox) && Lbox.lower() > gb.upper())
        fuzz_detail::Finding("EncloseL(box) above G(box; lambda*): lower end", Lbox.lower(), gb);
      const bounds::Vec dg = mt->EvalGradXG(x, lam);
      const bounds::IVec dgb = mt->EncloseGradXG(box, Interval(lam));
      for (int i = 0; i < n && i < dg.size() && i < dgb.size(); ++i)
        if (!fuzz_detail::Consistent(dg[i], dgb[i])) fuzz_detail::Finding("grad_x G vs EncloseGradXG", dg[i], dgb[i]);
    }
  } else {
    const double L = p->L(x);
    if (!fuzz_detail::Consistent(L, Lbox)) fuzz_detail::Finding("L(x) vs EncloseL(box)", L, Lbox);
  }
  return true;
}

}  // namespace fbv::fuzz
