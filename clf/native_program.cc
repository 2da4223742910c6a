#include "clf/native_program.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "clf/expression.h"

#if FBV_HAVE_GCCJIT
#include <dlfcn.h>
#include <pthread.h>
#include <signal.h>
#include FBV_GCCJIT_HEADER  // libgccjit.h, by full path (CMakeLists.txt)
#include <math.h>  // ::sincos
#endif

namespace fbv::clf {

bool NativeDisabledByEnvironment(const char* value) {
  return value != nullptr && value[0] != '\0' && std::string(value) != "0";
}

std::vector<bool> NativeEvalLateReads(const Program& p) {
  const std::vector<Instruction>& code = p.code();
  const int first = p.num_slots() - static_cast<int>(code.size());
  const int late_begin = first + p.num_early();  // slots of late instructions start here
  std::vector<bool> reads(static_cast<std::size_t>(p.num_slots()), false);
  const auto mark = [&](std::int32_t slot) {
    if (slot >= late_begin) return;  // computed by EvalLate itself
    if (slot < p.num_inputs() && p.late_inputs()[static_cast<std::size_t>(slot)]) return;  // from `in`
    reads[static_cast<std::size_t>(slot)] = true;
  };
  for (std::size_t i = static_cast<std::size_t>(p.num_early()); i < code.size(); ++i) {
    mark(code[i].a);
    if (IsBinaryOp(code[i].op)) mark(code[i].b);
  }
  for (std::int32_t o : p.outputs()) mark(o);
  return reads;
}

namespace {
std::atomic<int> native_compilations{0};
}  // namespace

int NativeCompilations() { return native_compilations.load(std::memory_order_relaxed); }

NativeTier::~NativeTier() = default;

std::string NativeTier::status() const {
  if (eval() != nullptr) return "native";
  std::lock_guard<std::mutex> lock(status_mutex_);
  return attempted_ ? "interpreted: " + failure_ : "interpreted: not compiled yet";
}

#if !FBV_HAVE_GCCJIT

bool NativeTierBuilt() { return false; }

bool NativeTier::Compile(const Program&) {
  std::call_once(once_, [&] {
    std::lock_guard<std::mutex> lock(status_mutex_);
    attempted_ = true;
    failure_ = "built without libgccjit";
  });
  return false;
}

#else

bool NativeTierBuilt() { return true; }

namespace {

// The libgccjit entry points used, loaded with dlopen at the first compilation (linking the
// 25 MB library into every executable would cost each process start some 15 ms).
#define FBV_GCCJIT_API(X)                                                                          \
  X(gcc_jit_context_acquire) X(gcc_jit_context_release) X(gcc_jit_context_set_int_option)          \
  X(gcc_jit_context_set_bool_option) X(gcc_jit_context_set_bool_use_external_driver)               \
  X(gcc_jit_context_add_command_line_option)                    \
  X(gcc_jit_context_get_type) X(gcc_jit_type_get_pointer) X(gcc_jit_type_get_const)                \
  X(gcc_jit_context_new_param) X(gcc_jit_context_new_function) X(gcc_jit_function_new_block)      \
  X(gcc_jit_function_new_local) X(gcc_jit_context_new_rvalue_from_double)                          \
  X(gcc_jit_context_new_rvalue_from_int) X(gcc_jit_context_new_rvalue_from_ptr)                    \
  X(gcc_jit_context_new_binary_op) X(gcc_jit_context_new_unary_op)                                 \
  X(gcc_jit_context_new_array_access) X(gcc_jit_lvalue_as_rvalue) X(gcc_jit_param_as_rvalue)      \
  X(gcc_jit_lvalue_get_address) X(gcc_jit_block_add_assignment) X(gcc_jit_block_add_eval)         \
  X(gcc_jit_block_end_with_void_return) X(gcc_jit_context_new_function_ptr_type)                   \
  X(gcc_jit_context_new_call_through_ptr) X(gcc_jit_context_get_builtin_function)                  \
  X(gcc_jit_context_new_call) X(gcc_jit_context_new_comparison) X(gcc_jit_block_end_with_conditional)  \
  X(gcc_jit_block_end_with_jump) X(gcc_jit_context_compile) X(gcc_jit_context_get_first_error)       \
  X(gcc_jit_result_get_code) X(gcc_jit_result_release)

/// The loaded library (or why it could not be loaded).
struct GccJit {
#define FBV_GCCJIT_MEMBER(f) decltype(&::f) f = nullptr;
  FBV_GCCJIT_API(FBV_GCCJIT_MEMBER)
#undef FBV_GCCJIT_MEMBER
  std::string error;  // empty when every entry point was found
};

const GccJit& LoadGccJit() {
  static const GccJit api = [] {
    GccJit a;
    void* lib = nullptr;
    for (const char* name : {FBV_GCCJIT_LIBRARY, "libgccjit.so.0"})
      if ((lib = dlopen(name, RTLD_NOW | RTLD_LOCAL)) != nullptr) break;
    if (lib == nullptr) {
      const char* e = dlerror();
      a.error = std::string("cannot load libgccjit: ") + (e != nullptr ? e : "unknown error");
      return a;
    }
#define FBV_GCCJIT_LOAD(f)                                                  \
  a.f = reinterpret_cast<decltype(&::f)>(dlsym(lib, #f));                   \
  if (a.f == nullptr && a.error.empty()) a.error = "libgccjit lacks " #f;
    FBV_GCCJIT_API(FBV_GCCJIT_LOAD)
#undef FBV_GCCJIT_LOAD
    return a;  // the library stays loaded for the life of the process
  }();
  return api;
}

/// The host functions the interpreter calls (same symbols, hence the same results).
using Unary = double (*)(double);

/// Emits the two functions of one program into a libgccjit context.
class Emitter {
 public:
  Emitter(const GccJit& jit, gcc_jit_context* ctx, const Program& p)
      : jit_(jit), ctx_(ctx), p_(p), reads_(NativeEvalLateReads(p)) {
    double_ = jit.gcc_jit_context_get_type(ctx, GCC_JIT_TYPE_DOUBLE);
    double_ptr_ = jit.gcc_jit_type_get_pointer(double_);
    const_double_ptr_ = jit.gcc_jit_type_get_pointer(jit.gcc_jit_type_get_const(double_));
    gcc_jit_type* one[] = {double_};
    gcc_jit_type* sc[] = {double_, double_ptr_, double_ptr_};
    unary_type_ = jit.gcc_jit_context_new_function_ptr_type(ctx, nullptr, double_, 1, one, 0);
    sincos_type_ = jit.gcc_jit_context_new_function_ptr_type(
        ctx, nullptr, jit.gcc_jit_context_get_type(ctx, GCC_JIT_TYPE_VOID), 3, sc, 0);
  }

  /// Emits `name`: Eval (late_only false) or EvalLate (true) of the program.
  void EmitFunction(const char* name, bool late_only) {
    gcc_jit_param* params[] = {
        jit_.gcc_jit_context_new_param(ctx_, nullptr, const_double_ptr_, "in"),
        jit_.gcc_jit_context_new_param(ctx_, nullptr, double_ptr_, "out"),
        jit_.gcc_jit_context_new_param(ctx_, nullptr, double_ptr_, "work")};
    fn_ = jit_.gcc_jit_context_new_function(
        ctx_, nullptr, GCC_JIT_FUNCTION_EXPORTED, jit_.gcc_jit_context_get_type(ctx_, GCC_JIT_TYPE_VOID),
        name, 3, params, 0);
    block_ = jit_.gcc_jit_function_new_block(fn_, "entry");
    in_ = jit_.gcc_jit_param_as_rvalue(params[0]);
    out_ = jit_.gcc_jit_param_as_rvalue(params[1]);
    work_ = jit_.gcc_jit_param_as_rvalue(params[2]);
    local_count_ = 0;

    const int num_inputs = p_.num_inputs();
    const int first = p_.num_slots() - static_cast<int>(p_.code().size());
    value_.assign(static_cast<std::size_t>(p_.num_slots()), nullptr);
    // Inputs: all from `in` for Eval (early ones stored where EvalLate reads them); for EvalLate
    // the late ones from `in` and the early ones from `work`, as the interpreter does.
    for (int i = 0; i < num_inputs; ++i) {
      const bool from_in = !late_only || p_.late_inputs()[static_cast<std::size_t>(i)];
      if (!from_in && !reads_[static_cast<std::size_t>(i)]) continue;
      value_[static_cast<std::size_t>(i)] = Local(Load(from_in ? in_ : work_, i));
      if (!late_only && reads_[static_cast<std::size_t>(i)]) Store(work_, i, value_[static_cast<std::size_t>(i)]);
    }
    for (int j = 0; j < first - num_inputs; ++j) {
      const int slot = num_inputs + j;
      value_[static_cast<std::size_t>(slot)] =
          jit_.gcc_jit_context_new_rvalue_from_double(ctx_, double_, p_.constants()[static_cast<std::size_t>(j)].nearest);
      if (!late_only && reads_[static_cast<std::size_t>(slot)]) Store(work_, slot, value_[static_cast<std::size_t>(slot)]);
    }
    const std::vector<Instruction>& code = p_.code();
    const std::size_t begin = late_only ? static_cast<std::size_t>(p_.num_early()) : 0;
    if (late_only) {
      for (std::size_t i = 0; i < begin; ++i) {
        const int slot = first + static_cast<int>(i);
        if (reads_[static_cast<std::size_t>(slot)]) value_[static_cast<std::size_t>(slot)] = Local(Load(work_, slot));
      }
    }
    for (std::size_t i = begin; i < code.size(); ++i) {
      const Instruction& ins = code[i];
      const int slot = first + static_cast<int>(i);
      if (ins.exec == kExecSinCos && i + 1 < code.size() && code[i + 1].op == OpCode::kCos &&
          code[i + 1].a == ins.a) {
        // One sincos call, as the interpreter (expression_detail::SinCos).
        gcc_jit_lvalue* s = NewLocal();
        gcc_jit_lvalue* c = NewLocal();
        gcc_jit_rvalue* args[] = {Value(ins.a), jit_.gcc_jit_lvalue_get_address(s, nullptr),
                                  jit_.gcc_jit_lvalue_get_address(c, nullptr)};
        jit_.gcc_jit_block_add_eval(
            block_, nullptr,
            jit_.gcc_jit_context_new_call_through_ptr(ctx_, nullptr, HostFunction(sincos_type_, &::sincos), 3, args));
        Define(slot, jit_.gcc_jit_lvalue_as_rvalue(s), i < static_cast<std::size_t>(p_.num_early()), late_only);
        Define(slot + 1, jit_.gcc_jit_lvalue_as_rvalue(c), i + 1 < static_cast<std::size_t>(p_.num_early()), late_only);
        ++i;
        continue;
      }
      Define(slot, Local(Emit(ins)), i < static_cast<std::size_t>(p_.num_early()), late_only);
    }
    for (int k = 0; k < p_.num_outputs(); ++k) Store(out_, k, Value(p_.outputs()[static_cast<std::size_t>(k)]));
    jit_.gcc_jit_block_end_with_void_return(block_, nullptr);
  }

 private:
  gcc_jit_rvalue* Value(std::int32_t slot) const { return value_[static_cast<std::size_t>(slot)]; }

  /// Records the value of an instruction slot; Eval stores the early slots EvalLate reads.
  void Define(int slot, gcc_jit_rvalue* v, bool early, bool late_only) {
    value_[static_cast<std::size_t>(slot)] = v;
    if (!late_only && early && reads_[static_cast<std::size_t>(slot)]) Store(work_, slot, v);
  }

  gcc_jit_lvalue* NewLocal() {
    const std::string name = "t" + std::to_string(local_count_++);
    return jit_.gcc_jit_function_new_local(fn_, nullptr, double_, name.c_str());
  }
  /// A new local initialised to v (every instruction result is computed once, in program order).
  gcc_jit_rvalue* Local(gcc_jit_rvalue* v) {
    gcc_jit_lvalue* l = NewLocal();
    jit_.gcc_jit_block_add_assignment(block_, nullptr, l, v);
    return jit_.gcc_jit_lvalue_as_rvalue(l);
  }
  gcc_jit_rvalue* Index(int k) { return jit_.gcc_jit_context_new_rvalue_from_int(ctx_, jit_.gcc_jit_context_get_type(ctx_, GCC_JIT_TYPE_INT), k); }
  gcc_jit_rvalue* Load(gcc_jit_rvalue* array, int k) {
    return jit_.gcc_jit_lvalue_as_rvalue(jit_.gcc_jit_context_new_array_access(ctx_, nullptr, array, Index(k)));
  }
  void Store(gcc_jit_rvalue* array, int k, gcc_jit_rvalue* v) {
    jit_.gcc_jit_block_add_assignment(block_, nullptr, jit_.gcc_jit_context_new_array_access(ctx_, nullptr, array, Index(k)), v);
  }
  gcc_jit_rvalue* Op(gcc_jit_binary_op op, gcc_jit_rvalue* x, gcc_jit_rvalue* y) {
    return jit_.gcc_jit_context_new_binary_op(ctx_, nullptr, op, double_, x, y);
  }
  gcc_jit_rvalue* Constant(double v) { return jit_.gcc_jit_context_new_rvalue_from_double(ctx_, double_, v); }
  template <typename F>
  gcc_jit_rvalue* HostFunction(gcc_jit_type* type, F f) {
    return jit_.gcc_jit_context_new_rvalue_from_ptr(ctx_, type, reinterpret_cast<void*>(f));
  }
  gcc_jit_rvalue* Call1(Unary f, gcc_jit_rvalue* x) {
    gcc_jit_rvalue* args[] = {x};
    return jit_.gcc_jit_context_new_call_through_ptr(ctx_, nullptr, HostFunction(unary_type_, f), 1, args);
  }

  /// expression_detail::Pow<double>(x, n) unrolled for the fixed n: the same products in the
  /// same order (r starts at 1.0 and its first product 1.0 * b is kept: it quiets a signalling
  /// NaN, and -fsignaling-nans stops GCC from folding it).
  gcc_jit_rvalue* Pow(gcc_jit_rvalue* x, int n) {
    if (n == 2) return Op(GCC_JIT_BINARY_OP_MULT, x, x);
    unsigned e = n < 0 ? 0u - static_cast<unsigned>(n) : static_cast<unsigned>(n);
    gcc_jit_rvalue* r = Constant(1.0);
    gcc_jit_rvalue* b = x;
    while (e != 0) {
      if (e & 1u) r = Local(Op(GCC_JIT_BINARY_OP_MULT, r, b));
      e >>= 1;
      if (e != 0) b = Local(Op(GCC_JIT_BINARY_OP_MULT, b, b));
    }
    return n < 0 ? Op(GCC_JIT_BINARY_OP_DIVIDE, Constant(1.0), r) : r;
  }

  /// expression_detail::MinDouble (LT) or MaxDouble (GT): r = a; if (b is not NaN and not
  /// a cmp b) r = b. Written with branches (libgccjit has no conditional expression); GCC turns
  /// them into minsd/maxsd and a blend.
  gcc_jit_rvalue* MinMax(gcc_jit_rvalue* a, gcc_jit_rvalue* b, gcc_jit_comparison cmp) {
    gcc_jit_lvalue* r = NewLocal();
    jit_.gcc_jit_block_add_assignment(block_, nullptr, r, a);
    gcc_jit_block* compare = jit_.gcc_jit_function_new_block(fn_, nullptr);
    gcc_jit_block* take_b = jit_.gcc_jit_function_new_block(fn_, nullptr);
    gcc_jit_block* join = jit_.gcc_jit_function_new_block(fn_, nullptr);
    jit_.gcc_jit_block_end_with_conditional(
        block_, nullptr, jit_.gcc_jit_context_new_comparison(ctx_, nullptr, GCC_JIT_COMPARISON_NE, b, b), join, compare);
    jit_.gcc_jit_block_end_with_conditional(compare, nullptr, jit_.gcc_jit_context_new_comparison(ctx_, nullptr, cmp, a, b),
                                            join, take_b);
    jit_.gcc_jit_block_add_assignment(take_b, nullptr, r, b);
    jit_.gcc_jit_block_end_with_jump(take_b, nullptr, join);
    block_ = join;
    return jit_.gcc_jit_lvalue_as_rvalue(r);
  }

  /// The double semantics of one instruction of Program::Run.
  gcc_jit_rvalue* Emit(const Instruction& ins) {
    gcc_jit_rvalue* a = Value(ins.a);
    gcc_jit_rvalue* b = IsBinaryOp(ins.op) ? Value(ins.b) : nullptr;
    switch (ins.op) {
      case OpCode::kAdd: return Op(GCC_JIT_BINARY_OP_PLUS, a, b);
      case OpCode::kSub: return Op(GCC_JIT_BINARY_OP_MINUS, a, b);
      case OpCode::kMul: return Op(GCC_JIT_BINARY_OP_MULT, a, b);
      case OpCode::kDiv:
        if (ins.exec == kExecDivPow2)  // x * 2^-k, as the interpreter (see kExecDivPow2)
          return Op(GCC_JIT_BINARY_OP_MULT, a, Constant(std::bit_cast<double>(static_cast<std::uint64_t>(ins.other) << 52)));
        return Op(GCC_JIT_BINARY_OP_DIVIDE, a, b);
      case OpCode::kNeg: return jit_.gcc_jit_context_new_unary_op(ctx_, nullptr, GCC_JIT_UNARY_OP_MINUS, double_, a);
      case OpCode::kPow: return Pow(a, ins.power);
      case OpCode::kSin: return Call1(static_cast<Unary>(&::sin), a);
      case OpCode::kCos: return Call1(static_cast<Unary>(&::cos), a);
      case OpCode::kTan: return Call1(static_cast<Unary>(&::tan), a);
      case OpCode::kExp: return Call1(static_cast<Unary>(&::exp), a);
      case OpCode::kLog: return Call1(static_cast<Unary>(&::log), a);
      case OpCode::kSqrt: {
        // GCC's sqrt builtin is the IEEE square root (sqrtsd), which glibc's sqrt also returns.
        gcc_jit_rvalue* args[] = {a};
        return jit_.gcc_jit_context_new_call(ctx_, nullptr, jit_.gcc_jit_context_get_builtin_function(ctx_, "sqrt"), 1, args);
      }
      case OpCode::kAbs: return jit_.gcc_jit_context_new_unary_op(ctx_, nullptr, GCC_JIT_UNARY_OP_ABS, double_, a);
      case OpCode::kAtan: return Call1(static_cast<Unary>(&::atan), a);
      case OpCode::kTanh: return Call1(static_cast<Unary>(&::tanh), a);
      case OpCode::kMin: return MinMax(a, b, GCC_JIT_COMPARISON_LT);
      case OpCode::kMax: return MinMax(a, b, GCC_JIT_COMPARISON_GT);
    }
    std::abort();
  }

  const GccJit& jit_;
  gcc_jit_context* ctx_;
  const Program& p_;
  const std::vector<bool> reads_;
  gcc_jit_type* double_ = nullptr;
  gcc_jit_type* double_ptr_ = nullptr;
  gcc_jit_type* const_double_ptr_ = nullptr;
  gcc_jit_type* unary_type_ = nullptr;
  gcc_jit_type* sincos_type_ = nullptr;
  gcc_jit_function* fn_ = nullptr;
  gcc_jit_block* block_ = nullptr;
  gcc_jit_rvalue* in_ = nullptr;
  gcc_jit_rvalue* out_ = nullptr;
  gcc_jit_rvalue* work_ = nullptr;
  std::vector<gcc_jit_rvalue*> value_;  // per slot, in the function being emitted
  int local_count_ = 0;
};

/// The outcome of compiling one program.
struct Compiled {
  std::shared_ptr<void> owner;  // the gcc_jit_result
  NativeEvalFunction eval = nullptr;
  NativeEvalFunction eval_late = nullptr;
  std::string error;
};

Compiled CompileWithGccJit(const Program& p) {
  Compiled out;
  const GccJit& jit = LoadGccJit();
  if (!jit.error.empty()) {
    out.error = jit.error;
    return out;
  }
  gcc_jit_context* ctx = jit.gcc_jit_context_acquire();
  if (ctx == nullptr) {
    out.error = "gcc_jit_context_acquire failed";
    return out;
  }
  jit.gcc_jit_context_set_int_option(ctx, GCC_JIT_INT_OPTION_OPTIMIZATION_LEVEL, 2);
  jit.gcc_jit_context_set_bool_option(ctx, GCC_JIT_BOOL_OPTION_DEBUGINFO, 0);
  // The gcc driver as a separate process: libgccjit's embedded driver hangs on its own lock
  // after a fatal error (e.g. no `as` on PATH), where the external one just fails.
  jit.gcc_jit_context_set_bool_use_external_driver(ctx, 1);
  // IEEE semantics exactly as the interpreter's: no FMA contraction, no folding or reordering
  // that assumes round-to-nearest, x * 1.0 kept (signalling NaNs); sqrt needs no errno call.
  for (const char* option : {"-ffp-contract=off", "-frounding-math", "-fsignaling-nans", "-fno-math-errno"})
    jit.gcc_jit_context_add_command_line_option(ctx, option);
  Emitter emitter(jit, ctx, p);
  emitter.EmitFunction("fbv_native_eval", false);
  emitter.EmitFunction("fbv_native_eval_late", true);
  // libgccjit runs `as` and `ld` as child processes and gives up when a signal interrupts its
  // wait for them (then hangs on its own lock: found by the fuzzer, whose SIGALRM timer fires
  // every second). Signals for this thread wait until the compilation is over.
  sigset_t all, saved;
  sigfillset(&all);
  pthread_sigmask(SIG_BLOCK, &all, &saved);
  gcc_jit_result* result = jit.gcc_jit_context_compile(ctx);
  pthread_sigmask(SIG_SETMASK, &saved, nullptr);
  if (result == nullptr) {
    const char* e = jit.gcc_jit_context_get_first_error(ctx);
    out.error = std::string("libgccjit: ") + (e != nullptr ? e : "compilation failed");
    jit.gcc_jit_context_release(ctx);
    return out;
  }
  jit.gcc_jit_context_release(ctx);
  out.owner = std::shared_ptr<void>(result, [release = jit.gcc_jit_result_release](void* r) {
    release(static_cast<gcc_jit_result*>(r));
  });
  out.eval = reinterpret_cast<NativeEvalFunction>(jit.gcc_jit_result_get_code(result, "fbv_native_eval"));
  out.eval_late = reinterpret_cast<NativeEvalFunction>(jit.gcc_jit_result_get_code(result, "fbv_native_eval_late"));
  if (out.eval == nullptr || out.eval_late == nullptr) {
    out = Compiled{};
    out.error = "libgccjit: compiled functions not found";
  }
  return out;
}

}  // namespace

bool NativeTier::Compile(const Program& p) {
  std::call_once(once_, [&] {
    static const bool disabled = NativeDisabledByEnvironment(std::getenv("FBV_NO_NATIVE"));
    const auto start = std::chrono::steady_clock::now();
    Compiled c;
    if (disabled) {
      c.error = "disabled by FBV_NO_NATIVE";
    } else {
      c = CompileWithGccJit(p);
    }
    std::lock_guard<std::mutex> lock(status_mutex_);
    attempted_ = true;
    if (c.eval == nullptr) {
      failure_ = c.error;
      return;
    }
    code_ = c.owner;
    compile_seconds_.store(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                           std::memory_order_release);
    eval_late_.store(c.eval_late, std::memory_order_release);
    eval_.store(c.eval, std::memory_order_release);
    native_compilations.fetch_add(1, std::memory_order_relaxed);
  });
  return eval() != nullptr;
}

#endif  // FBV_HAVE_GCCJIT

}  // namespace fbv::clf
