#pragma once
/// @file
/// The expression language of problem files (issue 6) and its compiled form.
///
/// Grammar (whitespace between tokens is free):
///
///     expr     := term (('+' | '-') term)*
///     term     := unary (('*' | '/') unary)*
///     unary    := ('-' | '+') unary | power
///     power    := primary ('^' exponent)?            -x^2 is -(x^2); x^2^3 is an error
///     exponent := ['-' | '+'] INTEGER | '(' ['-' | '+'] INTEGER ')'      |n| <= kMaxExponent
///     primary  := NUMBER | NAME | NAME '(' expr (',' expr)* ')' | '(' expr ')'
///
/// Functions: sin cos tan exp log sqrt abs atan tanh (one argument), min max (two or more).
/// Names: the inputs of the compiler (state, input, lambda), constants (parameters, `pi`) and
/// aliases (`let` names). A decimal literal such as 0.1 is kept as the pair (nearest double,
/// enclosure of the real number 1/10): double evaluation uses the former, interval evaluation the
/// latter. Literals that overflow to infinity are rejected.
///
/// Expressions are parsed into one shared DAG (identical subexpressions are one node, constant
/// subexpressions are folded) and compiled into a Program: a flat list of instructions over
/// numbered slots, interpreted by the template Program::Eval for every scalar type (double,
/// Interval, FastInterval, and the forward-mode dual numbers of bounds/dual.h). For double the
/// evaluation is tiered: after kNativeCompileThreshold double evaluations a program compiles
/// itself once to native code with libgccjit (clf/native_program.h), which gives the
/// interpreter's results bit for bit (NaN payloads aside) and keeps `work` interchangeable;
/// FBV_NO_NATIVE=1 keeps everything interpreted, and without libgccjit nothing changes.

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <optional>
#include <vector>

#include "bounds/dual.h"
#include "bounds/problem.h"
#include "bounds/interval.h"
#include "clf/native_program.h"

