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
/// Interval, FastInterval, and the forward-mode dual numbers of bounds/dual.h).

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "bounds/interval.h"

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

/// One instruction: slot[dst] = op(slot[a], slot[b]) (b unused for unary ops; `power` for kPow).
/// The destination slot of instruction i is first_instruction_slot + i.
struct Instruction {
  OpCode op;
  std::int32_t a = 0;
  std::int32_t b = 0;
  std::int32_t power = 0;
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
    return boost::numeric::pow(x, n);
  } else {
    using std::pow;
    if (n == 2) return Square(x);  // the dual numbers of bounds/dual.h (tight value enclosure)
    return pow(x, n);
  }
}

template <typename T>
T Min(const T& a, const T& b) {
  if constexpr (std::is_same_v<T, double>) {
    return std::fmin(a, b);
  } else {
    using boost::numeric::min;
    return min(a, b);
  }
}
template <typename T>
T Max(const T& a, const T& b) {
  if constexpr (std::is_same_v<T, double>) {
    return std::fmax(a, b);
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
  T* s = work.data();
  for (int i = 0; i < num_inputs_; ++i) s[i] = in[i];
  T* c = s + num_inputs_;
  for (std::size_t i = 0; i < constants_.size(); ++i)
    c[i] = expression_detail::FromConstant<T>(constants_[i]);
  Run(in, out, s, 0);
}

template <typename T>
void Program::EvalLate(const T* in, T* out, std::vector<T>& work) const {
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
  const std::size_t ncode = code_.size();
  for (std::size_t i = first; i < ncode; ++i) {
    const Instruction& ins = code_[i];
    const T& a = s[ins.a];
    switch (ins.op) {
      case OpCode::kAdd: r[i] = a + s[ins.b]; break;
      case OpCode::kSub: r[i] = a - s[ins.b]; break;
      case OpCode::kMul: r[i] = a * s[ins.b]; break;
      case OpCode::kDiv: r[i] = a / s[ins.b]; break;
      case OpCode::kNeg: r[i] = -a; break;
      case OpCode::kPow: r[i] = expression_detail::Pow(a, ins.power); break;
      case OpCode::kSin: r[i] = sin(a); break;
      case OpCode::kCos: r[i] = cos(a); break;
      case OpCode::kTan: r[i] = tan(a); break;
      case OpCode::kExp: r[i] = exp(a); break;
      case OpCode::kLog: r[i] = log(a); break;
      case OpCode::kSqrt: r[i] = sqrt(a); break;
      case OpCode::kAbs: r[i] = abs(a); break;
      case OpCode::kAtan: r[i] = atan(a); break;
      case OpCode::kTanh: r[i] = tanh(a); break;
      case OpCode::kMin: r[i] = expression_detail::Min(a, s[ins.b]); break;
      case OpCode::kMax: r[i] = expression_detail::Max(a, s[ins.b]); break;
    }
  }
  for (std::size_t k = 0; k < outputs_.size(); ++k) out[k] = s[outputs_[k]];
}

}  // namespace fbv::clf
