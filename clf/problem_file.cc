#include "clf/problem_file.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <type_traits>
#include <sstream>

#include "bounds/dual.h"
#include "bounds/errors.h"
#include "clf/expression.h"
#include "clf/min_type_problem.h"
#include "clf/pwa_clf.h"
#include "clf/source_text.h"

namespace fbv::clf {

namespace {

using bounds::Interval;
using bounds::IVec;
using bounds::Mat;
using bounds::Vec;
using bounds::FastInterval;

// ---- YAML helpers ------------------------------------------------------------------------------

/// Reads YAML nodes of one file and reports errors at their marks.
class Reader {
 public:
  explicit Reader(std::string file, LoadLimits limits = {}) : file_(std::move(file)), limits_(limits) {}
  const std::string& file() const { return file_; }

  /// Throws LoadBudgetExhausted when the loading deadline has passed; `step` names what was running.
  void CheckDeadline(const char* step) const {
    if (limits_.deadline && std::chrono::steady_clock::now() > *limits_.deadline)
      throw LoadBudgetExhausted(file_ + ": time-limit: the budget ran out while loading the problem file (" + step +
                                "); nothing was certified");
  }

  SourceLocation At(const YAML::Node& node) const {
    const YAML::Mark m = node.Mark();
    SourceLocation w{file_, m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0};
    return w;
  }
  /// Where the text of a scalar starts (after the opening quote of a quoted scalar).
  SourceLocation TextAt(const YAML::Node& node) const {
    SourceLocation w = At(node);
    if (node.Tag() == "!" && w.col > 0) ++w.col;
    return w;
  }
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& message) const {
    const SourceLocation w = At(node);
    throw bounds::InputError(file_, w.line, w.col, message);
  }
  [[noreturn]] void Fail(const std::string& message) const { throw bounds::InputError(file_, 0, 0, message); }

  const YAML::Node& Scalar(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) Fail(node, what + " must be a single value (a name, number or expression string)");
    return node;
  }
  void Sequence(const YAML::Node& node, const std::string& what) const {
    if (!node.IsSequence()) Fail(node, what + " must be a list, e.g. [a, b]");
  }
  void Map(const YAML::Node& node, const std::string& what) const {
    if (!node.IsMap()) Fail(node, what + " must be a mapping of keys to values");
  }
  /// Rejects keys other than `allowed`.
  void Keys(const YAML::Node& map, const std::set<std::string>& allowed, const std::string& what) const {
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) Fail(kv.first, "keys of " + what + " must be names");
      const std::string key = kv.first.Scalar();
      if (allowed.count(key) != 0) continue;
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      Fail(kv.first, "unknown key '" + key + "' in " + what + " (expected one of: " + list + ")");
    }
  }
  /// A YAML boolean: a plain (unquoted) true/false of the YAML 1.2 core schema (true, True,
  /// TRUE, false, False, FALSE); anything else (maybe, yes, 1, "true") is an error.
  bool Bool(const YAML::Node& node, const std::string& what) const {
    Scalar(node, what);
    const std::string& v = node.Scalar();
    if (node.Tag() == "?") {
      if (v == "true" || v == "True" || v == "TRUE") return true;
      if (v == "false" || v == "False" || v == "FALSE") return false;
    }
    Fail(node, what + " must be true or false, got " + (node.Tag() == "?" ? "'" : "the string '") + v + "'");
  }
  /// Rejects, in every mapping of the document below `node`, a key that is not a plain name
  /// (a list or mapping used as a key) and a key given twice (YAML forbids it; yaml-cpp keeps
  /// both and a lookup sees only the first, so the second would be silently ignored). Also
  /// bounds the work on documents whose aliases expand to very many nodes.
  void CheckKeys(const YAML::Node& node) const {
    std::size_t visits = 0;
    CheckKeys(node, 0, visits);
  }
  /// The constant value of an expression node (a number or a constant expression of pi and the
  /// parameters).
  Constant ConstantOf(ExpressionCompiler& c, const YAML::Node& node, const std::string& what) const {
    Scalar(node, what);
    const auto id = c.Parse(node.Scalar(), TextAt(node));
    const Constant* k = c.ConstantValue(id);
    if (k == nullptr) Fail(node, what + " must be a constant (numbers, pi and parameters only)");
    return *k;
  }

 private:
  /// At most this many nodes are visited (an alias counts each time it is used).
  static constexpr std::size_t kMaxVisits = 100000;
  /// Deeper nesting is rejected (a problem file nests 4 levels; an alias may even refer to itself).
  static constexpr int kMaxDepth = 64;
  void CheckKeys(const YAML::Node& node, int depth, std::size_t& visits) const {
    if (++visits > kMaxVisits)
      Fail(node, "the document has more than " + std::to_string(kMaxVisits) + " nodes (with its aliases expanded)");
    if (depth > kMaxDepth)
      Fail(node, "lists or mappings nested more than " + std::to_string(kMaxDepth) + " levels deep");
    if (node.IsMap()) {
      std::map<std::string, YAML::Node> seen;
      for (const auto& kv : node) {
        if (!kv.first.IsScalar()) Fail(kv.first, "a key must be a name, not a list or mapping");
        const auto [it, fresh] = seen.emplace(kv.first.Scalar(), kv.first);
        if (!fresh) {
          const SourceLocation first = At(it->second);
          Fail(kv.first, "duplicate key '" + kv.first.Scalar() + "' (first given at line " +
                             std::to_string(first.line) + ", column " + std::to_string(first.col) + ")");
        }
        CheckKeys(kv.second, depth + 1, visits);
      }
    } else if (node.IsSequence()) {
      for (const auto& item : node) CheckKeys(item, depth + 1, visits);
    }
  }

  std::string file_;
  LoadLimits limits_;
};

std::string Join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

// ---- the parts of a problem file ---------------------------------------------------------------

/// Everything about the system: names, U, parameters, f compiled over (x, u), defaults.
struct FileSystem {
  std::string name, file, text;  // text: human-readable summary for description()
  std::vector<std::string> state, input;
  std::vector<std::pair<std::string, Constant>> parameters;
  std::vector<Interval> input_box;
  bounds::ProblemDefaults defaults;
  std::optional<Interval> ehat, qhat;  // defaults.ehat, defaults.qhat (enclosures of what was written)
  Program f;  // inputs (x, u), outputs f_1..f_n
  bool control_affine = false;
  int n() const { return static_cast<int>(state.size()); }
  int m() const { return static_cast<int>(input.size()); }
};

template <typename T>
std::vector<T>& Work() {
  thread_local std::vector<T> work;
  return work;
}