namespace fbv::clf {

/// Where an expression text starts, for error messages (line and column are 1-based; 0 means
/// unknown). The column of a character at offset k of the text is `col + k`.
struct SourceLocation {
  std::string file;
  int line = 0;
  int col = 0;
};

/// A real constant: the double nearest to it (for double evaluation) and a rigorous enclosure
/// (for interval evaluation). Both are finite.
struct Constant {
  double nearest = 0.0;
  bounds::Interval enclosure{0.0};
};

/// Parses a decimal literal (digits, optional fraction, optional exponent; no sign) exactly:
/// `enclosure` is the smallest double interval containing the real number written, `nearest` the
/// double nearest to it. Returns false if the text is not such a literal or is not finite.
bool ParseDecimal(std::string_view text, Constant* out);

/// Largest |n| accepted in x^n.
inline constexpr int kMaxExponent = 1024;

/// Operations of a compiled program.
enum class OpCode : std::uint8_t {
  kAdd, kSub, kMul, kDiv, kNeg, kPow, kSin, kCos, kTan, kExp, kLog, kSqrt, kAbs, kAtan, kTanh,
  kMin, kMax,
};

/// Name of an op as written in expressions ("+", "sin", ...).
const char* OpName(OpCode op);

/// The function names of the expression language, in the order of docs/problem_files.md.
std::vector<std::string> FunctionNames();

/// True for the ops with two operands (Instruction::b is unused for the others).
constexpr bool IsBinaryOp(OpCode op) {
  return op == OpCode::kAdd || op == OpCode::kSub || op == OpCode::kMul || op == OpCode::kDiv ||
         op == OpCode::kMin || op == OpCode::kMax;
}

/// Dispatch codes of the interpreter, chosen by ExpressionCompiler::Compile (the semantics of
/// every instruction stay those of its OpCode; the structural analyses read only `op`):
///  - the value of the OpCode: the instruction alone;
///  - kExecSinCos: a kSin whose next instruction is the kCos of the same argument: both values
///    come from one paired evaluation (expression_detail::SinCos, identical to separate sin, cos);
///  - kExecPair + 16 * f + 4 * i + j: this instruction and the next one in one dispatch (a
///    superinstruction, double with GCC/Clang only), i and j the expression_detail::Fusable numbers (+ - * ^2)
///    of their ops, f = 1 (2) when the next one's first (second) operand is this one's result;
///  - kExecChain3 + 25 * i + 5 * j + k: this instruction (op i) and the next two, each of which
///    reads the result of the one before it (links j, k of expression_detail::Link: t + o, t - o,
///    t * o, t^2, o - t, where t is that result, kept in a register, and o is slot `other`);
///    double only. + and * take t as their first operand, which is exact (IEEE + and * commute).
///    Fewer dispatches and the register forwarding are what bring an interpreted double G within
///    a small factor of compiled code (bench/expression_bench.cc).
/// The later instructions of a pair or triple are never dispatched on their own; all of them are
/// on the same side of Program::num_early().
///  - kExecDivPow2: a kDiv by a constant 2^k whose reciprocal 2^-k is a normal double (double
///    only): x * 2^-k, which is x / 2^k bit for bit in every rounding mode (both round the same
///    real number) without the long latency of a division; `other` holds the biased exponent of
///    2^-k (Compile sets it).
inline constexpr std::uint8_t kExecDivPow2 = 17;
inline constexpr std::uint8_t kExecSinCos = 32;
inline constexpr std::uint8_t kExecPair = 33;
inline constexpr std::uint8_t kExecChain3 = kExecPair + 48;

/// One instruction: slot[dst] = op(slot[a], slot[b]) (b unused for unary ops; `power` for kPow).
/// The destination slot of instruction i is first_instruction_slot + i.
struct Instruction {
  OpCode op;
  /// Dispatch code (see kExecSinCos); Compile sets it, static_cast<std::uint8_t>(op) when alone.
  std::uint8_t exec = 0;
  std::int32_t a = 0;
  std::int32_t b = 0;
  std::int32_t power = 0;
  /// For the second and third instruction of a kExecChain3: the operand that is not the result
  /// of the instruction before (set by Compile; unused otherwise).
  std::int32_t other = 0;
};

namespace expression_detail {

/// The value of a constant as a T: nearest for double, the enclosure for intervals, the constant
/// with zero derivative for dual numbers (any T constructible from its value type).
template <typename T>
T FromConstant(const Constant& c) {
  if constexpr (std::is_same_v<T, double>) {
    return c.nearest;
  } else if constexpr (std::is_same_v<T, bounds::Interval>) {
    return c.enclosure;
  } else if constexpr (std::is_same_v<T, bounds::FastInterval>) {
    return bounds::ToFast(c.enclosure);
  } else {
    return T(FromConstant<typename T::Scalar>(c));
  }
}

/// x^n for an integer n; the tight interval power (lower end 0 for even n) for intervals.
template <typename T>
T Pow(const T& x, int n) {
  if constexpr (std::is_same_v<T, double>) {
    // Repeated squaring (std::pow(double, int) goes through the much slower pow(double, double)).
    if (n == 2) return x * x;
    unsigned e = n < 0 ? 0u - static_cast<unsigned>(n) : static_cast<unsigned>(n);
    double r = 1.0, b = x;
    for (; e != 0; e >>= 1, b *= b)
      if (e & 1u) r *= b;
    return n < 0 ? 1.0 / r : r;
  } else if constexpr (std::is_same_v<T, bounds::Interval> ||
                       std::is_same_v<T, bounds::FastInterval>) {
    if (n == 2) return boost::numeric::square(x);
    return bounds::detail::pow(x, n);  // x^0 = [1, 1], empty when n < 0 and 0 may be in x (bounds/interval.h)
  } else {
    using std::pow;
    if (n == 2) return Square(x);  // the dual numbers of bounds/dual.h (tight value enclosure)
    return pow(x, n);
  }
}

template <typename T>
struct IsDual : std::false_type {};
template <typename S, int N>
struct IsDual<bounds::Dual<S, N>> : std::true_type {};

/// s = sin(x), c = cos(x), bit for bit as the separate calls (ADL sin and cos) give them, with the
/// shared work done once: one glibc sincos for double (the same algorithm as sin and cos), one
/// evaluation of the value's sin and cos for dual numbers (whose sin and cos both need both).
/// Interval types call sin and cos (Boost's enclosures, unchanged).
template <typename T>
void SinCos(const T& x, T& s, T& c) {
  if constexpr (std::is_same_v<T, double>) {
    ::sincos(x, &s, &c);
  } else if constexpr (IsDual<T>::value) {
    using S = typename T::Scalar;
    S sv, cv;
    SinCos<S>(x.v, sv, cv);
    // bounds::sin(Dual) = Scaled(sin v, cos v, x), bounds::cos(Dual) = Scaled(cos v, -sin v, x).
    s = bounds::dual_detail::Scaled(sv, cv, x);
    c = bounds::dual_detail::Scaled(cv, S(-sv), x);
  } else {
    using std::sin, std::cos;
    s = sin(x);
    c = cos(x);
  }
}

/// out = x + y, x - y, x * y, x^2 and -x for fixed-size dual numbers, written straight into the
/// destination slot (no temporary): the same formulas, in the same order, as bounds/dual.h
/// (Combine: d = fa(x.d) + fb(y.d); Scaled: d = a * x.d), so the results are bit for bit those of
/// the operators. @pre out is neither x nor y.
template <int kOp, typename S, int N>
inline void DualInto(const bounds::Dual<S, N>& x, const bounds::Dual<S, N>& y, bounds::Dual<S, N>& out) {
  if constexpr (kOp == 0) {
    out.v = x.v + y.v;
    for (int i = 0; i < N; ++i) out.d[i] = x.d[i] + y.d[i];
  } else if constexpr (kOp == 1) {
    out.v = x.v - y.v;
    for (int i = 0; i < N; ++i) out.d[i] = x.d[i] + (-y.d[i]);
  } else if constexpr (kOp == 2) {
    const S xv = x.v, yv = y.v;
    out.v = xv * yv;
    for (int i = 0; i < N; ++i) out.d[i] = yv * x.d[i] + xv * y.d[i];
  } else if constexpr (kOp == 3) {
    using bounds::dual_detail::Sq;
    const S a = S(S(2.0) * x.v);
    out.v = Sq(x.v);
    for (int i = 0; i < N; ++i) out.d[i] = a * x.d[i];
  } else {
    out.v = -x.v;
    const S m = S(-1.0);
    for (int i = 0; i < N; ++i) out.d[i] = m * x.d[i];
  }
}

template <typename T>
struct IsFixedDual : std::false_type {};
template <typename S, int N>
struct IsFixedDual<bounds::Dual<S, N>> : std::bool_constant<(N > 0)> {};

/// The ops that take part in pair superinstructions, numbered 0..3 (-1: not fusable).
constexpr int Fusable(OpCode op, int power) {
  return op == OpCode::kAdd ? 0 : op == OpCode::kSub ? 1 : op == OpCode::kMul ? 2
       : (op == OpCode::kPow && power == 2) ? 3 : -1;
}

/// One fusable op k (0 +, 1 -, 2 *, 3 ^2) of operands x, y.
template <int kK, typename T>
inline T Do(const T& x, const T& y) {
  if constexpr (kK == 0) return x + y;
  if constexpr (kK == 1) return x - y;
  if constexpr (kK == 2) return x * y;
  if constexpr (kK == 3) return Pow(x, 2);
}

/// The pair superinstruction kExecPair + 16 * kF + 4 * kI + kJ over double: ops kI at `x` and kJ
/// at the next instruction `y`; kF = 1 (2) when y's first (second) operand is x's result, which
/// is then taken from a register instead of a reload of the slot just stored (0: independent).
template <int kF, int kI, int kJ>
inline void Pair(const Instruction* x, const double* s, double* dst) {
  const double t = Do<kI>(s[x->a], s[x->b]);
  dst[0] = t;
  const Instruction* y = x + 1;
  if constexpr (kF == 1) dst[1] = Do<kJ>(t, s[y->b]);
  if constexpr (kF == 2) dst[1] = Do<kJ>(s[y->a], t);
  if constexpr (kF == 0) dst[1] = Do<kJ>(s[y->a], s[y->b]);
}

/// A link of a chain: t op o for the link codes 0 +, 1 -, 2 *, 3 t^2 (o unused), 4 o - t.
template <int kL>
inline double Link(double t, double o) {
  if constexpr (kL == 0) return t + o;
  if constexpr (kL == 1) return t - o;
  if constexpr (kL == 2) return t * o;
  if constexpr (kL == 3) return Pow(t, 2);
  if constexpr (kL == 4) return o - t;
}

/// The chain superinstruction kExecChain3 + 25 * kI + 5 * kJ + kK over double (see kExecChain3).
template <int kI, int kJ, int kK>
inline void Chain3(const Instruction* x, const double* s, double* dst) {
  double t = Do<kI>(s[x[0].a], s[x[0].b]);
  dst[0] = t;
  t = Link<kJ>(t, s[x[1].other]);
  dst[1] = t;
  t = Link<kK>(t, s[x[2].other]);
  dst[2] = t;
}

/// min and max over double: fmin and fmax with the choice between equal operands (+0 and -0)
/// fixed: a < b ? a : b (a > b ? a : b), the other operand when one is NaN (a when both are).
/// This is glibc's fmin/fmax on x86-64 for every non-NaN pair, but written out: GCC treats
/// fmin/fmax as commutative and may swap the operands of a call, which made min(+0, -0) depend
/// on the compiler (the native tier, clf/native_program.cc, emits the same comparisons).
inline double MinDouble(double a, double b) { return b != b ? a : (a < b ? a : b); }
inline double MaxDouble(double a, double b) { return b != b ? a : (a > b ? a : b); }

template <typename T>
T Min(const T& a, const T& b) {
  if constexpr (std::is_same_v<T, double>) {
    return MinDouble(a, b);
  } else {
    using boost::numeric::min;
    return min(a, b);
  }
}
template <typename T>
T Max(const T& a, const T& b) {
  if constexpr (std::is_same_v<T, double>) {
    return MaxDouble(a, b);
  } else {
    using boost::numeric::max;
    return max(a, b);
  }
}

}  // namespace expression_detail

/// A compiled set of expressions with common inputs. Slots: [0, num_inputs) are the inputs,
/// then the constants, then one slot per instruction. Immutable; Eval is thread-safe.
class Program {
 public:
  Program() = default;

