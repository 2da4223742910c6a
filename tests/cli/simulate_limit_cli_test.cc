// `bounds-check simulate --find-limit` and `--noise worst-case` (verify/empirical_limit.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/test_utilities/cli_runner.h"

namespace fbv {
namespace {

// E1: the limit is (s - ebar) / qbar = (0.4 - 0.05) / 0.1 = 3.5 (verify/empirical_limit.h).
TEST(SimulateLimitCliTest, FindsTheE1DeltaLimitAndWritesTheEmpiricalJson) {
  const std::string json = ::testing::TempDir() + "/fbv_limit_e1.json";
  std::string out;
  ASSERT_EQ(test::RunCli("simulate --problem e1 --find-limit delta --ebar 0.05 --qbar 0.1 --T 40 "
                         "--runs 2 --threads 1 --json " + json, &out), 0) << out;
  EXPECT_NE(out.find("empirical delta limit of obc on e1 (worst-case noise"), std::string::npos) << out;
  const nlohmann::json doc = nlohmann::json::parse(test::ReadFile(json));
  EXPECT_EQ(doc["kind"], "empirical-limit");
  const double limit = doc["empirical"]["delta_limit"].get<double>();
  EXPECT_LE(limit, 3.5 + 1e-9);
  EXPECT_GE(limit, 3.5 * (1 - 1e-3));
  EXPECT_TRUE(doc["empirical"]["ebar_limit"].is_null());
  EXPECT_EQ(doc["empirical"]["noise"], "worst-case");
  EXPECT_EQ(doc["empirical"]["runs"], 2);
  EXPECT_EQ(doc["empirical"]["seed"], 1);
  EXPECT_TRUE(doc["bracketed"].get<bool>());
  std::filesystem::remove(json);
}

TEST(SimulateLimitCliTest, PrintsTheTargetCountAndRejectsBadNames) {
  std::string out;
  ASSERT_EQ(test::RunCli("simulate --problem e1 --runs 3 --T 10 --delta 0.5 --ebar 0.05 --qbar 0.1 "
                         "--noise worst-case", &out), 0) << out;
  EXPECT_NE(out.find("reached B_s (s = 0.4"), std::string::npos) << out;
  EXPECT_NE(out.find("3/3 runs"), std::string::npos) << out;
  EXPECT_NE(test::RunCli("simulate --problem e1 --noise worst", &out), 0);
  EXPECT_NE(out.find("--noise"), std::string::npos) << out;
  EXPECT_NE(test::RunCli("simulate --problem e1 --find-limit qbar", &out), 0);
  EXPECT_NE(out.find("--find-limit"), std::string::npos) << out;
}

}  // namespace
}  // namespace fbv
