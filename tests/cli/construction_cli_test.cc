// --construction on the main command: the registered ids and best are accepted, anything else is
// a usage error naming them; the JSON carries one `certificates` entry per construction run, valid
// against docs/result_schema.json, and the text output lists them side by side.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "reports/result_schema.h"
#include "tests/test_utilities/cli_runner.h"

namespace {

using fbv::test::ReadJson;
using fbv::test::RunCli;

TEST(ConstructionCliTest, PaperGivesOneCertificateWithTheDocumentsVerdict) {
  const std::string json = ::testing::TempDir() + "/e1_paper.json";
  std::string out;
  ASSERT_EQ(RunCli("--method obc --problem e1 --construction paper --max-boxes 100000 --json " + json, &out), 0) << out;
  const nlohmann::json j = ReadJson(json);
  EXPECT_EQ(j["construction"], "paper");
  EXPECT_EQ(j["chosen"], "paper");
  EXPECT_EQ(j["schema_version"], 1);
  EXPECT_EQ(j["schema_minor"], 1);
  ASSERT_EQ(j["certificates"].size(), 1u);
  const nlohmann::json& c = j["certificates"][0];
  EXPECT_EQ(c["construction"], "paper");
  EXPECT_EQ(c["method"], "obc");
  EXPECT_EQ(c["verdict"], j["verdict"]);
  EXPECT_EQ(c["reason"], j["reason"]);
  // The entry's delta is the document's delta; the certified block takes its upper end.
  EXPECT_EQ(c["delta"], j["parameters"]["delta"]);
  EXPECT_EQ(c["delta"]["hi"], j["certified"]["delta"]);
  EXPECT_EQ(c["ebar"]["lo"], j["certified"]["ebar"]);
  EXPECT_TRUE(c["region"]["c"].is_null());
  EXPECT_TRUE(c["region"]["ell"].is_null());
  EXPECT_EQ(c["region"]["S"], j["parameters"]["S"]);
  EXPECT_TRUE(c["counterexample"].is_null());
  EXPECT_EQ(c["quantities"]["wbar"], j["quantities"]["wbar"]);
  EXPECT_EQ(c["quantities"]["A2"], j["quantities"]["A2"]);
  EXPECT_EQ(c["budget"]["reproducible"], true);
  EXPECT_TRUE(c["budget"]["stopped_by"] == "converged" || c["budget"]["stopped_by"] == "boxes") << c["budget"];
  EXPECT_EQ(c["findings"], j["findings"]);
  std::string errors;
  for (const auto& v : fbv::reports::ValidateAgainstSchema(j, fbv::reports::ResultSchema()))
    errors += v.pointer + ": " + v.message + "\n";
  EXPECT_EQ(errors, "");
  // The text output has the side-by-side table with the deciding row marked.
  EXPECT_NE(out.find("constructions (--construction paper; * decides the verdict)"), std::string::npos) << out;
  EXPECT_NE(out.find("* paper         CERTIFIED"), std::string::npos) << out;
}

TEST(ConstructionCliTest, PaperIsTheDefault) {
  const std::string json = ::testing::TempDir() + "/e1_default.json";
  std::string out;
  RunCli("--method obc --problem e1 --max-boxes 100000 --json " + json, &out);
  const nlohmann::json j = ReadJson(json);
  EXPECT_EQ(j["construction"], "paper");
  ASSERT_EQ(j["certificates"].size(), 1u);
  EXPECT_EQ(j["certificates"][0]["construction"], "paper");
}

TEST(ConstructionCliTest, BestRunsEveryRegisteredConstruction) {
  const std::string json = ::testing::TempDir() + "/e1_best.json";
  std::string out;
  const int code = RunCli("--method obc --problem e1 --construction best --max-boxes 100000 --json " + json, &out);
  const nlohmann::json j = ReadJson(json);
  EXPECT_EQ(j["construction"], "best");
  ASSERT_EQ(j["certificates"].size(), 3u) << out;  // paper, sublevel, local
  EXPECT_EQ(j["certificates"][0]["construction"], "paper");  // the reference row first
  bool chosen_found = false;
  for (const auto& c : j["certificates"])
    if (c["construction"] == j["chosen"]) {
      chosen_found = true;
      EXPECT_EQ(c["verdict"], j["verdict"]);
    }
  EXPECT_TRUE(chosen_found);
  EXPECT_EQ(code, j["verdict"] == "CERTIFIED" ? 0 : j["verdict"] == "REFUTED" ? 1 : 2) << out;
}

TEST(ConstructionCliTest, AnUnknownConstructionIsAUsageErrorNamingTheRegisteredOnes) {
  std::string out;
  EXPECT_EQ(RunCli("--method obc --problem e1 --construction ballistic", &out), 64) << out;
  EXPECT_NE(out.find("--construction"), std::string::npos) << out;
  EXPECT_NE(out.find("paper"), std::string::npos) << out;
  EXPECT_NE(out.find("'ballistic'"), std::string::npos) << out;
}

TEST(ConstructionCliTest, HelpDocumentsTheOption) {
  std::string out;
  EXPECT_EQ(RunCli("--help", &out), 0) << out;
  EXPECT_NE(out.find("--construction"), std::string::npos) << out;
  EXPECT_NE(out.find("best"), std::string::npos) << out;
}

}  // namespace