  int num_inputs() const { return num_inputs_; }
  int num_outputs() const { return static_cast<int>(outputs_.size()); }
  int num_slots() const { return num_inputs_ + static_cast<int>(constants_.size()) +
                                 static_cast<int>(code_.size()); }
  const std::vector<Instruction>& code() const { return code_; }
  const std::vector<Constant>& constants() const { return constants_; }
  /// Slot holding output k.
  const std::vector<std::int32_t>& outputs() const { return outputs_; }

  /// Evaluates all outputs: out[k] = expression k at `in`. `work` is scratch space (resized as
  /// needed; pass the same vector to repeated calls to avoid allocation).
  /// @pre in has num_inputs() entries, out has room for num_outputs().
  template <typename T>
  void Eval(const T* in, T* out, std::vector<T>& work) const;

  /// As Eval, but recomputes only the instructions that depend on the late inputs (see
  /// ExpressionCompiler::Compile): the other slots are taken from `work`.
  /// @pre `work` holds the slots of an Eval (or EvalLate) of this program whose early inputs
  /// equal those of `in`.
  template <typename T>
  void EvalLate(const T* in, T* out, std::vector<T>& work) const;

  /// Number of instructions that do not depend on the late inputs (they come first).
  int num_early() const { return num_early_; }
  /// For each input, whether it is late (the late_inputs of ExpressionCompiler::Compile).
  const std::vector<bool>& late_inputs() const { return late_; }

