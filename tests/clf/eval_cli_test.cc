// `bounds-check eval` end to end (runs FBV_BINARY_DIR/bin/bounds-check, which the full build
// produces): JSON keys and values, lossless enclosure ends, one-line errors with exit 64.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

#include "clf/endi_problem.h"

namespace fbv::clf {
namespace {

struct CliRun {
  int code = -1;
  std::string out, err;
};

const std::string kBinary = std::string(FBV_BINARY_DIR) + "/bin/bounds-check";

CliRun Exec(const std::string& args) {
  const std::string err_path = std::string(FBV_BINARY_DIR) + "/eval_cli_test_stderr.txt";
  const std::string cmd = "'" + kBinary + "' " + args + " 2>'" + err_path + "'";
  CliRun r;
  FILE* f = popen(cmd.c_str(), "r");
  if (f == nullptr) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), f)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(f);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_path);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

class EvalCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kBinary)) << kBinary << " is not built (build the bounds-check target)";
  }
};

TEST_F(EvalCliTest, PointJsonHasLMinimisersDecayAndInput) {
  const CliRun r = Exec("eval --problem endi --x \"-1,0.5,0.2,0.1,0.1\" --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["L"].get<double>(), 3.0534730820557316, 2e-15);
  ASSERT_EQ(j["lambda_minimizers"].size(), 1u);
  EXPECT_NEAR(j["lambda_minimizers"][0].get<double>(), 1.7585292610962780, 1e-12);
  EXPECT_EQ(j["u"].size(), 2u);
  EXPECT_GT(j["w"].get<double>(), 0.0);
  const CliRun d = Exec("eval --problem endi --x 0,0,1,0,0 --json -");
  ASSERT_EQ(d.code, 0);
  const auto jd = nlohmann::json::parse(d.out);
  EXPECT_TRUE(jd["lambda_degenerate"].get<bool>());
  EXPECT_NEAR(jd["L"].get<double>(), 4.0, 1e-15);
}

TEST_F(EvalCliTest, BoxJsonIsTheLosslessRigorousEnclosure) {
  const CliRun r = Exec("eval --problem endi --box \"-1.01:-0.99,0.49:0.51,0.19:0.21,0.09:0.11,0.09:0.11\" --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double lo = j["L"]["lo"].get<double>(), hi = j["L"]["hi"].get<double>();
  EXPECT_LE(lo, 3.0534730820557316);
  EXPECT_GE(hi, 3.0534730820557316);
  // The printed ends are exactly the library's enclosure of the same (outward-parsed) box.
  const auto box = j["box"];
  bounds::IVec b(5);
  for (int i = 0; i < 5; ++i) b[i] = bounds::Interval(box[i][0].get<double>(), box[i][1].get<double>());
  EXPECT_LE(b[0].lower(), -1.01);
  const bounds::Interval L = EndiProblem().EncloseL(b);
  EXPECT_EQ(lo, L.lower());
  EXPECT_EQ(hi, L.upper());
}

TEST_F(EvalCliTest, JsonFileAndReadableSummary) {
  const std::string path = std::string(FBV_BINARY_DIR) + "/eval_cli_test.json";
  std::filesystem::remove(path);
  const CliRun r = Exec("eval --problem e5 --x 0.3,0.4,-0.5 --json '" + path + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream f(path);
  const auto j = nlohmann::json::parse(f);
  EXPECT_NEAR(j["L"].get<double>(), 0.25, 1e-15);
  EXPECT_NEAR(j["w"].get<double>(), 0.7, 1e-14);
  const CliRun s = Exec("eval --problem endi --x -1,0.5,0.2,0.1,0.1");
  ASSERT_EQ(s.code, 0);
  EXPECT_NE(s.out.find("L(x) = 3.05347308205573"), std::string::npos) << s.out;
}

TEST_F(EvalCliTest, BadInputGivesAOneLineErrorNamingTheProblemAndExit64) {
  for (const std::string& args :
       {std::string("eval --problem endi --x 1,2,3 --json -"), std::string("eval --problem endi --x 1,2,x,4,5"),
        std::string("eval --problem endi --box 1:2,0:1 --json -"), std::string("eval --problem endi --box 2:1,0,0,0,0"),
        std::string("eval --problem endi --x 1,2,3,4,5 --frobnicate"), std::string("eval --problem endi"),
        std::string("eval --problem endi --x nan,0,0,0,0")}) {
    const CliRun r = Exec(args);
    EXPECT_EQ(r.code, 64) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("endi"), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(r.err.find("bounds-check: "), 0u) << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
  const CliRun u = Exec("eval --problem nosuch --x 1");
  EXPECT_EQ(u.code, 64);
  EXPECT_NE(u.err.find("nosuch"), std::string::npos);
}

}  // namespace
}  // namespace fbv::clf