/// Calls f(std::integral_constant<int, N>{}) with the smallest fixed gradient size N >= n of
/// {1, ..., 6, 8}, or N = bounds::kDynamic for n > 8. Fixed-size duals keep their gradient in a
/// std::array, so a program evaluated over them allocates nothing; a gradient of size N > n has
/// zero components beyond n (seeded variables are 0, ..., n - 1).
template <typename F>
decltype(auto) WithGradientSize(int n, F&& f) {
  switch (n) {
    case 1: return f(std::integral_constant<int, 1>{});
    case 2: return f(std::integral_constant<int, 2>{});
    case 3: return f(std::integral_constant<int, 3>{});
    case 4: return f(std::integral_constant<int, 4>{});
    case 5: return f(std::integral_constant<int, 5>{});
    case 6: return f(std::integral_constant<int, 6>{});
    case 7:
    case 8: return f(std::integral_constant<int, 8>{});
    default: return f(std::integral_constant<int, bounds::kDynamic>{});
  }
}

/// A thread-local buffer of `size` values of T (reused across calls; no allocation once grown).
template <typename T, int kTag = 0>
T* Buffer(std::size_t size) {
  thread_local std::vector<T> buf;
  if (buf.size() < size) buf.resize(size);
  return buf.data();
}

/// The bounds::Problem members about the system, shared by the three CLF kinds.
template <typename Base>
class FileDynamics : public Base, public bounds::ControlAffine, public FileDisturbanceDefaults {
 public:
  explicit FileDynamics(FileSystem sys, std::string clf_text)
      : sys_(std::move(sys)), clf_text_(std::move(clf_text)) {}
  std::optional<Interval> default_ehat() const override { return sys_.ehat; }
  std::optional<Interval> default_qhat() const override { return sys_.qhat; }

  std::string name() const override { return sys_.name; }
  std::string description() const override { return sys_.text + "\n" + clf_text_; }
  int n() const override { return sys_.n(); }
  int m() const override { return sys_.m(); }
  const std::vector<Interval>& input_box() const override { return sys_.input_box; }
  /// ControlAffine when f is affine in u (detected structurally).
  bool Provided(const bounds::ControlAffine*) const override { return sys_.control_affine; }
  bounds::ProblemDefaults defaults() const override { return sys_.defaults; }

  Vec F(const Vec& x, const Vec& u) const override {
    const int n = sys_.n(), m = sys_.m();
    thread_local std::vector<double> in;
    in.resize(static_cast<std::size_t>(n + m));
    for (int i = 0; i < n; ++i) in[i] = x[i];
    for (int j = 0; j < m; ++j) in[n + j] = u[j];
    Vec out(n);
    sys_.f.Eval(in.data(), out.data(), Work<double>());
    return out;
  }
  IVec F(const IVec& x, const IVec& u) const override {
    const int n = sys_.n(), m = sys_.m();
    IVec out(n);
    bounds::UpwardScope upward;
    thread_local std::vector<FastInterval> in, res;
    in.resize(static_cast<std::size_t>(n + m));
    res.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) in[i] = bounds::ToFast(x[i]);
    for (int j = 0; j < m; ++j) in[n + j] = bounds::ToFast(u[j]);
    sys_.f.Eval(in.data(), res.data(), Work<FastInterval>());
    for (int i = 0; i < n; ++i) out[i] = bounds::ToInterval(res[i]);
    return out;
  }
  bounds::IMat JacobianFx(const IVec& x, const IVec& u) const override {
    const int n = sys_.n(), m = sys_.m();
    bounds::IMat J = bounds::IMat::Constant(n, n, Interval(0.0));
    bounds::UpwardScope upward;
    WithGradientSize(n, [&](auto size) {
      using D = bounds::Dual<FastInterval, decltype(size)::value>;
      D* in = Buffer<D>(static_cast<std::size_t>(n + m));
      D* res = Buffer<D, 1>(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) in[i] = D::Variable(bounds::ToFast(x[i]), i, n);
      for (int j = 0; j < m; ++j) in[n + j] = D(bounds::ToFast(u[j]));
      sys_.f.Eval(in, res, Work<D>());
      for (int k = 0; k < n; ++k)
        for (int i = 0; i < static_cast<int>(res[k].d.size()) && i < n; ++i) J(k, i) = bounds::ToInterval(res[k].d[i]);
    });
    return J;
  }
  Mat InputMatrix(const Vec& x) const override {
    const int n = sys_.n(), m = sys_.m();
    Mat G = Mat::Zero(n, m);
    WithGradientSize(m, [&](auto size) {
      using D = bounds::Dual<double, decltype(size)::value>;
      D* in = Buffer<D>(static_cast<std::size_t>(n + m));
      D* res = Buffer<D, 1>(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) in[i] = D(x[i]);
      for (int j = 0; j < m; ++j) in[n + j] = D::Variable(0.0, j, m);
      sys_.f.Eval(in, res, Work<D>());
      for (int k = 0; k < n; ++k)
        for (int j = 0; j < static_cast<int>(res[k].d.size()) && j < m; ++j) G(k, j) = res[k].d[j];
    });
    return G;
  }

 protected:
  FileSystem sys_;
  std::string clf_text_;
};

/// clf: {expression: ...}: L(x) given directly.
class ExpressionClfProblem final : public FileDynamics<bounds::Problem> {
 public:
  ExpressionClfProblem(FileSystem sys, std::string clf_text, Program L)
      : FileDynamics(std::move(sys), std::move(clf_text)), L_(std::move(L)) {}

  bounds::ClfPoint EvalL(const Vec& x) const override {
    const int n = sys_.n();
    bounds::ClfPoint r;
    Vec g = Vec::Zero(n);
    WithGradientSize(n, [&](auto size) {
      using D = bounds::Dual<double, decltype(size)::value>;
      D* in = Buffer<D>(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) in[i] = D::Variable(x[i], i, n);
      D out;
      L_.Eval(in, &out, Work<D>());
      r.value = out.v;
      for (int i = 0; i < static_cast<int>(out.d.size()) && i < n; ++i) g[i] = out.d[i];
    });
    r.active_gradients.push_back(g);
    return r;
  }
  double L(const Vec& x) const override {
    double out = 0.0;
    L_.Eval(x.data(), &out, Work<double>());
    return out;
  }
  Interval EncloseL(const IVec& box) const override {
    bounds::UpwardScope upward;
    thread_local std::vector<FastInterval> in;
    in.resize(static_cast<std::size_t>(box.size()));
    for (int i = 0; i < box.size(); ++i) in[i] = bounds::ToFast(box[i]);
    FastInterval out;
    L_.Eval(in.data(), &out, Work<FastInterval>());
    return bounds::ToInterval(out);
  }
  std::vector<IVec> EncloseGradients(const IVec& box) const override {
    const int n = sys_.n();
    IVec g = IVec::Constant(n, Interval(0.0));
    bounds::UpwardScope upward;
    WithGradientSize(n, [&](auto size) {
      using D = bounds::Dual<FastInterval, decltype(size)::value>;
      D* in = Buffer<D>(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) in[i] = D::Variable(bounds::ToFast(box[i]), i, n);
      D out;
      L_.Eval(in, &out, Work<D>());
      for (int i = 0; i < static_cast<int>(out.d.size()) && i < n; ++i) g[i] = bounds::ToInterval(out.d[i]);
    });
    return {g};
  }

 private:
  Program L_;  // inputs x
};