  /// Compiles the double evaluation to native code now instead of after kNativeCompileThreshold
  /// double evaluations (clf/native_program.h); for tests and benchmarks. Returns true if Eval
  /// and EvalLate over double run native code from now on (false: they stay interpreted, for
  /// the reason in native_status()). Copies of a program share its native code.
  bool CompileNative() const;
  /// A copy that is always interpreted (no native tier; for comparisons with native code).
  Program InterpretedCopy() const {
    Program p = *this;
    p.native_ = nullptr;
    return p;
  }
  /// True once the double evaluation runs native code.
  bool is_native() const { return native_ != nullptr && native_->eval() != nullptr; }
  /// "native", or "interpreted: <why>" (not compiled yet, FBV_NO_NATIVE, a libgccjit error, ...).
  std::string native_status() const;

  /// Convenience: the outputs as a vector.
  template <typename T>
  std::vector<T> Eval(const std::vector<T>& in) const {
    std::vector<T> work, out(outputs_.size());
    Eval(in.data(), out.data(), work);
    return out;
  }

  /// For each output: 0 if it does not depend on the inputs flagged in `mask`, 1 if it is affine
  /// in them (with coefficients that may depend on the other inputs), 2 otherwise (structural
  /// analysis; used to detect control-affine dynamics).
  std::vector<int> DegreeIn(const std::vector<bool>& mask) const;
  /// For each output, whether it depends on input i (structurally).
  std::vector<bool> DependsOn(int input) const;

