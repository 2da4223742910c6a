// The native tier of the expression language (clf/native_program.h): native code must give the
// interpreter's doubles bit for bit, keep `work` interchangeable between the tiers, and switch in
// after kNativeCompileThreshold double evaluations.
#include "clf/native_program.h"

#include <gtest/gtest.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "bounds/errors.h"
#include "clf/expression.h"
#include "clf/min_type_problem.h"
#include "clf/problem_file.h"

namespace fbv::clf {
namespace {

const std::string kExamples = std::string(FBV_SOURCE_DIR) + "/examples/";

/// True when native code can be expected here (built with libgccjit, not disabled).
bool NativeExpected() {
  return NativeTierBuilt() && !NativeDisabledByEnvironment(std::getenv("FBV_NO_NATIVE"));
}

#define FBV_REQUIRE_NATIVE(program)                                                   \
  do {                                                                                \
    if (!NativeExpected()) GTEST_SKIP() << "native tier not built or FBV_NO_NATIVE"; \
    ASSERT_TRUE((program).CompileNative()) << (program).native_status();             \
  } while (0)

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

/// Number of outputs so far where both tiers gave a NaN but with different sign or payload.
int nan_payload_differences = 0;

/// Bit equality of two result vectors, except that any NaN equals any NaN (counted in
/// nan_payload_differences when the bits differ): which of two NaN operands' payload an x86 add
/// or multiply returns depends on operand order, which compilers choose freely for + and *, and
/// no operation of the language turns a NaN's sign or payload into a non-NaN value.
::testing::AssertionResult SameBits(const std::vector<double>& want, const std::vector<double>& got) {
  if (want.size() != got.size()) return ::testing::AssertionFailure() << "sizes differ";
  for (std::size_t k = 0; k < want.size(); ++k) {
    if (Bits(want[k]) == Bits(got[k])) continue;
    if (std::isnan(want[k]) && std::isnan(got[k])) {
      ++nan_payload_differences;
      continue;
    }
    char buf[160];
    std::snprintf(buf, sizeof buf, "output %zu: interpreter %a (0x%016llx), native %a (0x%016llx)", k, want[k],
                  static_cast<unsigned long long>(Bits(want[k])), got[k], static_cast<unsigned long long>(Bits(got[k])));
    return ::testing::AssertionFailure() << buf;
  }
  return ::testing::AssertionSuccess();
}

/// Compiles named expressions (aliases first) over `inputs`; `late` flags late inputs.
Program CompileTexts(const std::vector<std::string>& inputs, const std::vector<std::pair<std::string, std::string>>& lets,
                     const std::vector<std::string>& outputs, const std::vector<bool>& late = {}) {
  ExpressionCompiler c;
  const SourceLocation at{"native_program_test", 1, 1};
  for (const std::string& v : inputs) c.DeclareInput(v, at);
  for (const auto& [name, text] : lets) c.DefineAlias(name, c.Parse(text, at), at);
  std::vector<ExpressionCompiler::NodeId> nodes;
  for (const std::string& text : outputs) nodes.push_back(c.Parse(text, at));
  return c.Compile(nodes, late);
}

/// Values that stress every op: signed zeros, infinities, NaNs of both signs, the largest and
/// smallest magnitudes, negatives (log, sqrt), exp overflow, and plain values.
const double kEdgeValues[] = {0.0, -0.0, std::numeric_limits<double>::infinity(),
                              -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(),
                              -std::numeric_limits<double>::quiet_NaN(), 1e308, -1e308,
                              std::numeric_limits<double>::denorm_min(), -1e-310, 1e-300, -1.0, -2.5, 0.5,
                              1.0, 2.0, 710.0, -745.5, 3.14159, 1e16};

/// A random input: mostly N(0, 1.5), sometimes an edge value.
double RandomInput(std::mt19937_64& rng, double edge_probability) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  if (U(rng) < edge_probability) return kEdgeValues[rng() % std::size(kEdgeValues)];
  return std::normal_distribution<double>(0.0, 1.5)(rng);
}

/// Native against interpreted Eval and EvalLate (fresh work each, then reused) at `points`.
void ExpectNativeMatchesInterpreter(const Program& native, int points, double edge_probability, std::uint64_t seed) {
  const Program interpreted = native.InterpretedCopy();
  std::mt19937_64 rng(seed);
  const int n = native.num_inputs();
  std::vector<double> in(static_cast<std::size_t>(n));
  std::vector<double> want(static_cast<std::size_t>(native.num_outputs())), got(want.size());
  std::vector<double> work_interpreted, work_native;
  for (int k = 0; k < points; ++k) {
    for (double& v : in) v = RandomInput(rng, edge_probability);
    interpreted.Eval(in.data(), want.data(), work_interpreted);
    native.Eval(in.data(), got.data(), work_native);
    ASSERT_TRUE(SameBits(want, got)) << "Eval at point " << k;
    for (int i = 0; i < n; ++i)
      if (native.late_inputs()[static_cast<std::size_t>(i)]) in[static_cast<std::size_t>(i)] = RandomInput(rng, edge_probability);
    interpreted.EvalLate(in.data(), want.data(), work_interpreted);
    native.EvalLate(in.data(), got.data(), work_native);
    ASSERT_TRUE(SameBits(want, got)) << "EvalLate at point " << k;
  }
}

TEST(NativeProgramTest, EnvironmentVariableParsing) {
  EXPECT_FALSE(NativeDisabledByEnvironment(nullptr));
  EXPECT_FALSE(NativeDisabledByEnvironment(""));
  EXPECT_FALSE(NativeDisabledByEnvironment("0"));
  EXPECT_TRUE(NativeDisabledByEnvironment("1"));
  EXPECT_TRUE(NativeDisabledByEnvironment("yes"));
}

TEST(NativeProgramTest, CompilesOnThisSetup) {
  // The project's Debian setup has libgccjit (scripts/deps.txt): the native tier must work here.
  EXPECT_TRUE(NativeTierBuilt());
  const Program p = CompileTexts({"x", "y"}, {}, {"x*y + sin(x)"});
  EXPECT_EQ(p.native_status(), "interpreted: not compiled yet");
  EXPECT_FALSE(p.is_native());
  if (NativeDisabledByEnvironment(std::getenv("FBV_NO_NATIVE"))) {
    EXPECT_FALSE(p.CompileNative());
    EXPECT_EQ(p.native_status(), "interpreted: disabled by FBV_NO_NATIVE");
    return;
  }
  ASSERT_TRUE(p.CompileNative()) << p.native_status();
  EXPECT_TRUE(p.is_native());
  EXPECT_EQ(p.native_status(), "native");
  EXPECT_TRUE(p.CompileNative());  // once; later calls report the outcome
  const Program copy = p;
  EXPECT_TRUE(copy.is_native());  // copies share the code
  EXPECT_FALSE(p.InterpretedCopy().is_native());
  EXPECT_FALSE(Program().CompileNative());
  EXPECT_EQ(p.Eval(std::vector<double>{2.0, 3.0})[0], 6.0 + std::sin(2.0));
}

TEST(NativeProgramTest, SwitchesTierAfterTheThreshold) {
  if (!NativeExpected()) GTEST_SKIP() << "native tier not built or FBV_NO_NATIVE";
  const Program p = CompileTexts({"x", "lam"}, {}, {"x^3 - cos(lam)*x"}, {false, true});
  const Program interpreted = p.InterpretedCopy();
  std::vector<double> work, out(1), want(1);
  std::vector<double> in{0.75, 0.0};
  // Eval and EvalLate both count.
  for (int k = 0; k + 1 < kNativeCompileThreshold; ++k) {
    in[1] = 0.001 * k;
    if (k % 2 == 0) {
      p.Eval(in.data(), out.data(), work);
    } else {
      p.EvalLate(in.data(), out.data(), work);
    }
    ASSERT_EQ(Bits(out[0]), Bits(interpreted.Eval(in)[0]));
  }
  EXPECT_FALSE(p.is_native()) << "compiled before the threshold";
  p.EvalLate(in.data(), out.data(), work);  // the threshold-th evaluation compiles
  EXPECT_TRUE(p.is_native()) << p.native_status();
  for (int k = 0; k < 100; ++k) {
    in[1] = -0.01 * k;
    p.EvalLate(in.data(), out.data(), work);
    ASSERT_EQ(Bits(out[0]), Bits(interpreted.Eval(in)[0]));
  }
}

/// The programs of examples/endi.yaml (dynamics, G with lambda late) and examples/ni.yaml
/// (dynamics, L), written as in the files; checked against the loaded files first.
struct ExamplePrograms {
  Program endi_f, endi_G, ni_f, ni_L;
  ExamplePrograms() {
    const std::vector<std::string> endi_state{"p1", "p2", "p3", "e1", "e2"};
    std::vector<std::string> endi_f_in = endi_state;
    endi_f_in.insert(endi_f_in.end(), {"u1", "u2"});
    endi_f = CompileTexts(endi_f_in, {}, {"e1", "e2", "p1*e2 - e1*p2", "u1", "u2"});
    std::vector<std::string> endi_G_in = endi_state;
    endi_G_in.push_back("lam");
    endi_G = CompileTexts(endi_G_in,
                          {{"c", "cos(lam)"},
                           {"s", "sin(lam)"},
                           {"F", "p1^2 + p2^2 + 2*p3^2 - 2*p3*(p1*c + p2*s)"},
                           {"k1", "-2*p1 + 2*p3*c + 4*p2*p3 - 2*p1*p2*c - 2*p2^2*s"},
                           {"k2", "-2*p2 + 2*p3*s - 4*p1*p3 + 2*p1^2*c + 2*p1*p2*s"}},
                          {"F + ((e1 - k1)^2 + (e2 - k2)^2) / 2"}, {false, false, false, false, false, true});
    ni_f = CompileTexts({"p1", "p2", "p3", "w1", "w2"}, {}, {"w1", "w2", "p1*w2 - p2*w1"});
    ni_L = CompileTexts({"p1", "p2", "p3"}, {{"rho", "sqrt(p1^2 + p2^2)"}}, {"(rho - abs(p3))^2 + p3^2"});
  }
};

TEST(NativeProgramTest, ExampleProgramsAreTheFiles) {
  const ExamplePrograms e;
  const auto endi = LoadProblemFile(kExamples + "endi.yaml");
  const auto ni = LoadProblemFile(kExamples + "ni.yaml");
  bounds::Vec x(5), u(2), x3(3);
  x << 0.3, -0.2, 0.5, 0.1, -0.4;
  u << 0.25, -0.75;
  x3 << 0.3, -0.2, 0.5;
  EXPECT_EQ(dynamic_cast<const MinTypeProblem&>(*endi).EvalG(x, 1.1),
            e.endi_G.Eval(std::vector<double>{0.3, -0.2, 0.5, 0.1, -0.4, 1.1})[0]);
  EXPECT_EQ(endi->F(x, u)[2], e.endi_f.Eval(std::vector<double>{0.3, -0.2, 0.5, 0.1, -0.4, 0.25, -0.75})[2]);
  EXPECT_EQ(ni->L(x3), e.ni_L.Eval(std::vector<double>{0.3, -0.2, 0.5})[0]);
  EXPECT_EQ(ni->F(x3, u)[2], e.ni_f.Eval(std::vector<double>{0.3, -0.2, 0.5, 0.25, -0.75})[2]);
}

TEST(NativeProgramTest, ExampleFilesAreBitForBitTheInterpreter) {
  const ExamplePrograms e;
  int seed = 1;
  for (const Program* p : {&e.endi_f, &e.endi_G, &e.ni_f, &e.ni_L}) {
    const auto start = std::chrono::steady_clock::now();
    FBV_REQUIRE_NATIVE(*p);
    std::printf("%zu instructions compiled in %.0f ms\n", p->code().size(),
                1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    ASSERT_NO_FATAL_FAILURE(ExpectNativeMatchesInterpreter(*p, 5000, 0.0, seed++));  // ordinary states
    ASSERT_NO_FATAL_FAILURE(ExpectNativeMatchesInterpreter(*p, 2000, 0.3, seed++));  // edge values mixed in
  }
}

TEST(NativeProgramTest, LoadedFilesGiveTheSameResultsAcrossTheTierSwitch) {
  // End to end: the loaded problems' own programs switch tier inside (EvalG mixes Eval and
  // EvalLate through its per-thread memo); results before and after are the same bits.
  const int compiled_before_load = NativeCompilations();
  const auto endi = LoadProblemFile(kExamples + "endi.yaml");
  const auto ni = LoadProblemFile(kExamples + "ni.yaml");
  EXPECT_EQ(NativeCompilations(), compiled_before_load) << "loading a problem file compiled a program";
  const auto& G = dynamic_cast<const MinTypeProblem&>(*endi);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N(0.0, 0.7);
  std::vector<bounds::Vec> xs;
  for (int k = 0; k < 200; ++k) {
    bounds::Vec x(5);
    for (int i = 0; i < 5; ++i) x[i] = N(rng);
    xs.push_back(x);
  }
  const auto sweep = [&] {
    std::vector<double> r;
    for (const bounds::Vec& x : xs) {
      for (int j = 0; j < 5; ++j) r.push_back(G.EvalG(x, 0.7 * j));  // same x: EvalLate
      r.push_back(ni->L(x.head(3)));
    }
    return r;
  };
  const std::vector<double> before = sweep();
  ASSERT_EQ(NativeCompilations(), compiled_before_load) << "the first sweep was not interpreted";
  for (int k = 0; k < kNativeCompileThreshold; ++k) {  // past the threshold of both programs
    G.EvalG(xs[k % xs.size()], 0.001 * k);
    ni->L(xs[k % xs.size()].head(3));
  }
  if (NativeExpected()) EXPECT_EQ(NativeCompilations(), compiled_before_load + 2);  // G and L
  ASSERT_TRUE(SameBits(before, sweep()));
}

/// A random expression text over x1, x2, u, lam using every op, the constants of kConstants and
/// exponents in [-7, 12] plus a few large ones; sin and cos of one argument come in pairs now and
/// then (the interpreter's sincos instruction).
class RandomExpressions {
 public:
  explicit RandomExpressions(std::uint64_t seed) : rng_(seed) {}
  std::string Next() { return Expr(0); }

 private:
  std::string Expr(int depth) {
    const int pick = depth >= 5 ? 0 : static_cast<int>(rng_() % 12);
    switch (pick) {
      case 0:
      case 1: return Leaf();
      case 2:
      case 3: {
        static const char* const ops[] = {" + ", " - ", " * ", " / "};
        return "(" + Expr(depth + 1) + ops[rng_() % 4] + Expr(depth + 1) + ")";
      }
      case 4: return "-" + Paren(depth);
      case 5: {
        static const int exps[] = {-7, -3, -2, -1, 0, 1, 2, 2, 2, 3, 4, 5, 6, 7, 8, 12, 31, -64, 1023, 1024};
        return Paren(depth) + "^" + std::to_string(exps[rng_() % std::size(exps)]);
      }
      case 6:
      case 7: {
        static const char* const fns[] = {"sin", "cos", "tan", "exp", "log", "sqrt", "abs", "atan", "tanh"};
        return std::string(fns[rng_() % std::size(fns)]) + "(" + Expr(depth + 1) + ")";
      }
      case 8: {
        const std::string a = Expr(depth + 1);
        return "(sin(" + a + ") * " + Leaf() + " + cos(" + a + "))";
      }
      case 9: {
        const char* f = rng_() % 2 ? "min" : "max";
        std::string s = std::string(f) + "(" + Expr(depth + 1) + ", " + Expr(depth + 1);
        if (rng_() % 3 == 0) s += ", " + Leaf();
        return s + ")";
      }
      case 10: return "(" + Expr(depth + 1) + " / " + (rng_() % 2 ? "4" : "0.125") + ")";  // kExecDivPow2
      default: return "(" + Leaf() + " * " + Leaf() + " + " + Leaf() + ") * " + Leaf() + " - " + Leaf();  // chains
    }
  }
  std::string Paren(int depth) { return "(" + Expr(depth + 1) + ")"; }
  std::string Leaf() {
    static const char* const leaves[] = {"x1", "x2", "u", "lam", "x1", "x2", "lam", "0.1", "3", "2.5e-3", "pi",
                                         "1e300", "1e-300", "0", "7"};
    return leaves[rng_() % std::size(leaves)];
  }
  std::mt19937_64 rng_;
};

/// A few hundred random expressions as one program (one compilation) with many outputs.
Program RandomProgram(int count, std::uint64_t seed) {
  ExpressionCompiler c;
  for (const char* v : {"x1", "x2", "u", "lam"}) c.DeclareInput(v, {});
  RandomExpressions gen(seed);
  std::vector<ExpressionCompiler::NodeId> nodes;
  while (static_cast<int>(nodes.size()) < count) {
    try {
      nodes.push_back(c.Parse(gen.Next(), {}));
    } catch (const bounds::InputError&) {
      // a constant subexpression that is not finite, e.g. log(0): not a program
    }
  }
  return c.Compile(nodes, {false, false, false, true});
}

TEST(NativeProgramTest, RandomExpressionsAreBitForBitTheInterpreter) {
  const Program p = RandomProgram(400, 20261215);
  std::printf("random program: %d outputs, %zu instructions (%d early), %d slots\n", p.num_outputs(),
              p.code().size(), p.num_early(), p.num_slots());
  const auto start = std::chrono::steady_clock::now();
  FBV_REQUIRE_NATIVE(p);
  std::printf("compiled in %.0f ms\n", 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  nan_payload_differences = 0;
  ASSERT_NO_FATAL_FAILURE(ExpectNativeMatchesInterpreter(p, 3000, 0.0, 11));
  ASSERT_NO_FATAL_FAILURE(ExpectNativeMatchesInterpreter(p, 3000, 0.25, 12));
  ASSERT_NO_FATAL_FAILURE(ExpectNativeMatchesInterpreter(p, 1000, 1.0, 13));  // edge values only
  std::printf("NaN results with another sign or payload: %d of %d\n", nan_payload_differences,
              2 * 7000 * p.num_outputs());
}

TEST(NativeProgramTest, EvalLateReadsOnlyWhatNativeEvalStores) {
  // After a native Eval, only the slots of NativeEvalLateReads are defined in `work`; every other
  // slot is poisoned. An interpreted EvalLate must still give the interpreter's results (so it
  // reads no other slot), and the stored slots must be the interpreter's values.
  const Program p = RandomProgram(150, 99);
  FBV_REQUIRE_NATIVE(p);
  const Program interpreted = p.InterpretedCopy();
  const std::vector<bool> reads = NativeEvalLateReads(p);
  const std::size_t nslots = static_cast<std::size_t>(p.num_slots());
  std::mt19937_64 rng(5);
  const double poisons[] = {std::bit_cast<double>(0x7ff8dead0000beefull), 1.2345e300, -7.5, 0.0};
  std::vector<double> want(static_cast<std::size_t>(p.num_outputs())), got(want.size()), want2(want.size());
  for (int k = 0; k < 300; ++k) {
    std::vector<double> in{RandomInput(rng, 0.1), RandomInput(rng, 0.1), RandomInput(rng, 0.1), RandomInput(rng, 0.1)};
    std::vector<double> ref_work;
    interpreted.Eval(in.data(), want.data(), ref_work);
    std::vector<double> in2 = in;
    in2[3] = RandomInput(rng, 0.1);
    std::vector<double> ref_work2 = ref_work;
    interpreted.EvalLate(in2.data(), want2.data(), ref_work2);
    for (double poison : poisons) {
      std::vector<double> work(nslots, poison);
      p.Eval(in.data(), got.data(), work);  // native
      ASSERT_TRUE(SameBits(want, got));
      for (std::size_t s = 0; s < nslots; ++s) {
        if (reads[s]) {
          ASSERT_TRUE(SameBits({ref_work[s]}, {work[s]})) << "stored slot " << s;
        } else {
          ASSERT_EQ(Bits(work[s]), Bits(poison)) << "native Eval wrote slot " << s << " (not read by EvalLate)";
        }
      }
      std::vector<double> mixed = work;
      interpreted.EvalLate(in2.data(), got.data(), mixed);  // native Eval, interpreted EvalLate
      ASSERT_TRUE(SameBits(want2, got)) << "poison " << poison;
      p.EvalLate(in2.data(), got.data(), mixed);  // ... then native EvalLate on the same work
      ASSERT_TRUE(SameBits(want2, got));
      std::vector<double> interp_work(nslots, poison);
      interpreted.Eval(in.data(), got.data(), interp_work);  // interpreted Eval, native EvalLate
      p.EvalLate(in2.data(), got.data(), interp_work);
      ASSERT_TRUE(SameBits(want2, got));
    }
  }
  int stored = 0;
  for (bool r : reads) stored += r;
  std::printf("native Eval stores %d of %zu slots\n", stored, nslots);
}

TEST(NativeProgramDeathTest, WithoutAnAssemblerProgramsStayInterpreted) {
  // No gcc driver, `as` or `ld` on PATH: the compilation fails (it must not hang) and the
  // program stays interpreted with the reason recorded. In a child process (PATH changes).
  if (!NativeExpected()) GTEST_SKIP() << "native tier not built or FBV_NO_NATIVE";
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        setenv("PATH", "/nonexistent", 1);
        const Program p = CompileTexts({"x"}, {}, {"x*x + 1"});
        const bool compiled = p.CompileNative();
        const std::string status = p.native_status();
        std::fprintf(stderr, "status: %s\n", status.c_str());
        const bool ok = !compiled && !p.is_native() && status.rfind("interpreted: libgccjit", 0) == 0 &&
                        p.Eval(std::vector<double>{3.0})[0] == 10.0;
        std::_Exit(ok ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "status: interpreted: libgccjit");
}

TEST(NativeProgramTest, LateSlotsReadFromWorkAreOnlyEarlyOnes) {
  const ExamplePrograms e;
  const std::vector<bool> reads = NativeEvalLateReads(e.endi_G);
  const int first = e.endi_G.num_slots() - static_cast<int>(e.endi_G.code().size());
  for (int s = first + e.endi_G.num_early(); s < e.endi_G.num_slots(); ++s) EXPECT_FALSE(reads[static_cast<std::size_t>(s)]);
  EXPECT_FALSE(reads[5]);  // lam, the late input, comes from `in`
  // A program without late inputs: EvalLate only copies the outputs from work.
  const std::vector<bool> ni = NativeEvalLateReads(e.ni_L);
  int count = 0;
  for (bool r : ni) count += r;
  EXPECT_EQ(count, e.ni_L.num_outputs());
}

}  // namespace
}  // namespace fbv::clf
