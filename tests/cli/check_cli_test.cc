// End-to-end runs of the main job: exit codes, the JSON document's keys, usage errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/test_utilities/cli_runner.h"

namespace {

using fbv::test::ReadJson;
using fbv::test::RunCli;


TEST(CheckCliTest, E1ObcIsCertifiedAndWritesTheDocument) {
  const std::string json = ::testing::TempDir() + "/e1_obc.json";
  std::string out;
  ASSERT_EQ(RunCli("--method obc --problem e1 --max-boxes 100000 --json " + json, &out), 0) << out;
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
  EXPECT_EQ(RunCli("--method dia --problem e1 --max-boxes 100000", &out), 2) << out;
  EXPECT_NE(out.find("no certified (r, delta)"), std::string::npos) << out;
}

TEST(CheckCliTest, UsageErrorsExit64) {
  std::string out;
  EXPECT_EQ(RunCli("--method obc --problem e1 --S abc", &out), 64) << out;
  EXPECT_EQ(RunCli("--method obc --problem e1 --S 0.3 --s 0.4", &out), 64) << out;
  EXPECT_EQ(RunCli("--method mpc --problem e1", &out), 64) << out;
  EXPECT_EQ(RunCli("--method obc --problem no-such-problem", &out), 64) << out;
}

// Issue 11 item 8: two identical runs of the main job on ENDI gave Lhat upper ends from 10.9 to
// 18.7, because the searches stopped on the clock. Under --max-boxes (no --budget-seconds) two
// runs and a --serial run print the same quantity enclosures, each says which budget stopped it,
// and the document says the result is reproducible.
TEST(CheckCliTest, MaxBoxesGivesIdenticalQuantitiesOnEveryRunAndWithOneThread) {
  const std::string dir = ::testing::TempDir();
  std::string out;
  const std::string args = "--method obc --problem endi --max-boxes 1500 --quiet --json ";
  ASSERT_EQ(RunCli(args + dir + "/endi_boxes_a.json", &out), 1) << out;  // REFUTED
  ASSERT_EQ(RunCli(args + dir + "/endi_boxes_b.json", &out), 1) << out;
  ASSERT_EQ(RunCli("--serial " + args + dir + "/endi_boxes_serial.json", &out), 1) << out;
  const nlohmann::json a = ReadJson(dir + "/endi_boxes_a.json");
  EXPECT_EQ(a["budget"]["mode"], "boxes");
  EXPECT_EQ(a["budget"]["max_boxes_per_search"], 1500);
  EXPECT_TRUE(a["budget"]["seconds"].is_null());
  EXPECT_EQ(a["budget"]["reproducible"], true);
  EXPECT_TRUE(a["budget"]["stopped_by_seconds"].empty());
  int box_stops = 0;
  for (const char* q : {"Lhat", "Sstar", "Lhatstar", "LipL", "Lipf", "Mtilde", "shat", "lhat", "sstar", "wbar"}) {
    const std::string by = a["quantities"][q]["stopped_by"];
    EXPECT_NE(by, "seconds") << q;
    box_stops += by == "boxes";
    if (a["quantities"][q]["stop"] == "box-limit") EXPECT_EQ(by, "boxes") << q;
  }
  EXPECT_GT(box_stops, 0);  // the budget mattered: the comparison below is not of converged values only
  for (const char* other : {"/endi_boxes_b.json", "/endi_boxes_serial.json"}) {
    const nlohmann::json b = ReadJson(dir + other);
    ASSERT_EQ(a["quantities"].size(), b["quantities"].size()) << other;
    for (auto it = a["quantities"].begin(); it != a["quantities"].end(); ++it) {
      const nlohmann::json& qa = it.value();
      const nlohmann::json& qb = b["quantities"][it.key()];
      for (const char* k : {"lo", "hi", "witness", "boxes", "stop", "stopped_by"})
        EXPECT_EQ(qa[k], qb[k]) << other << " " << it.key() << "." << k;
    }
    EXPECT_EQ(a["counterexample"], b["counterexample"]) << other;
    EXPECT_EQ(a["verdict"], b["verdict"]) << other;
    EXPECT_EQ(a["parameters"], b["parameters"]) << other;
  }
}

// Boxes first, seconds second: with both budgets the clock is on again, and the document says so.
TEST(CheckCliTest, MaxBoxesWithBudgetSecondsKeepsTheClockAndReportsIt) {
  const std::string json = ::testing::TempDir() + "/e1_both.json";
  std::string out;
  ASSERT_EQ(RunCli("--method obc --problem e1 --max-boxes 100000 --budget-seconds 30 --json " + json, &out), 0) << out;
  const nlohmann::json j = ReadJson(json);
  EXPECT_EQ(j["budget"]["mode"], "boxes and seconds");
  EXPECT_EQ(j["budget"]["seconds"], 30.0);
  EXPECT_NE(out.find("stopped by "), std::string::npos) << out;
  EXPECT_NE(out.find("budget: 100000 boxes per search, 30 s"), std::string::npos) << out;
  EXPECT_EQ(RunCli("--method obc --problem e1 --max-boxes 0", &out), 64) << out;
  EXPECT_NE(out.find("--max-boxes"), std::string::npos) << out;
}

}  // namespace