 private:
  friend class ExpressionCompiler;
  template <typename T>
  void Run(const T* in, T* out, T* s, std::size_t first) const;

  int num_inputs_ = 0;
  int num_early_ = 0;
  std::vector<bool> late_;  // per input
  std::vector<Constant> constants_;
  std::vector<Instruction> code_;
  std::vector<std::int32_t> outputs_;
  /// The native tier (evaluation counter and compiled code), shared by copies; null for a
  /// default-constructed program, which is always interpreted.
  std::shared_ptr<NativeTier> native_;
};

/// Parses expressions over named inputs into one DAG and compiles chosen nodes into a Program.
/// Every defect throws bounds::InputError with file, line and column.
class ExpressionCompiler {
 public:
  /// A node of the DAG (returned by Parse, passed to Compile and DefineAlias).
  using NodeId = std::int32_t;

  /// A compiler with no inputs; `pi` and the function names are predefined.
  ExpressionCompiler();

  /// Declares the next input (inputs are numbered 0, 1, ... in declaration order; every compiled
  /// program takes all inputs declared so far). Throws InputError at `where` for an invalid or
  /// taken name.
  int DeclareInput(const std::string& name, const SourceLocation& where);

  /// Makes `name` stand for the constant c. Throws InputError at `where` if the name is taken.
  void DefineConstant(const std::string& name, const Constant& c, const SourceLocation& where);
  /// Makes `name` stand for the node (a `let` binding). Throws InputError if the name is taken.
  void DefineAlias(const std::string& name, NodeId node, const SourceLocation& where);
  /// True if `name` is an input, constant, alias or function name.
  bool IsDefined(const std::string& name) const;

  /// Parses `text` (an expression starting at `where`). Throws InputError on any error.
  NodeId Parse(std::string_view text, const SourceLocation& where);

  /// The constant value of a node, if it is constant (e.g. after Parse("2*pi")).
  const Constant* ConstantValue(NodeId node) const;

  /// Compiles the nodes into a program whose output k is outputs[k]. Instructions that do not
  /// depend on the inputs flagged in `late_inputs` are placed first, so that Program::EvalLate
  /// can re-evaluate for new late inputs only (e.g. lambda in a min over lambda).
  Program Compile(const std::vector<NodeId>& outputs, const std::vector<bool>& late_inputs = {}) const;

  /// Number of nodes (for tests of sharing).
  int num_nodes() const { return static_cast<int>(nodes_.size()); }