#include "reports/html_sections.h"
#include "reports/report.h"

namespace {

TEST(ConstructionCliTest, ReportsRenderAnyConstructionFromTheGenericEntry) {
  // A construction the report code has never heard of, with levels and a counterexample.
  nlohmann::json doc = {{"command", "certify"}, {"schema_version", 1}, {"verdict", "CERTIFIED"},
                        {"construction", "best"}, {"chosen", "banded"}};
  const nlohmann::json e = {{"lo", 0.25}, {"hi", 0.25}};
  doc["certificates"] = nlohmann::json::array(
      {{{"construction", "paper"}, {"verdict", "REFUTED"}, {"reason", "no-decay-direction"}, {"method", "obc"},
        {"region", {{"S", e}, {"s", e}, {"c", nullptr}, {"ell", nullptr}}}, {"delta", e}, {"ebar", nullptr},
        {"qbar", nullptr}, {"controller", "OBC"},
        {"counterexample", {{"x", {0.9}}, {"L", {{"lo", 49.9}, {"hi", 49.9}}}, {"in_band", false}}},
        {"quantities", {{"wbar", {{"lo", -1.0}, {"hi", -0.5}, {"rigorous_side", "lower"}}}}},
        {"findings", nlohmann::json::array({{{"check", "decay"}, {"verdict", "REFUTED"}, {"reason", "no-decay-direction"}}})}},
       {{"construction", "banded"}, {"title", "A band construction"}, {"verdict", "CERTIFIED"}, {"reason", ""},
        {"method", "obc"}, {"region", {{"S", e}, {"s", e}, {"c", {{"lo", 3.5}, {"hi", 3.5}}}, {"ell", e}}},
        {"delta", {{"lo", 0.125}, {"hi", 0.125}}}, {"ebar", e}, {"qbar", e}, {"controller", "the band controller"},
        {"counterexample", nullptr}, {"quantities", nlohmann::json::object()}, {"findings", nlohmann::json::array()}}});
  const std::string html = fbv::reports::RenderHtml(doc);
  EXPECT_NE(html.find("<section id=\"constructions\">"), std::string::npos);
  EXPECT_NE(html.find("banded (decides the verdict)"), std::string::npos);
  EXPECT_NE(html.find("A band construction"), std::string::npos);
  EXPECT_NE(html.find("the band controller"), std::string::npos);
  EXPECT_NE(html.find("region c"), std::string::npos);
  EXPECT_NE(html.find("in_band"), std::string::npos);
  EXPECT_NE(html.find("3.5"), std::string::npos);
  // The keys are rendered by the section, not dumped under "Other data".
  const std::string other = fbv::reports::HtmlOtherSection(doc);
  EXPECT_EQ(other.find("certificates"), std::string::npos) << other;
  const std::string md = fbv::reports::RenderMarkdown(doc);
  EXPECT_NE(md.find("## Constructions"), std::string::npos) << md;
  EXPECT_NE(md.find("The verdict is that of banded."), std::string::npos) << md;
  EXPECT_NE(md.find("| banded | CERTIFIED |"), std::string::npos) << md;
  EXPECT_NE(md.find("| paper | REFUTED | no-decay-direction |"), std::string::npos) << md;
}

}  // namespace
