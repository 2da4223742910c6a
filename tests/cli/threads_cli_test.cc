// One CLI convention (issue 13, item 6): `--threads N` is accepted by every subcommand that has
// been given it (eval, verify, report, reproduce) with the same validation, and problem files'
// new keys work end to end.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/test_utilities/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using fbv::test::RunCli;

class ThreadsCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(fbv::test::kBoundsCheck)) GTEST_SKIP() << "bounds-check is not built";
    dir_ = fs::temp_directory_path() / ("fbv_threads_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

TEST_F(ThreadsCliTest, EvalAcceptsThreads) {
  std::string out;
  EXPECT_EQ(RunCli("eval --problem e1 --x 0.3 --threads 2", &out), 0) << out;
  EXPECT_EQ(RunCli("eval --problem e1 --x 0.3 --threads 0", &out), 64) << out;
  EXPECT_NE(out.find("--threads"), std::string::npos) << out;
  EXPECT_EQ(RunCli("eval --problem e1 --x 0.3 --threads two", &out), 64) << out;
}

TEST_F(ThreadsCliTest, VerifyAcceptsThreads) {
  std::string out;
  const int code = RunCli("verify --problem e1 --samples 30 --constants sampled -q --threads 1", &out);
  EXPECT_TRUE(code == 0 || code == 1 || code == 2) << code << out;
  EXPECT_EQ(out.find("not expected"), std::string::npos) << out;
  EXPECT_EQ(RunCli("verify --problem e1 --threads 100000", &out), 64) << out;
  EXPECT_NE(out.find("--threads"), std::string::npos) << out;
}

TEST_F(ThreadsCliTest, ReportAcceptsThreads) {
  const std::string json = (dir_ / "e.json").string();
  std::string out;
  ASSERT_EQ(RunCli("--problem e1 -q --json " + json, &out), 0) << out;
  const std::string html = (dir_ / "e.html").string();
  EXPECT_EQ(RunCli("report " + json + " -o " + html + " --threads 4 -q", &out), 0) << out;
  EXPECT_TRUE(fs::exists(html));
  EXPECT_EQ(RunCli("report " + json + " -o " + html + " --threads -1", &out), 64) << out;
}

TEST_F(ThreadsCliTest, ReproduceAcceptsThreads) {
  std::string out;
  EXPECT_EQ(RunCli("reproduce --runs 1 --T 0.5 --threads 1 -q", &out), 0) << out;
  EXPECT_EQ(RunCli("reproduce --threads 0", &out), 64) << out;
  EXPECT_NE(out.find("--threads"), std::string::npos) << out;
}

TEST_F(ThreadsCliTest, QuadraticClfAndInwardInputBoxFromTheCommandLine) {
  const fs::path file = dir_ / "pend.yaml";
  std::ofstream(file) << "name: pend\nstate: [x1, x2]\ninput: [u]\ninput_box: [[-0.9, 0.9]]\n"
                         "dynamics: [x2, -0.5*sin(x1) + u]\nclf:\n  quadratic: [[1, 0.5], [0.5, 1]]\n"
                         "defaults: {S: 1, s: 0.4, ehat: 0.04, qhat: 0.04}\n";
  std::string out;
  EXPECT_EQ(RunCli("eval --problem " + file.string() + " --x 0.3,0.1", &out), 0) << out;
  // L(0.3, 0.1) = 0.09 + 0.03 + 0.01 = 0.13.
  EXPECT_NE(out.find("0.13"), std::string::npos) << out;
  std::ofstream(file) << "name: pend\nstate: [x1, x2]\ninput: [u]\ninput_box: [[-1, 1]]\n"
                         "dynamics: [x2, -0.5*sinh(x1) + u]\nclf:\n  expression: x1**2 + x2^2\n";
  EXPECT_EQ(RunCli("eval --problem " + file.string() + " --x 0.3,0.1", &out), 65) << out;
  EXPECT_NE(out.find("pend.yaml:5:"), std::string::npos) << out;
  EXPECT_NE(out.find("functions: sin, cos"), std::string::npos) << out;
}

}  // namespace
