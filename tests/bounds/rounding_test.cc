#include <gtest/gtest.h>

#include <cfenv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "bounds/interval.h"

namespace fbv::bounds {
namespace {

// The self-test covers 1/3, ten times 0.1, sqrt(2) (tightest enclosures, exact hex values),
// cos(pi_d) and [1,2] * NaN, for literal and run-time operands, for Interval and for FastInterval
// inside an UpwardScope. A build without -frounding-math (or with -ffast-math) fails it: checked
// by hand with g++ -O3 on this file's library (1/3 came out as a point, and ten 0.1 as a point).
TEST(RoundingSelfTest, PassesInThisBuild) { EXPECT_EQ(RoundingSelfTest(), ""); }

TEST(RoundingSelfTest, FailsWhenEnteredInTheWrongRoundingMode) {
  std::fesetround(FE_UPWARD);
  const std::string upward = RoundingSelfTest();
  std::fesetround(FE_TONEAREST);
  EXPECT_NE(upward, "");
  EXPECT_EQ(RoundingSelfTest(), "");
}

TEST(RoundingSelfTest, IntervalOperationsRestoreRoundToNearest) {
  using std::exp, std::sin, std::sqrt;
  volatile double v = 0.7;
  const double vd = v;
  const Interval x(vd);
  const Interval y = exp(x) + sin(x) * sqrt(x) / Exact(1, 3);
  EXPECT_EQ(std::fegetround(), FE_TONEAREST);
  EXPECT_LT(y.lower(), y.upper());
}

TEST(RoundingSelfTest, CompileFlagsArePublicOnTheLibrary) {
  // -frounding-math reaches this test through fbv::bounds (PUBLIC); GCC defines no macro for it,
  // but folding 1.0/3.0 in round-to-nearest would make the upper end equal to the lower end.
  const Interval third = Interval(1.0) / Interval(3.0);
  EXPECT_EQ(third.upper(), std::nextafter(third.lower(), 1.0));
#ifdef __FAST_MATH__
  ADD_FAILURE() << "compiled with -ffast-math";
#endif
#ifdef __FINITE_MATH_ONLY__
  EXPECT_EQ(__FINITE_MATH_ONLY__, 0);
#endif
}

/// Runs a command, returning its exit status and (in *output) its combined output.
int RunCommand(const std::string& command, std::string* output) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof(buf), pipe)) output->append(buf, n);
  return pclose(pipe);
}

TEST(RoundingSelfTest, ConfigurationRefusesFastMath) {
  // Configuring the project with -ffast-math must stop with a clear message (CMakeLists.txt).
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("fbv_fast_math_check_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  for (const char* flags : {"-O2 -ffast-math", "-Ofast"}) {
    std::string out;
    const int status = RunCommand("cmake -S '" FBV_SOURCE_DIR "' -B '" + dir.string() + "' -DCMAKE_CXX_FLAGS='" + flags +
                               "' -DFBV_BUILD_TESTS=OFF -DFBV_BUILD_BENCH=OFF",
                           &out);
    EXPECT_NE(status, 0) << "cmake accepted " << flags << ":\n" << out;
    EXPECT_NE(out.find("breaks outward rounding"), std::string::npos) << out;
    std::filesystem::remove_all(dir);
  }
}

}  // namespace
}  // namespace fbv::bounds