/// clf: {expression: ..., let: {rho: sqrt(x1^2 + x2^2), ...}} where some `let` names are Euclidean
/// norms of state coordinates (norm-type CLFs such as examples/ni.yaml). Values come from L(x) as
/// written; gradients from H(x, rho) (the same expression with every norm let name an input) by
/// Clarke's chain rule: the Clarke gradient of L at x lies in the convex hull of
/// d_x H + sum_j d_rho_j H * zeta_j over zeta_j in the Clarke gradient of rho_j, which is x_J / rho_j
/// away from 0 and the unit ball at 0; its box enclosure is (x_i / rho_j) /\ [-1, 1] per
/// coordinate. So the gradient boxes stay finite where sqrt's own derivative is unbounded.
class NormClfProblem final : public FileDynamics<bounds::Problem> {
 public:
  NormClfProblem(FileSystem sys, std::string clf_text, Program L, Program H, std::vector<std::vector<int>> norms)
      : FileDynamics(std::move(sys), std::move(clf_text)), L_(std::move(L)), H_(std::move(H)),
        norms_(std::move(norms)) {}

  double L(const Vec& x) const override {
    double out = 0.0;
    L_.Eval(x.data(), &out, Work<double>());
    return out;
  }
  bounds::ClfPoint EvalL(const Vec& x) const override {
    const int n = sys_.n(), k = static_cast<int>(norms_.size());
    bounds::ClfPoint r;
    r.value = L(x);
    std::vector<double> rho(static_cast<std::size_t>(k));
    bool at_kink = false;
    for (int j = 0; j < k; ++j) {
      double q = 0.0;
      for (int i : norms_[j]) q += x[i] * x[i];
      rho[j] = std::sqrt(q);
      at_kink = at_kink || rho[j] == 0.0;
    }
    // d_x H and d_rho H at (x, rho(x)).
    Vec dx = Vec::Zero(n);
    std::vector<double> drho(static_cast<std::size_t>(k), 0.0);
    WithGradientSize(n + k, [&](auto size) {
      using D = bounds::Dual<double, decltype(size)::value>;
      D* in = Buffer<D>(static_cast<std::size_t>(n + k));
      for (int i = 0; i < n; ++i) in[i] = D::Variable(x[i], i, n + k);
      for (int j = 0; j < k; ++j) in[n + j] = D::Variable(rho[j], n + j, n + k);
      D out;
      H_.Eval(in, &out, Work<D>());
      for (int i = 0; i < n && i < static_cast<int>(out.d.size()); ++i) dx[i] = out.d[i];
      for (int j = 0; j < k && n + j < static_cast<int>(out.d.size()); ++j) drho[j] = out.d[n + j];
    });
    // Away from the kinks one gradient; at rho_j = 0 representative unit directions of the
    // coordinates of rho_j (16 angles in a plane, +-e_i otherwise): candidates only (double).
    std::vector<std::vector<double>> dirs;  // per representative: one weight per coordinate slot
    const auto gradient = [&](int rep) {
      Vec g = dx;
      for (int j = 0; j < k; ++j) {
        const auto& J = norms_[j];
        for (std::size_t t = 0; t < J.size(); ++t) {
          double z;
          if (rho[j] > 0.0) {
            z = x[J[t]] / rho[j];
          } else if (J.size() == 2) {
            const double a = rep * (M_PI / 8.0);
            z = t == 0 ? std::cos(a) : std::sin(a);
          } else {
            z = (rep / 2) % static_cast<int>(J.size()) == static_cast<int>(t) ? (rep % 2 ? -1.0 : 1.0) : 0.0;
          }
          g[J[t]] += drho[j] * z;
        }
      }
      return g;
    };
    if (!at_kink) {
      r.active_gradients.push_back(gradient(0));
      return r;
    }
    int reps = 16;
    for (const auto& J : norms_) reps = std::max(reps, 2 * static_cast<int>(J.size()));
    for (int rep = 0; rep < reps; ++rep) r.active_gradients.push_back(gradient(rep));
    return r;
  }
  Interval EncloseL(const IVec& box) const override {
    bounds::UpwardScope upward;
    thread_local std::vector<FastInterval> in;
    in.resize(static_cast<std::size_t>(box.size()));
    for (int i = 0; i < box.size(); ++i) in[i] = bounds::ToFast(box[i]);
    FastInterval out;
    L_.Eval(in.data(), &out, Work<FastInterval>());
    return bounds::ToInterval(out);
  }
  std::vector<IVec> EncloseGradients(const IVec& box) const override {
    const int n = sys_.n(), k = static_cast<int>(norms_.size());
    std::vector<Interval> rho(static_cast<std::size_t>(k), Interval(0.0));
    for (int j = 0; j < k; ++j) {
      Interval q(0.0);
      for (int i : norms_[j]) q += bounds::Square(box[i]);
      rho[j] = boost::numeric::sqrt(q);
    }
    IVec dx = IVec::Constant(n, Interval(0.0));
    std::vector<Interval> drho(static_cast<std::size_t>(k), Interval(0.0));
    {
      bounds::UpwardScope upward;
      WithGradientSize(n + k, [&](auto size) {
        using D = bounds::Dual<FastInterval, decltype(size)::value>;
        D* in = Buffer<D>(static_cast<std::size_t>(n + k));
        for (int i = 0; i < n; ++i) in[i] = D::Variable(bounds::ToFast(box[i]), i, n + k);
        for (int j = 0; j < k; ++j) in[n + j] = D::Variable(bounds::ToFast(rho[j]), n + j, n + k);
        D out;
        H_.Eval(in, &out, Work<D>());
        for (int i = 0; i < n && i < static_cast<int>(out.d.size()); ++i) dx[i] = bounds::ToInterval(out.d[i]);
        for (int j = 0; j < k && n + j < static_cast<int>(out.d.size()); ++j) drho[j] = bounds::ToInterval(out.d[n + j]);
      });
    }
    const Interval unit(-1.0, 1.0);
    IVec g = dx;
    for (int j = 0; j < k; ++j)
      for (int i : norms_[j]) {
        Interval z = unit;
        if (rho[j].lower() > 0.0) {
          bool empty = false;
          z = boost::numeric::intersect(box[i] / rho[j], unit);
          empty = boost::numeric::empty(z);
          if (empty) z = unit;
        }
        g[i] += drho[j] * z;
      }
    return {g};
  }

 private:
  Program L_;  // inputs x
  Program H_;  // inputs (x, rho_1, ..., rho_k)
  std::vector<std::vector<int>> norms_;  // the state coordinates of each rho_j
};

