#pragma once
/// @file
/// The native tier of the expression language (issue 6): machine code for the double evaluation
/// of a clf::Program, generated with libgccjit (GCC as a library, loaded with dlopen at the first
/// compilation) and used by Program::Eval<double> and Program::EvalLate<double> once a program
/// has been evaluated kNativeCompileThreshold times over double.
///
/// The native code computes exactly what the interpreter computes, bit for bit, for every input
/// (NaN, infinities and signed zeros included): every instruction is the same IEEE operation in
/// the same order (no contraction into FMA, no fast-math, no folding that depends on the rounding
/// mode), x^n is the interpreter's repeated squaring unrolled for the fixed n, min and max are
/// the comparisons of expression_detail::MinDouble/MaxDouble, and sin, cos, tan, exp, log, atan,
/// tanh and sincos are called through the addresses of the very functions the interpreter calls.
/// Switching tiers is therefore invisible. The one exception is the sign and payload of a NaN
/// computed from two NaN operands: x86 returns the first operand's, and compilers (GCC for the
/// interpreter, and the interpreter's own chain superinstructions) commute + and * freely. No
/// operation of the language lets a NaN's sign or payload affect a non-NaN result.
///
/// `work` stays interchangeable between the tiers: the native Eval stores into `work` every slot
/// that an (interpreted or native) EvalLate reads (NativeEvalLateReads), and the native EvalLate
/// reads those slots from `work`, so either tier may follow the other.
///
/// Failure to compile (libgccjit missing at run time, no gcc driver, assembler or linker, a
/// libgccjit error) is not an error: the program stays interpreted for good and the reason is
/// kept (Program::native_status()). FBV_NO_NATIVE=1 in the environment disables the tier.
/// The compiling thread blocks all signals while libgccjit runs (a signal interrupting its wait
/// for `as`/`ld` made it fail and hang); they are delivered when the compilation is over.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace fbv::clf {

class Program;

/// Number of double evaluations (Eval and EvalLate together) of one program after which it is
/// compiled to native code: the break-even point. A compilation takes about 0.1 s plus 1 ms per
/// instruction (libgccjit at -O2 runs the gcc driver, `as` and `ld`; 0.12-0.17 s for the ENDI G), and
/// native code saves about 1 ns per instruction and evaluation, so compiling after some 10^6
/// evaluations never costs more than twice the best choice made in hindsight (the rent-or-buy
/// rule). Loading a problem file (its positive-definiteness sampling evaluates a min-type G
/// some 10^5 times) and the test suite stay below it; long double-heavy runs (sampling, EvalL,
/// simulation) cross it once per program.
inline constexpr int kNativeCompileThreshold = 1000000;

/// Compiled code of Program::Eval<double>: out[k] = output k at `in`; stores the slots of
/// NativeEvalLateReads into `work`. @pre work has room for Program::num_slots() entries.
using NativeEvalFunction = void (*)(const double* in, double* out, double* work);

/// True if the value of the environment variable FBV_NO_NATIVE (nullptr when unset) disables the
/// native tier: any non-empty value other than "0".
bool NativeDisabledByEnvironment(const char* value);

/// Number of programs compiled to native code so far in this process (for tests and diagnostics).
int NativeCompilations();

/// True if this build can generate native code (libgccjit's header was found at configure time;
/// the library itself is loaded at the first compilation and may still be missing then).
bool NativeTierBuilt();

/// The slots that Program::EvalLate reads from `work` (indexed by slot): the operands of the late
/// instructions and the outputs that are inputs other than late ones, constants or early
/// instruction results. The native Eval stores exactly these.
std::vector<bool> NativeEvalLateReads(const Program& p);

/// The native state of one program, shared by its copies: the evaluation counter, the compiled
/// functions and the outcome of the compilation. Thread-safe; after the compilation the hot path
/// only loads `eval_` or `eval_late_` (acquire) and writes nothing.
class NativeTier {
 public:
  NativeTier() = default;
  NativeTier(const NativeTier&) = delete;
  NativeTier& operator=(const NativeTier&) = delete;
  ~NativeTier();

  /// The compiled Eval, or nullptr while (or if for good) the program is interpreted.
  NativeEvalFunction eval() const { return eval_.load(std::memory_order_acquire); }
  /// The compiled EvalLate (same signature; reads the early slots from `work`), or nullptr.
  NativeEvalFunction eval_late() const { return eval_late_.load(std::memory_order_acquire); }

  /// Counts one interpreted double evaluation of `p`; the kNativeCompileThreshold-th compiles it
  /// (in the calling thread; other threads go on interpreting meanwhile). No write once the
  /// threshold is reached.
  void CountInterpretedEval(const Program& p) {
    if (count_.load(std::memory_order_relaxed) >= kNativeCompileThreshold) return;
    if (count_.fetch_add(1, std::memory_order_relaxed) + 1 == kNativeCompileThreshold) Compile(p);
  }

  /// Compiles `p` now, once (later calls wait for the first and return its outcome). Returns true
  /// if native code is in use.
  bool Compile(const Program& p);

  /// "native" once compiled, "interpreted: <reason>" after a failed or disabled compilation,
  /// "interpreted: not compiled yet" before.
  std::string status() const;
  /// Wall time of the compilation in seconds (0 before it).
  double compile_seconds() const { return compile_seconds_.load(std::memory_order_acquire); }

 private:
  std::atomic<NativeEvalFunction> eval_{nullptr};
  std::atomic<NativeEvalFunction> eval_late_{nullptr};
  std::atomic<int> count_{0};
  std::atomic<double> compile_seconds_{0.0};
  std::once_flag once_;
  mutable std::mutex status_mutex_;
  std::string failure_;  // guarded by status_mutex_; set by a failed Compile
  bool attempted_ = false;  // guarded by status_mutex_
  /// The libgccjit result that owns the code (released with the tier); type-erased so that this
  /// header does not need libgccjit.h.
  std::shared_ptr<void> code_;
};

}  // namespace fbv::clf
