#include "clf/expression.h"

#include <string>

#include <stdexcept>

#include <optional>

#include <cfenv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <tuple>

#include "bounds/errors.h"

namespace fbv::clf {

namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsNameStart(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool IsNameChar(char c) { return IsNameStart(c) || IsDigit(c); }

bool IsValidName(const std::string& s) {
  if (s.empty() || !IsNameStart(s[0])) return false;
  for (char c : s)
    if (!IsNameChar(c)) return false;
  return true;
}

/// strtod of a validated literal under the given rounding mode (glibc honours it).
double StrtodRounded(const std::string& s, int mode) {
  const int saved = std::fegetround();
  std::fesetround(mode);
  volatile double r = std::strtod(s.c_str(), nullptr);
  std::fesetround(saved);
  return r;
}

struct FunctionInfo {
  const char* name;
  OpCode op;
  int min_args;  // max_args is min_args for unary functions, unbounded for min/max
};
constexpr FunctionInfo kFunctions[] = {
    {"sin", OpCode::kSin, 1},   {"cos", OpCode::kCos, 1},   {"tan", OpCode::kTan, 1},
    {"exp", OpCode::kExp, 1},   {"log", OpCode::kLog, 1},   {"sqrt", OpCode::kSqrt, 1},
    {"abs", OpCode::kAbs, 1},   {"atan", OpCode::kAtan, 1}, {"tanh", OpCode::kTanh, 1},
    {"min", OpCode::kMin, 2},   {"max", OpCode::kMax, 2},
};

const FunctionInfo* FindFunction(std::string_view name) {
  for (const FunctionInfo& f : kFunctions)
    if (name == f.name) return &f;
  return nullptr;
}

/// The function names of the language, as a list for messages ("sin, cos, ..., min, max").
std::string FunctionList() {
  std::string s;
  for (const FunctionInfo& f : kFunctions) s += (s.empty() ? "" : ", ") + std::string(f.name);
  return s;
}

/// How to write a common function that the language lacks, or "" (for unknown-function messages).
std::string RewriteHint(std::string_view name) {
  struct Hint {
    const char* name;
    const char* how;
  };
  static constexpr Hint kHints[] = {
      {"sinh", "(exp(x) - exp(-x))/2"}, {"cosh", "(exp(x) + exp(-x))/2"},
      {"pow", "x^n with an integer n"}, {"ln", "log(x)"},
      {"hypot", "sqrt(x^2 + y^2)"},     {"sq", "x^2"},
      {"arctan", "atan(x)"},            {"fabs", "abs(x)"},
      {"sign", "x/abs(x) away from 0, or a smooth tanh(k*x)"},
  };
  for (const Hint& h : kHints)
    if (name == h.name) return std::string("; write ") + h.how + " instead";
  return "";
}

bool IsBinary(OpCode op) { return IsBinaryOp(op); }
bool IsCommutative(OpCode op) {
  return op == OpCode::kAdd || op == OpCode::kMul || op == OpCode::kMin || op == OpCode::kMax;
}

std::uint64_t Bits(double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return u;
}

/// One op on double and on Interval, for constant folding.
template <typename T>
T Apply(OpCode op, const T& a, const T& b, int power) {
  using std::sin, std::cos, std::tan, std::exp, std::log, std::sqrt, std::abs, std::atan,
      std::tanh;
  switch (op) {
    case OpCode::kAdd: return a + b;
    case OpCode::kSub: return a - b;
    case OpCode::kMul: return a * b;
    case OpCode::kDiv: return a / b;
    case OpCode::kNeg: return -a;
    case OpCode::kPow: return expression_detail::Pow(a, power);
    case OpCode::kSin: return sin(a);
    case OpCode::kCos: return cos(a);
    case OpCode::kTan: return tan(a);
    case OpCode::kExp: return exp(a);
    case OpCode::kLog: return log(a);
    case OpCode::kSqrt: return sqrt(a);
    case OpCode::kAbs: return abs(a);
    case OpCode::kAtan: return atan(a);
    case OpCode::kTanh: return tanh(a);
    case OpCode::kMin: return expression_detail::Min(a, b);
    case OpCode::kMax: return expression_detail::Max(a, b);
  }
  return a;
}

std::string Printable(char c) {
  if (c >= 32 && c < 127) return std::string("'") + c + "'";
  static const char* hex = "0123456789abcdef";
  const auto u = static_cast<unsigned char>(c);
  return std::string("byte 0x") + hex[u >> 4] + hex[u & 15];
}

}  // namespace

bool ParseDecimal(std::string_view text, Constant* out) {
  std::size_t i = 0, n = text.size();
  std::size_t digits = 0;
  while (i < n && IsDigit(text[i])) ++i, ++digits;
  if (i < n && text[i] == '.') {
    ++i;
    while (i < n && IsDigit(text[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
    std::size_t edigits = 0;
    while (i < n && IsDigit(text[i])) ++i, ++edigits;
    if (edigits == 0) return false;
  }
  if (i != n) return false;
  const std::string s(text);
  const double nearest = StrtodRounded(s, FE_TONEAREST);
  const double lo = StrtodRounded(s, FE_DOWNWARD);
  const double hi = StrtodRounded(s, FE_UPWARD);
  if (!std::isfinite(nearest) || !std::isfinite(lo) || !std::isfinite(hi)) return false;
  if (!(lo <= nearest && nearest <= hi)) return false;
  out->nearest = nearest;
  out->enclosure = bounds::Interval(lo, hi);
  return true;
}

const char* OpName(OpCode op) {
  switch (op) {
    case OpCode::kAdd: return "+";
    case OpCode::kSub: return "-";
    case OpCode::kMul: return "*";
    case OpCode::kDiv: return "/";
    case OpCode::kNeg: return "unary -";
    case OpCode::kPow: return "^";
    default: break;
  }
  for (const FunctionInfo& f : kFunctions)
    if (f.op == op) return f.name;
  return "?";
}

std::vector<std::string> FunctionNames() {
  std::vector<std::string> names;
  for (const FunctionInfo& f : kFunctions) names.emplace_back(f.name);
  return names;
}

bool Program::CompileNative() const { return native_ != nullptr && native_->Compile(*this); }

std::string Program::native_status() const {
  return native_ != nullptr ? native_->status() : "interpreted: no native tier (default-constructed or InterpretedCopy)";
}

std::vector<int> Program::DegreeIn(const std::vector<bool>& mask) const {
  std::vector<int> deg(static_cast<std::size_t>(num_slots()), 0);
  for (int i = 0; i < num_inputs_ && i < static_cast<int>(mask.size()); ++i) deg[i] = mask[i] ? 1 : 0;
  const std::size_t first = static_cast<std::size_t>(num_inputs_) + constants_.size();
  for (std::size_t i = 0; i < code_.size(); ++i) {
    const Instruction& ins = code_[i];
    const int da = deg[ins.a];
    const int db = IsBinary(ins.op) ? deg[ins.b] : 0;
    int d = 2;
    switch (ins.op) {
      case OpCode::kAdd:
      case OpCode::kSub: d = std::max(da, db); break;
      case OpCode::kNeg: d = da; break;
      case OpCode::kMul: d = da == 0 ? db : (db == 0 ? da : 2); break;
      case OpCode::kDiv: d = db == 0 ? da : 2; break;
      case OpCode::kPow: d = (da == 0 || ins.power == 0) ? 0 : (ins.power == 1 ? da : 2); break;
      default: d = (da == 0 && db == 0) ? 0 : 2; break;
    }
    deg[first + i] = d;
  }
  std::vector<int> result;
  for (std::int32_t o : outputs_) result.push_back(deg[o]);
  return result;
}

std::vector<bool> Program::DependsOn(int input) const {
  std::vector<bool> mask(static_cast<std::size_t>(num_inputs_), false);
  if (input >= 0 && input < num_inputs_) mask[input] = true;
  const std::vector<int> deg = DegreeIn(mask);
  std::vector<bool> result;
  for (int d : deg) result.push_back(d > 0);
  return result;
}

// ---------------------------------------------------------------------------------------------
// Parser

/// Recursive-descent parser over one expression text (see the grammar in expression.h).
class Parser {
 public:
  Parser(ExpressionCompiler& c, std::string_view text, const SourceLocation& where)
      : c_(c), text_(text), where_(where) {}

  ExpressionCompiler::NodeId Run() {
    Next();
    if (tok_.kind == Tok::kEnd) Fail(tok_.pos, "empty expression");
    const auto node = Expr();
    if (tok_.kind != Tok::kEnd) Fail(tok_.pos, "unexpected " + Describe(tok_) + " after the expression");
    return node;
  }

 private:
  enum class Tok { kNumber, kName, kOp, kEnd };
  struct Token {
    Tok kind = Tok::kEnd;
    std::size_t pos = 0;
    std::string_view text;
  };
  static constexpr int kMaxDepth = 200;

  [[noreturn]] void Fail(std::size_t pos, const std::string& message) const {
    int line = where_.line > 0 ? where_.line : 1;
    int col = (where_.col > 0 ? where_.col : 1) + static_cast<int>(pos);
    // Multi-line texts (YAML block scalars): count lines inside the text.
    const std::size_t nl = text_.substr(0, std::min(pos, text_.size())).rfind('\n');
    if (nl != std::string_view::npos) {
      for (std::size_t i = 0; i < pos && i < text_.size(); ++i) line += text_[i] == '\n';
      col = static_cast<int>(pos - nl);
    }
    throw bounds::InputError(where_.file.empty() ? "<expression>" : where_.file, line, col, message);
  }
  SourceLocation At(std::size_t pos) const {
    SourceLocation w = where_;
    w.line = w.line > 0 ? w.line : 1;
    w.col = (w.col > 0 ? w.col : 1) + static_cast<int>(pos);
    if (w.file.empty()) w.file = "<expression>";
    return w;
  }
  static std::string Describe(const Token& t) {
    switch (t.kind) {
      case Tok::kEnd: return "end of expression";
      case Tok::kNumber: return "number '" + std::string(t.text) + "'";
      case Tok::kName: return "name '" + std::string(t.text) + "'";
      case Tok::kOp: return "'" + std::string(t.text) + "'";
    }
    return "token";
  }

  void Next() {
    std::size_t i = pos_;
    const std::size_t n = text_.size();
    while (i < n && (text_[i] == ' ' || text_[i] == '\t' || text_[i] == '\n' || text_[i] == '\r')) ++i;
    tok_.pos = i;
    if (i >= n) {
      tok_.kind = Tok::kEnd;
      tok_.text = {};
      pos_ = i;
      return;
    }
    const char ch = text_[i];
    std::size_t j = i;
    if (IsDigit(ch) || (ch == '.' && i + 1 < n && IsDigit(text_[i + 1]))) {
      while (j < n && IsDigit(text_[j])) ++j;
      if (j < n && text_[j] == '.') {
        ++j;
        while (j < n && IsDigit(text_[j])) ++j;
      }
      if (j < n && (text_[j] == 'e' || text_[j] == 'E')) {
        std::size_t k = j + 1;
        if (k < n && (text_[k] == '+' || text_[k] == '-')) ++k;
        if (k < n && IsDigit(text_[k])) {
          while (k < n && IsDigit(text_[k])) ++k;
          j = k;
        } else {
          Fail(j, "malformed exponent in number '" + std::string(text_.substr(i, k - i)) + "'");
        }
      }
      if (j < n && (IsNameChar(text_[j]) || text_[j] == '.'))
        Fail(j, "malformed number '" + std::string(text_.substr(i, j - i + 1)) + "'");
      tok_.kind = Tok::kNumber;
    } else if (IsNameStart(ch)) {
      while (j < n && IsNameChar(text_[j])) ++j;
      tok_.kind = Tok::kName;
    } else if (std::strchr("+-*/^(),", ch) != nullptr && ch != '\0') {
      j = i + 1;
      tok_.kind = Tok::kOp;
    } else {
      Fail(i, "unexpected character " + Printable(ch));
    }
    tok_.text = text_.substr(i, j - i);
    pos_ = j;
  }
  bool IsOp(char c) const { return tok_.kind == Tok::kOp && tok_.text[0] == c; }
  void Expect(char c, const std::string& context) {
    if (!IsOp(c)) Fail(tok_.pos, std::string("expected '") + c + "' " + context + ", found " + Describe(tok_));
    Next();
  }
  void Enter() {
    if (++depth_ > kMaxDepth) Fail(tok_.pos, "expression nested too deeply (more than " +
                                                 std::to_string(kMaxDepth) + " levels)");
  }

  ExpressionCompiler::NodeId Expr() {
    auto lhs = Term();
    while (IsOp('+') || IsOp('-')) {
      const OpCode op = IsOp('+') ? OpCode::kAdd : OpCode::kSub;
      const std::size_t at = tok_.pos;
      Next();
      const auto rhs = Term();
      lhs = c_.AddOp(op, lhs, rhs, 0, At(at));
    }
    return lhs;
  }
  ExpressionCompiler::NodeId Term() {
    auto lhs = Unary();
    while (IsOp('*') || IsOp('/')) {
      const OpCode op = IsOp('*') ? OpCode::kMul : OpCode::kDiv;
      const std::size_t at = tok_.pos;
      if (op == OpCode::kMul && at + 1 < text_.size() && text_[at + 1] == '*')
        Fail(at, "'**' is not an operator: the power operator is '^' (write x^2, not x**2)");
      Next();
      const auto rhs = Unary();
      lhs = c_.AddOp(op, lhs, rhs, 0, At(at));
    }
    return lhs;
  }
  ExpressionCompiler::NodeId Unary() {
    if (IsOp('-') || IsOp('+')) {
      Enter();
      const bool neg = IsOp('-');
      const std::size_t at = tok_.pos;
      Next();
      auto arg = Unary();
      --depth_;
      return neg ? c_.AddOp(OpCode::kNeg, arg, -1, 0, At(at)) : arg;
    }
    return Power();
  }
  ExpressionCompiler::NodeId Power() {
    auto base = Primary();
    if (!IsOp('^')) return base;
    const std::size_t at = tok_.pos;
    Next();
    const bool paren = IsOp('(');
    if (paren) Next();
    bool negative = false;
    if (IsOp('-') || IsOp('+')) {
      negative = IsOp('-');
      Next();
    }
    if (tok_.kind != Tok::kNumber || tok_.text.find_first_not_of("0123456789") != std::string_view::npos)
      Fail(tok_.pos, "the exponent of '^' must be an integer literal, found " + Describe(tok_));
    long long n = 0;
    for (char d : tok_.text) {
      n = n * 10 + (d - '0');
      if (n > kMaxExponent) Fail(tok_.pos, "exponent larger than " + std::to_string(kMaxExponent));
    }
    Next();
    if (paren) Expect(')', "after the exponent");
    if (IsOp('^')) Fail(tok_.pos, "chained '^' is ambiguous; use parentheses");
    const int power = static_cast<int>(negative ? -n : n);
    return c_.AddOp(OpCode::kPow, base, -1, power, At(at));
  }
  ExpressionCompiler::NodeId Primary() {
    const Token t = tok_;
    switch (t.kind) {
      case Tok::kNumber: {
        Constant k;
        if (!ParseDecimal(t.text, &k)) Fail(t.pos, "number '" + std::string(t.text) + "' is not finite");
        Next();
        return c_.AddConstant(k);
      }
      case Tok::kName: {
        Next();
        const std::string name(t.text);
        if (const FunctionInfo* f = FindFunction(name)) {
          if (!IsOp('(')) Fail(t.pos, "'" + name + "' is a function; write " + name + "(...)");
          Enter();
          Next();
          std::vector<ExpressionCompiler::NodeId> args{Expr()};
          while (IsOp(',')) {
            Next();
            args.push_back(Expr());
          }
          Expect(')', "to close the arguments of '" + name + "'");
          --depth_;
          const bool variadic = f->min_args >= 2;
          if (static_cast<int>(args.size()) < f->min_args || (!variadic && args.size() != 1))
            Fail(t.pos, "'" + name + "' takes " + (variadic ? "at least 2 arguments" : "1 argument") +
                            ", got " + std::to_string(args.size()));
          if (!variadic) return c_.AddOp(f->op, args[0], -1, 0, At(t.pos));
          auto acc = args[0];
          for (std::size_t k = 1; k < args.size(); ++k) acc = c_.AddOp(f->op, acc, args[k], 0, At(t.pos));
          return acc;
        }
        const auto it = c_.names_.find(name);
        if (it == c_.names_.end()) {
          std::string known;
          int count = 0;
          for (const auto& [k, v] : c_.names_) {
            if (count++ > 0) known += ", ";
            known += k;
            if (count >= 24) {
              known += ", ...";
              break;
            }
          }
          if (IsOp('('))
            Fail(t.pos, "unknown function '" + name + "' (functions: " + FunctionList() + ")" +
                            RewriteHint(name) + "; other known names: " + known);
          Fail(t.pos, "unknown name '" + name + "' (known names: " + known + "); functions: " + FunctionList());
        }
        if (IsOp('(')) Fail(tok_.pos, "'" + name + "' is not a function");
        return it->second;
      }
      case Tok::kOp:
        if (IsOp('(')) {
          Enter();
          Next();
          auto inner = Expr();
          Expect(')', "to close '(' at column " + std::to_string(At(t.pos).col));
          --depth_;
          return inner;
        }
        Fail(t.pos, "expected a number, name or '(', found " + Describe(t));
      case Tok::kEnd:
        Fail(t.pos, "unexpected end of expression");
    }
    Fail(t.pos, "unexpected token");
  }

  ExpressionCompiler& c_;
  std::string_view text_;
  SourceLocation where_;
  std::size_t pos_ = 0;
  Token tok_;
  int depth_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Compiler

ExpressionCompiler::ExpressionCompiler() {
  Constant pi;
  pi.nearest = M_PI;
  pi.enclosure = bounds::Pi();
  names_["pi"] = AddConstant(pi);
}

void ExpressionCompiler::CheckFree(const std::string& name, const SourceLocation& where) const {
  const auto fail = [&](const std::string& m) {
    throw bounds::InputError(where.file, where.line, where.col, m);
  };
  if (!IsValidName(name)) fail("'" + name + "' is not a valid name (letters, digits, '_'; not starting with a digit)");
  if (FindFunction(name) != nullptr) fail("'" + name + "' is a function name and cannot be redefined");
  if (names_.count(name) != 0) fail("name '" + name + "' is already defined");
}

int ExpressionCompiler::DeclareInput(const std::string& name, const SourceLocation& where) {
  CheckFree(name, where);
  const int i = num_inputs_++;
  names_[name] = AddInput(i);
  return i;
}

void ExpressionCompiler::DefineConstant(const std::string& name, const Constant& c,
                                        const SourceLocation& where) {
  CheckFree(name, where);
  names_[name] = AddConstant(c);
}

void ExpressionCompiler::DefineAlias(const std::string& name, NodeId node, const SourceLocation& where) {
  CheckFree(name, where);
  names_[name] = node;
}

bool ExpressionCompiler::IsDefined(const std::string& name) const {
  return names_.count(name) != 0 || FindFunction(name) != nullptr;
}

ExpressionCompiler::NodeId ExpressionCompiler::Parse(std::string_view text, const SourceLocation& where) {
  Parser p(*this, text, where);
  return p.Run();
}

const Constant* ExpressionCompiler::ConstantValue(NodeId node) const {
  if (node < 0 || node >= num_nodes() || nodes_[node].kind != Node::kConst) return nullptr;
  return &constants_[nodes_[node].index];
}

ExpressionCompiler::NodeId ExpressionCompiler::AddInput(int i) {
  Node n{Node::kInput};
  n.index = i;
  nodes_.push_back(n);
  return num_nodes() - 1;
}

ExpressionCompiler::NodeId ExpressionCompiler::AddConstant(const Constant& c) {
  const auto key = std::make_pair(Bits(c.enclosure.lower()) ^ (Bits(c.nearest) * 0x9E3779B97F4A7C15ull),
                                  Bits(c.enclosure.upper()));
  if (const auto it = const_cache_.find(key); it != const_cache_.end()) {
    const Constant& old = constants_[nodes_[it->second].index];
    if (Bits(old.nearest) == Bits(c.nearest) && Bits(old.enclosure.lower()) == Bits(c.enclosure.lower()))
      return it->second;
  }
  Node n{Node::kConst};
  n.index = static_cast<std::int32_t>(constants_.size());
  constants_.push_back(c);
  nodes_.push_back(n);
  const_cache_[key] = num_nodes() - 1;
  return num_nodes() - 1;
}

ExpressionCompiler::NodeId ExpressionCompiler::AddOp(OpCode op, NodeId a, NodeId b, int power,
                                                     const SourceLocation& where) {
  if (!IsBinary(op)) b = -1;
  if (op != OpCode::kPow) power = 0;
  if (IsCommutative(op) && b < a) std::swap(a, b);
  const Constant* ca = ConstantValue(a);
  const Constant* cb = b >= 0 ? ConstantValue(b) : nullptr;
  if (ca != nullptr && (b < 0 || cb != nullptr)) {
    Constant r;
    const Constant zero{};
    const Constant& kb = cb != nullptr ? *cb : zero;
    r.nearest = Apply<double>(op, ca->nearest, kb.nearest, power);
    r.enclosure = Apply<bounds::Interval>(op, ca->enclosure, kb.enclosure, power);
    if (!bounds::IsFinite(r.enclosure) || !std::isfinite(r.nearest))
      throw bounds::InputError(where.file, where.line, where.col,
                               std::string("constant subexpression '") + OpName(op) +
                                   "' is undefined or not finite");
    return AddConstant(r);
  }
  const auto key = std::make_tuple(static_cast<int>(op), a, b, power);
  if (const auto it = op_cache_.find(key); it != op_cache_.end()) return it->second;
  Node n{Node::kOp};
  n.op = op;
  n.a = a;
  n.b = b;
  n.power = power;
  nodes_.push_back(n);
  op_cache_[key] = num_nodes() - 1;
  return num_nodes() - 1;
}

Program ExpressionCompiler::Compile(const std::vector<NodeId>& outputs,
                                    const std::vector<bool>& late_inputs) const {
  std::vector<bool> late(nodes_.size(), false);
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const Node& n = nodes_[k];
    if (n.kind == Node::kInput) late[k] = n.index < static_cast<int>(late_inputs.size()) && late_inputs[n.index];
    if (n.kind == Node::kOp) late[k] = late[n.a] || (n.b >= 0 && late[n.b]);
  }
  std::vector<bool> used(nodes_.size(), false);
  for (NodeId o : outputs) used.at(static_cast<std::size_t>(o)) = true;
  for (std::size_t k = nodes_.size(); k-- > 0;) {
    if (!used[k] || nodes_[k].kind != Node::kOp) continue;
    used[nodes_[k].a] = true;
    if (nodes_[k].b >= 0) used[nodes_[k].b] = true;
  }
  Program p;
  p.num_inputs_ = num_inputs_;
  std::vector<std::int32_t> slot(nodes_.size(), -1);
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    if (!used[k]) continue;
    if (nodes_[k].kind == Node::kInput) slot[k] = nodes_[k].index;
    if (nodes_[k].kind == Node::kConst) {
      slot[k] = num_inputs_ + static_cast<std::int32_t>(p.constants_.size());
      p.constants_.push_back(constants_[nodes_[k].index]);
    }
  }
  const auto first = static_cast<std::int32_t>(num_inputs_ + p.constants_.size());
  // Early instructions (independent of the late inputs) first; both groups keep node order,
  // which is topological, and an early node never reads a late one.
  // sin(a) and cos(a) of the same a are emitted together (sin first) as one kExecSinCos pair;
  // moving either up to the other keeps the order topological (both read only a).
  std::vector<bool> emitted(nodes_.size(), false);
  const auto emit = [&](std::size_t k) {
    const Node& n = nodes_[k];
    Instruction ins;
    ins.op = n.op;
    ins.exec = static_cast<std::uint8_t>(n.op);
    ins.a = slot[n.a];
    ins.b = n.b >= 0 ? slot[n.b] : 0;
    ins.power = n.power;
    if (n.op == OpCode::kDiv && nodes_[n.b].kind == Node::kConst) {
      // Division by 2^k with 2^-k normal: kExecDivPow2 (see there).
      int e = 0;
      const double m = std::frexp(constants_[nodes_[n.b].index].nearest, &e);  // 2^k = 0.5 * 2^e
      const int pow2 = e - 1;
      if (m == 0.5 && -pow2 >= -1022 && -pow2 <= 1023) {
        ins.exec = kExecDivPow2;
        ins.other = 1023 - pow2;
      }
    }
    slot[k] = first + static_cast<std::int32_t>(p.code_.size());
    p.code_.push_back(ins);
    emitted[k] = true;
  };
  const auto partner = [&](std::size_t k) -> std::int32_t {
    const Node& n = nodes_[k];
    if (n.op != OpCode::kSin && n.op != OpCode::kCos) return -1;
    const OpCode other = n.op == OpCode::kSin ? OpCode::kCos : OpCode::kSin;
    const auto it = op_cache_.find(std::make_tuple(static_cast<int>(other), n.a, -1, 0));
    if (it == op_cache_.end() || !used[it->second] || emitted[it->second]) return -1;
    return it->second;
  };
  for (const bool pass_late : {false, true}) {
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
      if (!used[k] || emitted[k] || nodes_[k].kind != Node::kOp || late[k] != pass_late) continue;
      if (const std::int32_t q = partner(k); q >= 0) {
        const bool k_is_sin = nodes_[k].op == OpCode::kSin;
        emit(k_is_sin ? k : static_cast<std::size_t>(q));
        p.code_.back().exec = kExecSinCos;
        emit(k_is_sin ? static_cast<std::size_t>(q) : k);
        continue;
      }
      emit(k);
    }
    if (!pass_late) p.num_early_ = static_cast<int>(p.code_.size());
  }
  // Pair superinstructions: two consecutive fusable ops on the same side of num_early.
  for (std::size_t i = 0; i + 1 < p.code_.size();) {
    Instruction& x = p.code_[i];
    const Instruction& y = p.code_[i + 1];
    const int fx = expression_detail::Fusable(x.op, x.power), fy = expression_detail::Fusable(y.op, y.power);
    const bool same_side = (i + 1 < static_cast<std::size_t>(p.num_early_)) ||
                           (i >= static_cast<std::size_t>(p.num_early_));
    // Link code of instruction z reading the result in slot t (see kExecChain3), or -1.
    const auto link = [](Instruction& z, std::int32_t t) {
      const int fz = expression_detail::Fusable(z.op, z.power);
      if (z.exec == kExecSinCos || fz < 0) return -1;
      if (fz == 3) return z.a == t ? 3 : -1;
      if (z.a == t) {
        z.other = z.b;
        return fz;
      }
      if (z.b == t) {
        z.other = z.a;
        return fz == 1 ? 4 : fz;
      }
      return -1;
    };
    const std::int32_t xs = first + static_cast<std::int32_t>(i);
    const bool triple_side = i + 2 < p.code_.size() &&
                             ((i + 2 < static_cast<std::size_t>(p.num_early_)) ||
                              (i >= static_cast<std::size_t>(p.num_early_)));
    int ly = -1, lz = -1;
    if (fx >= 0 && x.exec != kExecSinCos && triple_side) {
      ly = link(p.code_[i + 1], xs);
      if (ly >= 0) lz = link(p.code_[i + 2], xs + 1);
    }
    if (x.exec == kExecSinCos) {
      i += 2;
    } else if (ly >= 0 && lz >= 0) {
      x.exec = static_cast<std::uint8_t>(kExecChain3 + 25 * fx + 5 * ly + lz);
      i += 3;
    } else if (fx >= 0 && fy >= 0 && same_side && y.exec != kExecSinCos) {
      const int f = y.a == xs ? 1 : (y.b == xs && fy != 3) ? 2 : 0;
      x.exec = static_cast<std::uint8_t>(kExecPair + 16 * f + 4 * fx + fy);
      i += 2;
    } else {
      ++i;
    }
  }
  p.late_.assign(static_cast<std::size_t>(num_inputs_), false);
  for (int i = 0; i < num_inputs_ && i < static_cast<int>(late_inputs.size()); ++i) p.late_[i] = late_inputs[i];
  for (NodeId o : outputs) p.outputs_.push_back(slot[o]);
  p.native_ = std::make_shared<NativeTier>();
  return p;
}

namespace {

template <int N>
std::optional<bounds::IMat> HessianWith(const Program& program, const bounds::IVec& box,
                                        const std::vector<bounds::Interval>& rest, int output) {
  using D1 = bounds::Dual<bounds::FastInterval, N>;
  using D2 = bounds::Dual<D1, N>;
  const int n = static_cast<int>(box.size());
  bounds::UpwardScope upward;
  std::vector<D2> in(static_cast<std::size_t>(program.num_inputs()));
  for (int i = 0; i < n; ++i) {
    const D1 xi = D1::Variable(bounds::ToFast(box[i]), i, n);
    in[i] = D2::Variable(xi, i, n);
  }
  for (std::size_t k = 0; k < rest.size(); ++k) in[n + k] = D2(D1(bounds::ToFast(rest[k])));
  std::vector<D2> out(static_cast<std::size_t>(program.num_outputs()));
  std::vector<D2> work;
  program.Eval(in.data(), out.data(), work);
  const D2& l = out[static_cast<std::size_t>(output)];
  bounds::IMat H(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const bool have = i < static_cast<int>(l.d.size()) && j < static_cast<int>(l.d[i].d.size());
      H(i, j) = have ? bounds::ToInterval(l.d[i].d[j]) : bounds::Interval(0.0);
      if (!bounds::IsFinite(H(i, j))) return std::nullopt;
    }
  return H;
}

}  // namespace

std::optional<bounds::IMat> EncloseHessian(const Program& program, const bounds::IVec& box,
                                           const std::vector<bounds::Interval>& rest, int output) {
  const int n = static_cast<int>(box.size());
  if (n == 0 || n + static_cast<int>(rest.size()) != program.num_inputs() || output < 0 ||
      output >= program.num_outputs())
    throw std::invalid_argument("EncloseHessian: the program has " + std::to_string(program.num_inputs()) +
                                " inputs and " + std::to_string(program.num_outputs()) + " outputs; got " +
                                std::to_string(n) + " + " + std::to_string(rest.size()) + " inputs, output " +
                                std::to_string(output));
  for (const Instruction& ins : program.code())
    if (ins.op == OpCode::kAbs || ins.op == OpCode::kMin || ins.op == OpCode::kMax) return std::nullopt;
  switch (n) {
    case 1: return HessianWith<1>(program, box, rest, output);
    case 2: return HessianWith<2>(program, box, rest, output);
    case 3: return HessianWith<3>(program, box, rest, output);
    case 4: return HessianWith<4>(program, box, rest, output);
    case 5: return HessianWith<5>(program, box, rest, output);
    case 6: return HessianWith<6>(program, box, rest, output);
    case 7: return HessianWith<7>(program, box, rest, output);
    case 8: return HessianWith<8>(program, box, rest, output);
    default: return HessianWith<bounds::kDynamic>(program, box, rest, output);
  }
}

}  // namespace fbv::clf