/// The state coordinates J (ascending in the order written) when `prog`, one output over inputs
/// that are the state, computes sqrt(sum over i in J of x_i^2) of distinct coordinates (x_i^2 or
/// x_i*x_i); nullopt otherwise.
std::optional<std::vector<int>> NormCoordinates(const Program& prog) {
  if (prog.num_outputs() != 1) return std::nullopt;
  const int first = prog.num_inputs() + static_cast<int>(prog.constants().size());
  const auto& code = prog.code();
  const auto instruction = [&](int slot) -> const Instruction* {
    const int i = slot - first;
    return i >= 0 && i < static_cast<int>(code.size()) ? &code[static_cast<std::size_t>(i)] : nullptr;
  };
  const Instruction* root = instruction(prog.outputs()[0]);
  if (root == nullptr || root->op != OpCode::kSqrt) return std::nullopt;
  std::vector<int> J;
  bool ok = true;
  const auto collect = [&](auto&& self, int slot, int depth) -> void {
    const Instruction* ins = instruction(slot);
    if (ins == nullptr || depth > 64) {
      ok = false;
      return;
    }
    if (ins->op == OpCode::kAdd) {
      self(self, ins->a, depth + 1);
      self(self, ins->b, depth + 1);
    } else if ((ins->op == OpCode::kPow && ins->power == 2) || (ins->op == OpCode::kMul && ins->a == ins->b)) {
      if (ins->a < 0 || ins->a >= prog.num_inputs()) ok = false;
      else J.push_back(ins->a);
    } else {
      ok = false;
    }
  };
  collect(collect, root->a, 0);
  if (!ok || J.empty()) return std::nullopt;
  std::vector<int> sorted = J;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return std::nullopt;
  return J;
}

/// Per-thread memo for Program::EvalLate: the slots of the last evaluation of one problem's
/// program and its early inputs (x), so that G(x; lambda) for a new lambda at the same x only
/// runs the lambda-dependent instructions.
template <typename T>
struct LateCache {
  std::uint64_t owner = 0;
  std::vector<double> key;
  std::vector<T> work;
  /// True if the memo belongs to `owner` and its key equals `key` bit for bit; else resets it.
  bool Hit(std::uint64_t id, const std::vector<double>& k) { return Hit(id, k.data(), k.size()); }
  /// As above for the key k[0, size).
  bool Hit(std::uint64_t id, const double* k, std::size_t size) {
    if (owner == id && key.size() == size) {
      // Bitwise equality, inline (a libc memcmp call costs as much as the late instructions).
      std::uint64_t diff = 0;
      for (std::size_t i = 0; i < size; ++i) diff |= std::bit_cast<std::uint64_t>(key[i]) ^ std::bit_cast<std::uint64_t>(k[i]);
      if (diff == 0) return true;
    }
    owner = id;
    key.assign(k, k + size);
    return false;
  }
};

std::uint64_t NextProblemId() {
  static std::atomic<std::uint64_t> next{1};
  return next++;
}

/// clf: {min_over: ..., expression: G}: L(x) = min over lambda of G(x; lambda).
class MinClfProblem final : public FileDynamics<MinTypeProblem> {
 public:
  /// `range` and `inner_range`: the outward and the inward enclosure of the file's real range.
  MinClfProblem(FileSystem sys, std::string clf_text, Program G, Interval range, Interval inner_range,
                bool periodic)
      : FileDynamics(std::move(sys), std::move(clf_text)), G_(std::move(G)), range_(range),
        inner_range_(inner_range), periodic_(periodic) {}

  Interval lambda_range() const override { return range_; }
  Interval lambda_inner_range() const override { return inner_range_; }
  bool lambda_periodic() const override { return periodic_; }

  double EvalG(const Vec& x, double lambda) const override {
    const int n = sys_.n();
    thread_local LateCache<double> cache;
    constexpr int kStack = 16;
    double stack[kStack];
    double* in = n + 1 <= kStack ? stack : Buffer<double>(static_cast<std::size_t>(n + 1));
    for (int i = 0; i < n; ++i) in[i] = x[i];
    in[n] = lambda;
    const bool hit = cache.Hit(id_, in, static_cast<std::size_t>(n));
    double out = 0.0;
    if (hit) {
      G_.EvalLate(in, &out, cache.work);
    } else {
      G_.Eval(in, &out, cache.work);
    }
    return out;
  }
  Vec EvalGradXG(const Vec& x, double lambda) const override {
    const int n = sys_.n();
    Vec g = Vec::Zero(n);
    WithGradientSize(n, [&](auto size) {
      using D = bounds::Dual<double, decltype(size)::value>;
      D* in = Buffer<D>(static_cast<std::size_t>(n + 1));
      for (int i = 0; i < n; ++i) in[i] = D::Variable(x[i], i, n);
      in[n] = D(lambda);
      D out;
      G_.Eval(in, &out, Work<D>());
      for (int i = 0; i < static_cast<int>(out.d.size()) && i < n; ++i) g[i] = out.d[i];
    });
    return g;
  }
  double EvalDGDLambda(const Vec& x, double lambda) const override {
    // x is constant here, so the instructions that do not depend on lambda (zero derivative)
    // are the same for every lambda at this x: memoised like EvalG.
    using D1 = bounds::Dual<double, 1>;
    const int n = sys_.n();
    thread_local std::vector<D1> in;
    thread_local std::vector<double> key;
    thread_local LateCache<D1> cache;
    in.resize(static_cast<std::size_t>(n + 1));
    key.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      in[i] = D1(x[i]);
      key[i] = x[i];
    }
    in[n] = D1::Variable(lambda, 0);
    D1 out;
    if (cache.Hit(id_, key)) {
      G_.EvalLate(in.data(), &out, cache.work);
    } else {
      G_.Eval(in.data(), &out, cache.work);
    }
    return out.d[0];
  }
  Interval EncloseG(const IVec& box, const Interval& lambda) const override {
    const int n = sys_.n();
    bounds::UpwardScope upward;
    thread_local std::vector<FastInterval> in;
    thread_local std::vector<double> key;
    thread_local LateCache<FastInterval> cache;
    in.resize(static_cast<std::size_t>(n + 1));
    key.resize(static_cast<std::size_t>(2 * n));
    for (int i = 0; i < n; ++i) {
      in[i] = bounds::ToFast(box[i]);
      key[2 * i] = box[i].lower();
      key[2 * i + 1] = box[i].upper();
    }
    in[n] = bounds::ToFast(lambda);
    FastInterval out;
    if (cache.Hit(id_, key)) {
      G_.EvalLate(in.data(), &out, cache.work);
    } else {
      G_.Eval(in.data(), &out, cache.work);
    }
    return bounds::ToInterval(out);
  }
  IVec EncloseGradXG(const IVec& box, const Interval& lambda) const override {
    const int n = sys_.n();
    IVec g = IVec::Constant(n, Interval(0.0));
    bounds::UpwardScope upward;
    WithGradientSize(n, [&](auto size) {
      using D = bounds::Dual<FastInterval, decltype(size)::value>;
      D* in = Buffer<D>(static_cast<std::size_t>(n + 1));
      for (int i = 0; i < n; ++i) in[i] = D::Variable(bounds::ToFast(box[i]), i, n);
      in[n] = D(bounds::ToFast(lambda));
      D out;
      G_.Eval(in, &out, Work<D>());
      for (int i = 0; i < static_cast<int>(out.d.size()) && i < n; ++i) g[i] = bounds::ToInterval(out.d[i]);
    });
    return g;
  }
  Interval EncloseDGDLambda(const IVec& box, const Interval& lambda) const override {
    using D1 = bounds::Dual<FastInterval, 1>;
    const int n = sys_.n();
    bounds::UpwardScope upward;
    thread_local std::vector<D1> in;
    thread_local std::vector<double> key;
    thread_local LateCache<D1> cache;
    in.resize(static_cast<std::size_t>(n + 1));
    key.resize(static_cast<std::size_t>(2 * n));
    for (int i = 0; i < n; ++i) {
      in[i] = D1(bounds::ToFast(box[i]));
      key[2 * i] = box[i].lower();
      key[2 * i + 1] = box[i].upper();
    }
    in[n] = D1::Variable(bounds::ToFast(lambda), 0);
    D1 out;
    if (cache.Hit(id_, key)) {
      G_.EvalLate(in.data(), &out, cache.work);
    } else {
      G_.Eval(in.data(), &out, cache.work);
    }
    return bounds::ToInterval(out.d[0]);
  }

 private:
  Program G_;  // inputs (x, lambda); lambda is a late input
  Interval range_;        // [down(a), up(b)]: lower bounds of the minimum cover it
  Interval inner_range_;  // [up(a), down(b)]: upper bounds only at its points
  bool periodic_;
  std::uint64_t id_ = NextProblemId();
};

