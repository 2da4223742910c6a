// End-to-end runs of `bounds-check verify`: a check whose hypotheses fail is "not checked", never
// counted as holding (exit 2 when no provable row was checked), and the certified constants live
// on the main job's balls (issue 11, item 3).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/test_utilities/cli_runner.h"

namespace {

using fbv::test::ReadJson;
using fbv::test::RunCli;

const std::string kExamples = std::string(FBV_SOURCE_DIR) + "/examples/";

// On endi the certified constants fail (Sstar is not enclosed) and the sampled estimate of wbar is
// about -1e7: every decay bound -beta delta wbar is then a large positive number. Nothing may
// count as checked: exit 2, every provable row "not-checked", the failed hypothesis printed with
// its value (wbar = -9.99e+06, not 9.99e+06 <= 0), and the reason the certified constants failed.
TEST(VerifyCliTest, EndiWithDefaultSampledConstantsChecksNothingAndExits2) {
  const std::string json = ::testing::TempDir() + "/verify_endi.json";
  std::string out;
  ASSERT_EQ(RunCli("verify --problem endi --samples 300 --json " + json, &out), 2) << out;
  const nlohmann::json doc = ReadJson(json);
  const nlohmann::json& k = doc["constants"];
  ASSERT_FALSE(k["certified"].get<bool>()) << k.dump();
  ASSERT_LT(k["wbar"].get<double>(), 0.0) << "the scenario of the issue: a negative sampled wbar";
  // Which quantity failed and why.
  EXPECT_NE(k["certified_unavailable"].get<std::string>().find("Sstar not finite"), std::string::npos) << k.dump();
  EXPECT_NE(out.find("certified constants unavailable (Sstar not finite"), std::string::npos) << out;

  EXPECT_EQ(doc["summary"]["outcome"], "not-checked");
  EXPECT_EQ(doc["summary"]["exit_code"], 2);
  EXPECT_EQ(doc["summary"]["provable_rows_held"], 0);
  EXPECT_GT(doc["summary"]["provable_rows_not_checked"].get<int>(), 5);
  int provable = 0;
  for (const nlohmann::json& c : doc["checks"]) {
    const std::string name = c["name"].get<std::string>() + " (" + c["version"].get<std::string>() + ")";
    EXPECT_NE(c["status"], "held") << name;  // no row says anything at these constants
    if (c["version"] == "provable") {
      ++provable;
      EXPECT_EQ(c["status"], "not-checked") << name;
      EXPECT_FALSE(c["status_reason"].get<std::string>().empty()) << name;
    }
    // A row whose bound contains wbar needs wbar > 0.
    if (c["inequality"].get<std::string>().find("wbar") != std::string::npos) {
      EXPECT_FALSE(c["hypotheses_met"].get<bool>()) << name;
      const std::string h = c["hypotheses"].get<std::string>();
      EXPECT_NE(h.find("wbar > 0: wbar = -"), std::string::npos) << name << ": " << h;
      EXPECT_NE(c["status_reason"].get<std::string>().find("wbar > 0: wbar = -"), std::string::npos) << name;
    }
  }
  EXPECT_GE(provable, 9);
  EXPECT_EQ(doc["summary"]["rows_not_checked"].size(), doc["checks"].size());
  // The text: the rows say NOT CHECKED, the sign is right, the summary says nothing was checked.
  EXPECT_EQ(out.find("wbar > 0: 9"), std::string::npos) << out;
  EXPECT_NE(out.find("NOT CHECKED"), std::string::npos) << out;
  EXPECT_EQ(out.find("NO VIOLATION"), std::string::npos) << out;
  EXPECT_NE(out.find("verify obc on endi: NOTHING CHECKED: none of the "), std::string::npos) << out;
  EXPECT_NE(out.find("; exit 2\n"), std::string::npos) << out;
}

// With an explicit --delta, verify's certified constants are the main job's quantities on the
// main job's balls: Rc = Sstar.hi + ehat + qhat, not a ball enlarged by delta Mtilde and by the
// DiA and InfC terms (which gave Rc = 1.96 and wbar = -4.08 here where the main job certified
// wbar >= 1.12e-3 on Rc = 1.83). The pendulum's searches converge, so both runs agree exactly.
TEST(VerifyCliTest, ExplicitDeltaUsesTheMainJobsBalls) {
  const std::string problem = kExamples + "pendulum.yaml";
  const std::string main_json = ::testing::TempDir() + "/pendulum_main.json";
  const std::string verify_json = ::testing::TempDir() + "/pendulum_verify.json";
  std::string out;
  RunCli("--method obc --problem " + problem + " --delta 0.1 --budget-seconds 4 --json " + main_json, &out);
  const nlohmann::json m = ReadJson(main_json);
  const int code = RunCli("verify --problem " + problem + " --delta 0.1 --budget-seconds 4 --samples 60 --json " +
                              verify_json, &out);
  const nlohmann::json v = ReadJson(verify_json);
  const nlohmann::json& k = v["constants"];
  ASSERT_TRUE(k["certified"].get<bool>()) << k.dump() << out;
  const nlohmann::json& q = m["quantities"];
  // The radius the certificate stands on: Sstar, or Sreach where Sstar is not enclosed (the
  // pendulum's cross term x1 x2, docs/theory.md 2.3.2).
  const char* radius = q["Sstar"].value("informational", false) ? "Sreach" : "Sstar";
  for (const char* name : {"Lhat", radius, "wbar", "sstar", "LipL", "Mtilde"})
    ASSERT_EQ(q[name]["stop"] == "converged" || q[name]["stop"] == "decided", true) << name << ": " << q[name].dump();
  EXPECT_EQ(k["Rc"].get<double>(), m["parameters"]["Rc"].get<double>());
  EXPECT_EQ(k["Sstar"].get<double>(), q[radius]["hi"].get<double>());
  EXPECT_EQ(k["sstar"].get<double>(), q["sstar"]["lo"].get<double>());
  EXPECT_EQ(k["wbar"].get<double>(), q["wbar"]["lo"].get<double>());
  EXPECT_EQ(k["LipL"].get<double>(), q["LipL"]["hi"].get<double>());
  EXPECT_EQ(k["Mtilde"].get<double>(), q["Mtilde"]["hi"].get<double>());
  EXPECT_GT(k["wbar"].get<double>(), 1e-3);
  // delta Mtilde = 0.216 exceeds the ball's margin ehat + qhat = 0.1 (the main job: H4 and the
  // Sstar shell fail): the rows that use the constants are not checked, and none counts as held.
  EXPECT_EQ(code, 2) << out;
  for (const nlohmann::json& c : v["checks"])
    if (c["version"] == "provable") EXPECT_EQ(c["status"], "not-checked") << c["name"];
}

}  // namespace