 private:
  struct Node {
    enum Kind : std::uint8_t { kInput, kConst, kOp } kind;
    OpCode op = OpCode::kAdd;
    std::int32_t a = -1, b = -1, power = 0;
    std::int32_t index = 0;  // input number or constant number
  };
  friend class Parser;
  NodeId AddInput(int i);
  NodeId AddConstant(const Constant& c);
  /// Creates (or reuses) op(a, b); folds constants. Throws at `where` if a folded constant is
  /// undefined or not finite.
  NodeId AddOp(OpCode op, NodeId a, NodeId b, int power, const SourceLocation& where);
  void CheckFree(const std::string& name, const SourceLocation& where) const;

  int num_inputs_ = 0;
  std::vector<Node> nodes_;
  std::vector<Constant> constants_;
  std::map<std::string, NodeId> names_;
  std::map<std::tuple<int, int, int, int>, NodeId> op_cache_;
  std::map<std::pair<std::uint64_t, std::uint64_t>, NodeId> const_cache_;
};

template <typename T>
void Program::Eval(const T* in, T* out, std::vector<T>& work) const {
  const std::size_t nslots = static_cast<std::size_t>(num_slots());
  if (work.size() < nslots) work.resize(nslots, expression_detail::FromConstant<T>(Constant{}));
  if constexpr (std::is_same_v<T, double>) {
    if (native_ != nullptr) {
      if (const NativeEvalFunction f = native_->eval(); f != nullptr) {
        f(in, out, work.data());
        return;
      }
      native_->CountInterpretedEval(*this);
    }
  }
  T* s = work.data();
  for (int i = 0; i < num_inputs_; ++i) s[i] = in[i];
  T* c = s + num_inputs_;
  for (std::size_t i = 0; i < constants_.size(); ++i)
    c[i] = expression_detail::FromConstant<T>(constants_[i]);
  Run(in, out, s, 0);
}

template <typename T>
void Program::EvalLate(const T* in, T* out, std::vector<T>& work) const {
  if constexpr (std::is_same_v<T, double>) {
    if (native_ != nullptr) {
      if (const NativeEvalFunction f = native_->eval_late(); f != nullptr) {
        f(in, out, work.data());
        return;
      }
      native_->CountInterpretedEval(*this);
    }
  }
  T* s = work.data();
  for (int i = 0; i < num_inputs_; ++i)
    if (late_[i]) s[i] = in[i];
  Run(in, out, s, static_cast<std::size_t>(num_early_));
}

template <typename T>
void Program::Run(const T* /*in*/, T* out, T* s, std::size_t first) const {
  using std::sin, std::cos, std::tan, std::exp, std::log, std::sqrt, std::abs, std::atan,
      std::tanh;
  T* r = s + num_inputs_ + constants_.size();
  const Instruction* code = code_.data();
  const std::size_t ncode = code_.size();
  // The pair and triple superinstructions only pay for double (for heavier scalars the dispatch
  // is a small part of the cost): other types (and compilers without labels as values) dispatch
  // on `op`, so the later instructions of a superinstruction run on their own; kExecSinCos is
  // used by every type.
  constexpr bool kPairs = std::is_same_v<T, double>;
#if defined(__GNUC__)
  if constexpr (kPairs) {
    // Direct threading (GNU labels as values): each handler ends with its own indirect jump to
    // the next instruction's handler, which predicts better than one shared switch.
    if (first >= ncode) goto done;
    {
      static const void* const kTable[kExecChain3 + 100] = {
          &&op_add, &&op_sub, &&op_mul, &&op_div, &&op_neg, &&op_pow, &&op_sin, &&op_cos, &&op_tan,
          &&op_exp, &&op_log, &&op_sqrt, &&op_abs, &&op_atan, &&op_tanh, &&op_min, &&op_max,
          &&op_divpow2, &&bad, &&bad, &&bad, &&bad, &&bad, &&bad, &&bad, &&bad, &&bad, &&bad, &&bad, &&bad,
          &&bad, &&bad, &&op_sincos,
#define FBV_L4(F, I) &&pair_##F##_##I##_0, &&pair_##F##_##I##_1, &&pair_##F##_##I##_2, &&pair_##F##_##I##_3,
#define FBV_L16(F) FBV_L4(F, 0) FBV_L4(F, 1) FBV_L4(F, 2) FBV_L4(F, 3)
          FBV_L16(0) FBV_L16(1) FBV_L16(2)
#define FBV_T5(I, J) &&chain_##I##_##J##_0, &&chain_##I##_##J##_1, &&chain_##I##_##J##_2, &&chain_##I##_##J##_3, &&chain_##I##_##J##_4,
#define FBV_T25(I) FBV_T5(I, 0) FBV_T5(I, 1) FBV_T5(I, 2) FBV_T5(I, 3) FBV_T5(I, 4)
          FBV_T25(0) FBV_T25(1) FBV_T25(2) FBV_T25(3)
#undef FBV_T25
#undef FBV_T5
#undef FBV_L16
#undef FBV_L4
      };
      std::size_t i = first;
      const Instruction* ip = code + i;
#define FBV_NEXT(STEP)                  \
  i += (STEP);                          \
  if (i >= ncode) goto done;            \
  ip = code + i;                        \
  goto* kTable[ip->exec];
      goto* kTable[ip->exec];
#define FBV_OP(LABEL, EXPR)      \
  LABEL : {                      \
    const T& a = s[ip->a];       \
    r[i] = EXPR;                 \
    FBV_NEXT(1)                  \
  }
      FBV_OP(op_add, a + s[ip->b])
      FBV_OP(op_sub, a - s[ip->b])
      FBV_OP(op_mul, a * s[ip->b])
      FBV_OP(op_div, a / s[ip->b])
      FBV_OP(op_neg, -a)
      FBV_OP(op_pow, expression_detail::Pow(a, ip->power))
      FBV_OP(op_sin, sin(a))
      FBV_OP(op_cos, cos(a))
      FBV_OP(op_tan, tan(a))
      FBV_OP(op_exp, exp(a))
      FBV_OP(op_log, log(a))
      FBV_OP(op_sqrt, sqrt(a))
      FBV_OP(op_abs, abs(a))
      FBV_OP(op_atan, atan(a))
      FBV_OP(op_tanh, tanh(a))
      FBV_OP(op_min, expression_detail::Min(a, s[ip->b]))
      FBV_OP(op_max, expression_detail::Max(a, s[ip->b]))
      FBV_OP(op_divpow2, a * std::bit_cast<double>(static_cast<std::uint64_t>(ip->other) << 52))
#undef FBV_OP
    op_sincos:
      expression_detail::SinCos(s[ip->a], r[i], r[i + 1]);
      FBV_NEXT(2)
#define FBV_P(F, I, J)                                    \
  pair_##F##_##I##_##J : expression_detail::Pair<F, I, J>(ip, s, r + i); \
  FBV_NEXT(2)
#define FBV_P4(F, I) FBV_P(F, I, 0) FBV_P(F, I, 1) FBV_P(F, I, 2) FBV_P(F, I, 3)
#define FBV_P16(F) FBV_P4(F, 0) FBV_P4(F, 1) FBV_P4(F, 2) FBV_P4(F, 3)
      FBV_P16(0) FBV_P16(1) FBV_P16(2)
#define FBV_T(I, J, K)                                                        \
  chain_##I##_##J##_##K : expression_detail::Chain3<I, J, K>(ip, s, r + i); \
  FBV_NEXT(3)
#define FBV_T5(I, J) FBV_T(I, J, 0) FBV_T(I, J, 1) FBV_T(I, J, 2) FBV_T(I, J, 3) FBV_T(I, J, 4)
#define FBV_T25(I) FBV_T5(I, 0) FBV_T5(I, 1) FBV_T5(I, 2) FBV_T5(I, 3) FBV_T5(I, 4)
      FBV_T25(0) FBV_T25(1) FBV_T25(2) FBV_T25(3)
#undef FBV_T25
#undef FBV_T5
#undef FBV_T
#undef FBV_P16
#undef FBV_P4
#undef FBV_P
#undef FBV_NEXT
    bad:
      std::abort();  // not an exec code that Compile emits
    }
  done:
    for (std::size_t k = 0; k < outputs_.size(); ++k) out[k] = s[outputs_[k]];
    return;
  }
#endif
  for (std::size_t i = first; i < ncode; ++i) {
    const Instruction& ins = code[i];
    const T& a = s[ins.a];
    const int exec = ins.exec == kExecSinCos ? kExecSinCos : static_cast<int>(ins.op);
    if constexpr (expression_detail::IsFixedDual<T>::value) {
      switch (exec) {
        case static_cast<int>(OpCode::kAdd): expression_detail::DualInto<0>(a, s[ins.b], r[i]); continue;
        case static_cast<int>(OpCode::kSub): expression_detail::DualInto<1>(a, s[ins.b], r[i]); continue;
        case static_cast<int>(OpCode::kMul): expression_detail::DualInto<2>(a, s[ins.b], r[i]); continue;
        case static_cast<int>(OpCode::kNeg): expression_detail::DualInto<4>(a, a, r[i]); continue;
        case static_cast<int>(OpCode::kPow):
          if (ins.power == 2) {
            expression_detail::DualInto<3>(a, a, r[i]);
            continue;
          }
          break;
        default: break;
      }
    }
    switch (exec) {
#define FBV_EXPRESSION_OP(OP, EXPR) \
  case static_cast<int>(OpCode::OP): r[i] = EXPR; break;
      FBV_EXPRESSION_OP(kAdd, a + s[ins.b])
      FBV_EXPRESSION_OP(kSub, a - s[ins.b])
      FBV_EXPRESSION_OP(kMul, a * s[ins.b])
      FBV_EXPRESSION_OP(kDiv, a / s[ins.b])
      FBV_EXPRESSION_OP(kNeg, -a)
      FBV_EXPRESSION_OP(kPow, expression_detail::Pow(a, ins.power))
      FBV_EXPRESSION_OP(kSin, sin(a))
      FBV_EXPRESSION_OP(kCos, cos(a))
      FBV_EXPRESSION_OP(kTan, tan(a))
      FBV_EXPRESSION_OP(kExp, exp(a))
      FBV_EXPRESSION_OP(kLog, log(a))
      FBV_EXPRESSION_OP(kSqrt, sqrt(a))
      FBV_EXPRESSION_OP(kAbs, abs(a))
      FBV_EXPRESSION_OP(kAtan, atan(a))
      FBV_EXPRESSION_OP(kTanh, tanh(a))
      FBV_EXPRESSION_OP(kMin, expression_detail::Min(a, s[ins.b]))
      FBV_EXPRESSION_OP(kMax, expression_detail::Max(a, s[ins.b]))
#undef FBV_EXPRESSION_OP
      case kExecSinCos:
        expression_detail::SinCos(a, r[i], r[i + 1]);
        ++i;
        break;
      default:
        break;
    }
  }
  for (std::size_t k = 0; k < outputs_.size(); ++k) out[k] = s[outputs_[k]];
}

/// Second-order evaluation (issue 15): an enclosure, over the box, of the Hessian of output
/// `output` with respect to the first box.size() inputs (the inputs beyond are held at `rest`,
/// point or interval values), by forward mode over a dual of interval duals
/// (bounds::Dual<bounds::Dual<FastInterval>>). nullopt when the program is not C^2 wherever it
/// might be evaluated (it contains abs, min or max: their kinks make the Hessian a measure) or an
/// entry is not finite (sqrt or a quotient whose argument may vanish on the box).
std::optional<bounds::IMat> EncloseHessian(const Program& program, const bounds::IVec& box,
                                           const std::vector<bounds::Interval>& rest = {}, int output = 0);

}  // namespace fbv::clf