/// clf: {piecewise_affine: mesh.txt}.
class PwaClfProblem final : public FileDynamics<bounds::Problem> {
 public:
  PwaClfProblem(FileSystem sys, std::string clf_text, PwaClf L)
      : FileDynamics(std::move(sys), std::move(clf_text)), L_(std::move(L)) {}
  bounds::ClfPoint EvalL(const Vec& x) const override { return L_.Eval(x); }
  Interval EncloseL(const IVec& box) const override { return L_.Enclose(box); }
  std::vector<IVec> EncloseGradients(const IVec& box) const override { return L_.EncloseGradients(box); }

 private:
  PwaClf L_;
};

// ---- loading -----------------------------------------------------------------------------------

std::string FormatConstant(const Constant& c) {
  std::ostringstream s;
  s.precision(17);
  s << c.nearest;
  return s.str();
}

/// The inward enclosure of a real interval [lo, hi] with constant ends: [up(lo), down(hi)].
struct InwardBox {
  Interval box{0.0};
  bool valid = false;
};
InwardBox InwardInputInterval(const Constant& lo, const Constant& hi) {
  InwardBox r;
  const double a = lo.enclosure.upper(), b = hi.enclosure.lower();
  if (!(a <= b)) return r;
  r.box = Interval(a, b);
  r.valid = true;
  return r;
}

/// Interval Cholesky factorisation of a symmetric interval matrix A = P P^T: nullopt when every
/// pivot's enclosure is > 0, which proves every symmetric matrix in A positive definite (the
/// factorisation of each one runs inside these enclosures, and a positive pivot at every step is
/// Sylvester's criterion); else the row whose pivot may be <= 0.
std::optional<int> IntervalCholeskyFails(const std::vector<std::vector<Interval>>& A) {
  const int n = static_cast<int>(A.size());
  std::vector<std::vector<Interval>> G(static_cast<std::size_t>(n), std::vector<Interval>(static_cast<std::size_t>(n), Interval(0.0)));
  for (int j = 0; j < n; ++j) {
    Interval d = A[j][j];
    for (int k = 0; k < j; ++k) d -= bounds::Square(G[j][k]);
    if (!(bounds::IsFinite(d) && d.lower() > 0.0)) return j;
    G[j][j] = boost::numeric::sqrt(d);
    for (int i = j + 1; i < n; ++i) {
      Interval v = A[i][j];
      for (int k = 0; k < j; ++k) v -= G[i][k] * G[j][k];
      G[i][j] = v / G[j][j];
    }
  }
  return std::nullopt;
}

/// Declares the state (and optionally input / lambda) names and the parameters in a compiler.
void DeclareNames(ExpressionCompiler& c, const Reader& r, const YAML::Node& state,
                  const YAML::Node* input, const FileSystem& sys, const YAML::Node& params) {
  for (std::size_t i = 0; i < state.size(); ++i) c.DeclareInput(sys.state[i], r.At(state[i]));
  if (input != nullptr)
    for (std::size_t j = 0; j < input->size(); ++j) c.DeclareInput(sys.input[j], r.At((*input)[j]));
  if (!params) return;
  std::size_t k = 0;
  for (const auto& kv : params) {
    c.DefineConstant(sys.parameters[k].first, sys.parameters[k].second, r.At(kv.first));
    ++k;
  }
}

std::vector<std::string> ReadNames(const Reader& r, const YAML::Node& node, const std::string& what) {
  r.Sequence(node, what);
  std::vector<std::string> names;
  for (const auto& item : node) names.push_back(r.Scalar(item, "each entry of " + what).Scalar());
  return names;
}

/// Rejects a CLF that is not positive definite: L(0) must be 0 (its enclosure at the point 0
/// must contain 0) and L must be > 0 at sampled nonzero states of the ball of radius S.
void CheckPositiveDefinite(const bounds::Problem& p, const Reader& r, const YAML::Node& where) {
  const int n = p.n();
  const Interval L0 = p.EncloseL(IVec::Constant(n, Interval(0.0)));
  if (!bounds::IsFinite(L0))
    r.Fail(where, "the CLF is undefined at the origin (its enclosure at x = 0 is not finite)");
  if (!(L0.lower() <= 0.0 && 0.0 <= L0.upper())) {
    std::ostringstream s;
    s.precision(15);
    s << "the CLF is not positive definite: L(0) = " << bounds::Mid(L0) << " != 0";
    r.Fail(where, s.str());
  }
  const double S = p.defaults().S;
  std::mt19937_64 rng(20260514);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Vec> samples;
  for (int i = 0; i < n; ++i)
    for (double scale : {1.0, -1.0, 1e-3, -1e-3, 0.5, -0.5}) samples.push_back(Vec::Unit(n, i) * (scale * S));
  for (int k = 0; k < 400; ++k) {
    Vec g(n);
    for (int i = 0; i < n; ++i) g[i] = normal(rng);
    const double norm = g.norm();
    if (!(norm > 0.0)) continue;
    const double radius = S * std::pow(uniform(rng), 1.0 / n);
    samples.push_back(g * (std::max(radius, 1e-3 * S) / norm));
  }
  for (const Vec& x : samples) {
    r.CheckDeadline("in the positive-definiteness check of the CLF");
    const double v = p.L(x);
    if (v > 0.0) continue;
    std::ostringstream s;
    s.precision(6);
    s << "the CLF is not positive definite: L(x) = " << v << (std::isnan(v) ? " (undefined)" : " <= 0")
      << " at x = (";
    for (int i = 0; i < n; ++i) s << (i ? ", " : "") << x[i];
    s << "), |x| = " << x.norm() << " <= S = " << S;
    r.Fail(where, s.str());
  }
}

