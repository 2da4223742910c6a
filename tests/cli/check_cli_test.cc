// End-to-end runs of the main job: exit codes, the JSON document's keys, usage errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

const std::string kBinary = std::string(FBV_BINARY_DIR) + "/bin/bounds-check";

int RunCli(const std::string& args, std::string* out = nullptr) {
  const std::string log = ::testing::TempDir() + "/check_cli_out.txt";
  const int status = std::system((kBinary + " " + args + " > " + log + " 2>&1").c_str());
  if (out) {
    std::ifstream f(log);
    out->assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  return WEXITSTATUS(status);
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

TEST(CheckCliTest, E1ObcIsCertifiedAndWritesTheDocument) {
  const std::string json = ::testing::TempDir() + "/e1_obc.json";
  std::string out;
  ASSERT_EQ(RunCli("--method obc --problem e1 --budget-seconds 5 --json " + json, &out), 0) << out;
  const nlohmann::json j = ReadJson(json);
  EXPECT_EQ(j["command"], "certify");
  EXPECT_EQ(j["schema_version"], 1);
  EXPECT_EQ(j["verdict"], "CERTIFIED");
  for (const char* q : {"Lhat", "Sstar", "Lhatstar", "LipL", "Lipf", "Mtilde", "shat", "lhat", "sstar", "wbar"}) {
    ASSERT_TRUE(j["quantities"].contains(q)) << q;
    for (const char* k : {"lo", "hi", "witness", "rigorous_side"}) EXPECT_TRUE(j["quantities"][q].contains(k)) << q << "." << k;
    EXPECT_LE(j["quantities"][q]["lo"].get<double>(), j["quantities"][q]["hi"].get<double>()) << q;
  }
  for (const char* m : {"obc", "dia", "infc"})
    for (const char* col : {"paper", "provable"})
      for (const char* k : {"ebar", "qbar", "delta"}) EXPECT_TRUE(j["bounds"][m][col].contains(k)) << m << col << k;
  EXPECT_TRUE(j["errata"].is_array());
  EXPECT_EQ(j["problem"]["name"], "e1");
  EXPECT_TRUE(j["provenance"].contains("git_commit"));
  EXPECT_GT(j["certified"]["ebar"].get<double>(), 0.0);
  // The printed table says CERTIFIED too.
  EXPECT_NE(out.find("verdict: CERTIFIED"), std::string::npos) << out;
}

TEST(CheckCliTest, DiaIsInconclusiveWithP1) {
  std::string out;
  EXPECT_EQ(RunCli("--method dia --problem e1 --budget-seconds 3", &out), 2) << out;
  EXPECT_NE(out.find("no certified (r, delta)"), std::string::npos) << out;
}

TEST(CheckCliTest, UsageErrorsExit64) {
  std::string out;
  EXPECT_EQ(RunCli("--method obc --problem e1 --S abc", &out), 64) << out;
  EXPECT_EQ(RunCli("--method obc --problem e1 --S 0.3 --s 0.4", &out), 64) << out;
  EXPECT_EQ(RunCli("--method mpc --problem e1", &out), 64) << out;
  EXPECT_EQ(RunCli("--method obc --problem no-such-problem", &out), 64) << out;
}

}  // namespace