std::unique_ptr<bounds::Problem> Load(const YAML::Node& root, const std::string& path, const LoadLimits& limits) {
  const Reader r(path, limits);
  r.CheckDeadline("reading the YAML");
  r.CheckKeys(root);
  if (!root.IsMap()) {
    if (!root || root.IsNull()) r.Fail("empty problem file");
    r.Fail(root, "a problem file must be a mapping (name:, state:, input:, ...)");
  }
  r.Keys(root, {"name", "description", "state", "input", "input_box", "parameters", "dynamics", "clf", "defaults"},
         "the problem file");
  if (root["description"]) r.Scalar(root["description"], "description");
  const auto require = [&](const char* key) {
    const YAML::Node node = root[key];
    if (!node) r.Fail(root, std::string("missing key '") + key + "'");
    return node;
  };

  FileSystem sys;
  sys.file = path;
  sys.name = root["name"] ? r.Scalar(root["name"], "name").Scalar()
                          : std::filesystem::path(path).stem().string();
  const YAML::Node state = require("state"), input = require("input");
  sys.state = ReadNames(r, state, "state");
  sys.input = ReadNames(r, input, "input");
  if (sys.state.empty()) r.Fail(state, "the state must have at least one component");
  if (sys.input.empty()) r.Fail(input, "the input must have at least one component");

  // Parameters: constants of earlier parameters and pi, in file order.
  const YAML::Node params = root["parameters"];
  {
    ExpressionCompiler pc;
    if (params) {
      r.Map(params, "parameters");
      for (const auto& kv : params) {
        const std::string pname = r.Scalar(kv.first, "a parameter name").Scalar();
        const Constant value = r.ConstantOf(pc, kv.second, "parameter '" + pname + "'");
        pc.DefineConstant(pname, value, r.At(kv.first));
        sys.parameters.emplace_back(pname, value);
      }
    }
  }

  // Input box: one [lower, upper] per input, constant ends, lower <= upper, exactly representable.
  const YAML::Node ubox = root["input_box"];
  if (!ubox) {
    r.Fail(root, "missing key 'input_box': the input set U must be a box, one [lower, upper] per input");
  }
  if (!ubox.IsSequence())
    r.Fail(ubox, "the input set must be a box: input_box is a list of [lower, upper], one per input");
  if (ubox.size() != sys.input.size())
    r.Fail(ubox, "input_box has " + std::to_string(ubox.size()) + " intervals but there are " +
                     std::to_string(sys.input.size()) + " inputs");
  {
    ExpressionCompiler bc;
    for (std::size_t k = 0; k < sys.parameters.size(); ++k)
      bc.DefineConstant(sys.parameters[k].first, sys.parameters[k].second, {});
    for (const auto& item : ubox) {
      if (!item.IsSequence() || item.size() != 2)
        r.Fail(item, "the input set must be a box: each entry of input_box must be [lower, upper]");
      const Constant lo = r.ConstantOf(bc, item[0], "an input bound");
      const Constant hi = r.ConstantOf(bc, item[1], "an input bound");
      if (!(lo.nearest <= hi.nearest))
        r.Fail(item, "empty input interval [" + FormatConstant(lo) + ", " + FormatConstant(hi) + "]");
      // Ends that are not doubles (0.1, pi) are enclosed inward: the box used is inside the
      // real U, so no input outside U is ever assumed available.
      const InwardBox inner = InwardInputInterval(lo, hi);
      if (!inner.valid)
        r.Fail(item, "input interval [" + FormatConstant(lo) + ", " + FormatConstant(hi) +
                         "] is narrower than the spacing of doubles; give it distinct ends");
      sys.input_box.push_back(inner.box);
    }
  }

  // Dynamics f(x, u).
  const YAML::Node dyn = require("dynamics");
  r.Sequence(dyn, "dynamics");
  if (dyn.size() != sys.state.size())
    r.Fail(dyn, "dynamics has " + std::to_string(dyn.size()) + " components but the state has " +
                    std::to_string(sys.state.size()));
  {
    ExpressionCompiler fc;
    DeclareNames(fc, r, state, &input, sys, params);
    std::vector<ExpressionCompiler::NodeId> outs;
    for (const auto& item : dyn) {
      outs.push_back(fc.Parse(r.Scalar(item, "each component of dynamics").Scalar(), r.TextAt(item)));
      r.CheckDeadline("parsing the dynamics");
    }
    sys.f = fc.Compile(outs);
    r.CheckDeadline("compiling the dynamics");
    std::vector<bool> umask(sys.state.size() + sys.input.size(), false);
    for (std::size_t j = 0; j < sys.input.size(); ++j) umask[sys.state.size() + j] = true;
    const std::vector<int> deg = sys.f.DegreeIn(umask);
    sys.control_affine = std::all_of(deg.begin(), deg.end(), [](int d) { return d <= 1; });
  }

  // Defaults.
  if (const YAML::Node d = root["defaults"]) {
    r.Map(d, "defaults");
    r.Keys(d, {"S", "s", "delta", "r", "alpha", "ehat", "qhat"}, "defaults");
    ExpressionCompiler dc;
    for (const auto& [pname, value] : sys.parameters) dc.DefineConstant(pname, value, {});
    const std::pair<const char*, double*> fields[] = {{"S", &sys.defaults.S}, {"s", &sys.defaults.s},
                                                      {"delta", &sys.defaults.delta}, {"r", &sys.defaults.r},
                                                      {"alpha", &sys.defaults.alpha}};
    for (const auto& [key, dst] : fields) {
      if (!d[key]) continue;
      const Constant c = r.ConstantOf(dc, d[key], std::string("defaults.") + key);
      if (!(c.nearest > 0.0)) r.Fail(d[key], std::string("defaults.") + key + " must be positive");
      *dst = c.nearest;
    }
    if (!(sys.defaults.s < sys.defaults.S))
      r.Fail(d, "defaults: the target radius s must be smaller than the starting radius S");
    // The a-priori disturbance bounds (docs/theory.md 2.4): shat = s - ehat - qhat must stay > 0.
    for (const auto& [key, dst] : {std::pair<const char*, std::optional<Interval>*>{"ehat", &sys.ehat},
                                   std::pair<const char*, std::optional<Interval>*>{"qhat", &sys.qhat}}) {
      if (!d[key]) continue;
      const Constant c = r.ConstantOf(dc, d[key], std::string("defaults.") + key);
      if (!(c.enclosure.lower() > 0.0)) r.Fail(d[key], std::string("defaults.") + key + " must be positive");
      *dst = c.enclosure;
    }
    const Interval e = sys.ehat ? *sys.ehat : Interval(sys.defaults.s) / Interval(8.0);
    const Interval q = sys.qhat ? *sys.qhat : Interval(sys.defaults.s) / Interval(8.0);
    if ((sys.ehat || sys.qhat) && !((Interval(sys.defaults.s) - e - q).lower() > 0.0))
      r.Fail(d, "defaults: ehat + qhat must be smaller than the target radius s (shat = s - ehat - qhat > 0, "
                "docs/theory.md 2.4)");
  }

  // Human-readable summary.
  {
    std::ostringstream s;
    s << "x = (" << Join(sys.state, ", ") << "), u = (" << Join(sys.input, ", ") << ") in U = ";
    for (std::size_t j = 0; j < sys.input_box.size(); ++j)
      s << (j ? " x " : "") << "[" << sys.input_box[j].lower() << ", " << sys.input_box[j].upper() << "]";
    for (std::size_t i = 0; i < sys.state.size(); ++i) s << "\n" << sys.state[i] << "' = " << dyn[i].Scalar();
    if (!sys.parameters.empty()) {
      s << "\nparameters:";
      for (const auto& [pname, value] : sys.parameters) s << " " << pname << " = " << FormatConstant(value);
    }
    s << "\n(problem file " << path << (sys.control_affine ? "; control-affine)" : "; not control-affine)");
    sys.text = s.str();
  }

  // CLF.
  const YAML::Node clf = require("clf");
  r.Map(clf, "clf");
  r.Keys(clf, {"expression", "min_over", "let", "piecewise_affine", "quadratic"}, "clf");
  std::unique_ptr<bounds::Problem> problem;
  if (const YAML::Node quad = clf["quadratic"]) {
    if (clf["expression"] || clf["min_over"] || clf["let"] || clf["piecewise_affine"])
      r.Fail(quad, "clf: quadratic cannot be combined with expression, min_over, let or piecewise_affine");
    const int n = sys.n();
    if (!quad.IsSequence() || static_cast<int>(quad.size()) != n)
      r.Fail(quad, "clf.quadratic must be the n x n matrix P of L(x) = x^T P x as a list of " +
                       std::to_string(n) + " rows, e.g. [[2, 1], [1, 2]]");
    ExpressionCompiler pc;
    for (const auto& [pname, value] : sys.parameters) pc.DefineConstant(pname, value, {});
    std::vector<std::vector<Constant>> P(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const YAML::Node row = quad[static_cast<std::size_t>(i)];
      if (!row.IsSequence() || static_cast<int>(row.size()) != n)
        r.Fail(row, "row " + std::to_string(i + 1) + " of clf.quadratic must have " + std::to_string(n) +
                        " entries (one per state)");
      for (int j = 0; j < n; ++j)
        P[i].push_back(r.ConstantOf(pc, row[static_cast<std::size_t>(j)], "an entry of clf.quadratic"));
    }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < i; ++j)
        if (!(P[i][j].enclosure.lower() == P[j][i].enclosure.lower() &&
              P[i][j].enclosure.upper() == P[j][i].enclosure.upper() && P[i][j].nearest == P[j][i].nearest))
          r.Fail(quad[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)],
                 "clf.quadratic is not symmetric: P(" + std::to_string(i + 1) + "," + std::to_string(j + 1) +
                     ") = " + FormatConstant(P[i][j]) + " but P(" + std::to_string(j + 1) + "," +
                     std::to_string(i + 1) + ") = " + FormatConstant(P[j][i]));
    std::vector<std::vector<Interval>> Pi(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) Pi[i].push_back(P[i][j].enclosure);
    if (const std::optional<int> bad = IntervalCholeskyFails(Pi))
      r.Fail(quad, "clf.quadratic is not positive definite: the interval Cholesky factorisation of P finds no "
                   "positive pivot at row " + std::to_string(*bad + 1) +
                   " (L(x) = x^T P x needs every eigenvalue of P > 0)");
    ExpressionCompiler lc;
    DeclareNames(lc, r, state, nullptr, sys, params);
    std::string text, shown;
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j) {
        const std::string cname = "_quadratic_P" + std::to_string(i) + "_" + std::to_string(j);
        lc.DefineConstant(cname, P[i][j], r.At(quad));
        const std::string xi = sys.state[i], xj = sys.state[j];
        text += (text.empty() ? "" : " + ") + (i == j ? cname + "*" + xi + "^2" : "2*" + cname + "*" + xi + "*" + xj);
        shown += (shown.empty() ? "" : " + ") + (i == j ? FormatConstant(P[i][j]) + "*" + xi + "^2"
                                                       : "2*" + FormatConstant(P[i][j]) + "*" + xi + "*" + xj);
      }
    const ExpressionCompiler::NodeId L_node = lc.Parse(text, r.At(quad));
    const Program prog = lc.Compile({L_node});
    r.CheckDeadline("compiling the CLF");
    problem = std::make_unique<ExpressionClfProblem>(std::move(sys), "L(x) = x^T P x = " + shown +
                                                                        " (P positive definite by an interval Cholesky)",
                                                     prog);
  } else if (const YAML::Node pwa = clf["piecewise_affine"]) {
    if (clf["expression"] || clf["min_over"] || clf["let"])
      r.Fail(pwa, "clf: piecewise_affine cannot be combined with expression, min_over or let");
    const std::string mesh_name = r.Scalar(pwa, "clf.piecewise_affine").Scalar();
    std::filesystem::path mesh_path(mesh_name);
    if (mesh_path.is_relative()) mesh_path = std::filesystem::path(path).parent_path() / mesh_path;
    if (!std::ifstream(mesh_path).good())
      r.Fail(pwa, "cannot open the piecewise-affine mesh file '" + mesh_path.string() + "'");
    r.CheckDeadline("before reading the mesh");
    PwaClf L = PwaClf::FromFile(mesh_path.string());
    r.CheckDeadline("triangulating the mesh");
    if (L.dim() != sys.n())
      r.Fail(pwa, "the mesh has dimension " + std::to_string(L.dim()) + " but the state has " +
                      std::to_string(sys.n()) + " components");
    std::ostringstream s;
    s << "L = piecewise affine on a Delaunay triangulation of " << L.vertices().size() << " vertices ("
      << L.simplices().size() << " simplices, mesh " << mesh_name << "), Lip_L = " << L.LipschitzConstant().upper();
    problem = std::make_unique<PwaClfProblem>(std::move(sys), s.str(), std::move(L));
  } else {
    const YAML::Node expr = clf["expression"];
    if (!expr) r.Fail(clf, "clf needs 'expression' (or 'piecewise_affine')");
    ExpressionCompiler lc;
    DeclareNames(lc, r, state, nullptr, sys, params);
    const YAML::Node min_over = clf["min_over"];
    std::string lambda_name;
    Interval range, inner_range;
    Constant lo, hi;
    if (min_over) {
      r.Map(min_over, "clf.min_over");
      r.Keys(min_over, {"name", "range", "periodic"}, "clf.min_over");
      if (!min_over["name"]) r.Fail(min_over, "clf.min_over needs 'name' (the minimisation variable)");
      if (!min_over["range"]) r.Fail(min_over, "clf.min_over needs 'range: [lower, upper]'");
      lambda_name = r.Scalar(min_over["name"], "clf.min_over.name").Scalar();
      lc.DeclareInput(lambda_name, r.At(min_over["name"]));
      const YAML::Node rn = min_over["range"];
      if (!rn.IsSequence() || rn.size() != 2) r.Fail(rn, "clf.min_over.range must be [lower, upper]");
      ExpressionCompiler rc;
      for (const auto& [pname, value] : sys.parameters) rc.DefineConstant(pname, value, {});
      lo = r.ConstantOf(rc, rn[0], "the lower end of the lambda range");
      hi = r.ConstantOf(rc, rn[1], "the upper end of the lambda range");
      if (!(lo.enclosure.upper() < hi.enclosure.lower()))
        r.Fail(rn, "empty lambda range [" + FormatConstant(lo) + ", " + FormatConstant(hi) +
                       "]: the lower end must be smaller than the upper end");
      // The real range [a, b] lies between the two: a cell of the outer range may hold doubles
      // outside [a, b] (G there bounds no minimum from above), every double of the inner one is in it.
      range = Interval(lo.enclosure.lower(), hi.enclosure.upper());
      inner_range = Interval(lo.enclosure.upper(), hi.enclosure.lower());
    }
    std::vector<std::string> lets;
    if (const YAML::Node let = clf["let"]) {
      r.Map(let, "clf.let");
      for (const auto& kv : let) {
        const std::string lname = r.Scalar(kv.first, "a let name").Scalar();
        const auto id = lc.Parse(r.Scalar(kv.second, "let '" + lname + "'").Scalar(), r.TextAt(kv.second));
        lc.DefineAlias(lname, id, r.At(kv.first));
        r.CheckDeadline("parsing clf.let");
        lets.push_back(lname + " = " + kv.second.Scalar());
      }
    }
    const std::string text = r.Scalar(expr, "clf.expression").Scalar();
    std::vector<bool> late;  // lambda: G is re-evaluated for new lambdas at the same x
    if (min_over) {
      late.assign(static_cast<std::size_t>(sys.n() + 1), false);
      late.back() = true;
    }
    const ExpressionCompiler::NodeId L_node = lc.Parse(text, r.TextAt(expr));
    r.CheckDeadline("parsing the CLF");
    const Program prog = lc.Compile({L_node}, late);
    r.CheckDeadline("compiling the CLF");
    std::string clf_text = "L(x) = ";
    if (min_over) {
      // Periodic when lambda enters only through sin and cos and the range is one period 2 pi.
      bool periodic = min_over["periodic"] ? r.Bool(min_over["periodic"], "clf.min_over.periodic") : false;
      if (!min_over["periodic"]) {
        const Interval width = hi.enclosure - lo.enclosure;
        const Interval two_pi = Interval(2.0) * bounds::Pi();
        const bool one_period = width.lower() <= two_pi.upper() && two_pi.lower() <= width.upper();
        bool only_trig = true;
        const std::int32_t lam_slot = sys.n();
        for (const Instruction& ins : prog.code()) {
          const bool reads = ins.a == lam_slot || (IsBinaryOp(ins.op) && ins.b == lam_slot);
          if (reads && ins.op != OpCode::kSin && ins.op != OpCode::kCos) only_trig = false;
        }
        for (std::int32_t o : prog.outputs())
          if (o == lam_slot) only_trig = false;
        periodic = one_period && only_trig;
      }
      clf_text += "min over " + lambda_name + " in [" + min_over["range"][0].Scalar() + ", " + min_over["range"][1].Scalar() + "] of G, G = " + text;
      if (!lets.empty()) clf_text += " with " + Join(lets, ", ");
      if (periodic) clf_text += " (periodic in " + lambda_name + ")";
      problem = std::make_unique<MinClfProblem>(std::move(sys), clf_text, prog, range, inner_range, periodic);
    } else {
      clf_text += text;
      if (!lets.empty()) clf_text += " with " + Join(lets, ", ");
      // Norm-type let names (rho = sqrt(x1^2 + x2^2)): Clarke gradients through NormClfProblem.
      std::vector<std::vector<int>> norms;
      std::vector<bool> is_norm;
      if (const YAML::Node let = clf["let"]) {
        for (const auto& kv : let) {
          ExpressionCompiler nc;
          for (std::size_t i = 0; i < state.size(); ++i) nc.DeclareInput(sys.state[i], r.At(state[i]));
          for (const auto& [pname, value] : sys.parameters) nc.DefineConstant(pname, value, {});
          std::optional<std::vector<int>> J;
          try {
            J = NormCoordinates(nc.Compile({nc.Parse(kv.second.Scalar(), r.TextAt(kv.second))}));
          } catch (const bounds::InputError&) {
            J.reset();  // uses other let names: not a norm of state coordinates
          }
          is_norm.push_back(J.has_value());
          if (J) norms.push_back(*J);
        }
      }
      if (!norms.empty()) {
        ExpressionCompiler hc;
        DeclareNames(hc, r, state, nullptr, sys, params);
        std::size_t k = 0;
        for (const auto& kv : clf["let"]) {
          const std::string lname = kv.first.Scalar();
          if (is_norm[k++]) {
            hc.DeclareInput(lname, r.At(kv.first));
          } else {
            hc.DefineAlias(lname, hc.Parse(kv.second.Scalar(), r.TextAt(kv.second)), r.At(kv.first));
          }
        }
        const Program H = hc.Compile({hc.Parse(text, r.TextAt(expr))});
        r.CheckDeadline("compiling the CLF's gradient form");
        clf_text += " (norm-type: Clarke gradients of " + std::to_string(norms.size()) + " Euclidean norm" +
                    (norms.size() == 1 ? "" : "s") + ")";
        problem = std::make_unique<NormClfProblem>(std::move(sys), clf_text, prog, H, std::move(norms));
      } else {
        problem = std::make_unique<ExpressionClfProblem>(std::move(sys), clf_text, prog);
      }
    }
  }
  CheckPositiveDefinite(*problem, r, clf);
  r.CheckDeadline("after the positive-definiteness check of the CLF");
  return problem;
}

}  // namespace

std::unique_ptr<bounds::Problem> LoadProblemText(const std::string& text, const std::string& path,
                                                 const LoadLimits& limits) {
  CheckUtf8(text, path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw bounds::InputError(path, e.mark.line + 1, e.mark.column + 1, "YAML nested too deeply (lists or mappings "
                             "inside each other " + std::to_string(e.depth()) + " levels deep)");
  } catch (const YAML::ParserException& e) {
    throw bounds::InputError(path, e.mark.line + 1, e.mark.column + 1, "YAML syntax error: " + e.msg);
  }
  try {
    return Load(root, path, limits);
  } catch (const YAML::Exception& e) {
    throw bounds::InputError(path, e.mark.line + 1, e.mark.column + 1, e.msg);
  }
}

std::unique_ptr<bounds::Problem> LoadProblemFile(const std::string& path, const LoadLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw bounds::InputError(path, 0, 0, "cannot open the problem file");
  std::stringstream buf;
  buf << in.rdbuf();
  return LoadProblemText(buf.str(), path, limits);
}

}  // namespace fbv::clf
