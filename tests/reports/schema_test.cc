// docs/result_schema.json: its version, the copy compiled into the library, and the fixture
// documents validated against it with reports/result_schema.h (the subset of JSON Schema the file
// uses: type, enum, const, required, properties, additionalProperties, items, $ref to #/$defs,
// allOf, if/then/else).
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "reports/result_schema.h"
#include "tests/reports/report_test_utilities.h"

namespace fbv::reports {
namespace {

using nlohmann::json;

const json& Schema() { return ResultSchema(); }

/// "pointer: problem" for each violation of the schema by `doc` (reports/result_schema.h).
std::vector<std::string> Errors(const json& doc) {
  std::vector<std::string> errors;
  for (const SchemaViolation& v : ValidateAgainstSchema(doc, Schema())) errors.push_back(v.pointer + ": " + v.message);
  return errors;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += e + "\n";
  return s;
}

TEST(ResultSchemaTest, HasAVersionAndDefinitionsForEveryCommand) {
  EXPECT_EQ(Schema()["schema_version"], 1);
  for (const char* c : {"certify", "verify", "simulate", "reproduce", "enclosure", "interval", "problem_object", "provenance", "curve"}) {
    EXPECT_TRUE(Schema()["$defs"].contains(c)) << c;
  }
  EXPECT_EQ(Schema()["required"], json({"command", "schema_version"}));
}

TEST(ResultSchemaTest, TheCompiledInSchemaIsDocsResultSchemaJson) {
  EXPECT_EQ(Schema(), json::parse(test::ReadText(std::string(FBV_SOURCE_DIR) + "/docs/result_schema.json")));
}

TEST(ResultSchemaTest, PointersAreEscapedAndElseBranchesApply) {
  const json schema = json::parse(R"({"type": "object", "properties": {"a/b~c": {"type": "array", "items": {"type": "integer"}}},
    "if": {"required": ["x"]}, "then": {"properties": {"x": {"const": 1}}}, "else": {"required": ["y"]}})");
  const json doc = json::parse(R"({"a/b~c": [1, 2.5, "3"], "x": 2})");
  std::vector<std::string> got;
  for (const SchemaViolation& v : ValidateAgainstSchema(doc, schema)) got.push_back(v.pointer + ": " + v.message);
  EXPECT_EQ(Join(got), "/a~1b~0c/1: expected type \"integer\", got number\n"
                       "/a~1b~0c/2: expected type \"integer\", got string\n"
                       "/x: expected 1, got 2\n");
  EXPECT_EQ(ValidateAgainstSchema(json::object(), schema).size(), 1u);  // else: y is required
  EXPECT_THROW(ValidateAgainstSchema(doc, json::parse(R"({"minimum": 0})")), std::logic_error);
  EXPECT_THROW(ValidateAgainstSchema(doc, json::parse(R"({"$ref": "#/$defs/none"})")), std::logic_error);
}

TEST(ResultSchemaTest, EveryFixtureIsValid) {
  for (const auto& name : test::FixtureNames()) {
    EXPECT_EQ(Join(Errors(test::LoadFixture(name))), "") << name;
  }
}

TEST(ResultSchemaTest, RejectsDocumentsMissingRequiredKeys) {
  json doc = test::LoadFixture("certify_e1_certified.json");
  doc.erase("schema_version");
  EXPECT_EQ(Join(Errors(doc)), ": missing required key \"schema_version\"\n");

  doc = test::LoadFixture("certify_e1_certified.json");
  doc.erase("quantities");
  EXPECT_EQ(Join(Errors(doc)), ": missing required key \"quantities\"\n");

  doc = test::LoadFixture("certify_e1_certified.json");
  doc["quantities"]["wbar"].erase("rigorous_side");
  EXPECT_EQ(Join(Errors(doc)), "/quantities/wbar: missing required key \"rigorous_side\"\n");

  doc = test::LoadFixture("certify_e2_refuted.json");
  doc.erase("counterexample");
  EXPECT_EQ(Join(Errors(doc)), ": missing required key \"counterexample\"\n");

  doc = test::LoadFixture("verify_endi.json");
  doc["checks"][0]["version"] = "claimed";
  EXPECT_EQ(Errors(doc).size(), 1u);

  doc = test::LoadFixture("reproduce_endi.json");
  doc["cells"][3].erase("M");
  EXPECT_EQ(Join(Errors(doc)), "/cells/3: missing required key \"M\"\n");
  doc = test::LoadFixture("reproduce_endi.json");
  doc["setup"]["metric_mean"] = "mean";
  doc["fit"]["best_cells"][0].erase("D");
  // (errors in the order of the document's keys: "fit" before "setup")
  EXPECT_EQ(Join(Errors(doc)), "/fit/best_cells/0: missing required key \"D\"\n"
                               "/setup/metric_mean: \"mean\" not in [\"norm-of-mean\",\"mean-of-norms\"]\n");

  doc = test::LoadFixture("verify_e2_real.json");
  doc.erase("provenance");
  EXPECT_EQ(Join(Errors(doc)), ": missing required key \"provenance\"\n");

  doc = test::LoadFixture("simulate_endi_real.json");
  doc["provenance"].erase("git_commit");
  doc["provenance"]["machine"]["cores"] = "two";
  EXPECT_EQ(Join(Errors(doc)), "/provenance: missing required key \"git_commit\"\n"
                               "/provenance/machine/cores: expected type \"integer\", got string\n");

  doc = test::LoadFixture("verify_e2_real.json");
  doc["summary"]["outcome"] = "fine";
  EXPECT_EQ(Errors(doc).size(), 1u);

  doc = test::LoadFixture("certify_e1_boxes_real.json");
  doc["quantities"]["Lhat"]["stopped_by"] = "patience";
  doc["budget"].erase("reproducible");
  EXPECT_EQ(Join(Errors(doc)), "/budget: missing required key \"reproducible\"\n"
                               "/quantities/Lhat/stopped_by: \"patience\" not in [\"not run\",\"converged\",\"boxes\",\"seconds\"]\n");

  EXPECT_EQ(Errors(json{{"command", "plot"}, {"schema_version", 1}}).size(), 1u);
  EXPECT_EQ(Errors(json{{"command", "certify"}, {"schema_version", 1}, {"verdict", "MAYBE"},
                        {"reason", ""}, {"problem", {{"name", "x"}}}, {"quantities", json::object()}})
                .size(),
            1u);
}

TEST(ResultSchemaTest, TheCommandsWriteTheFullProvenanceBlock) {
  // Written by `verify` and `simulate` (see test::FixtureNames); the schema lists every key.
  const json& props = Schema()["$defs"]["provenance"]["properties"];
  for (const char* name : {"verify_e2_real.json", "simulate_endi_real.json"}) {
    const json p = test::LoadFixture(name)["provenance"];
    for (const char* k : {"tool_version", "git_commit", "command_line", "seeds", "tolerances",
                          "budgets", "machine", "phases", "wall_seconds"}) {
      EXPECT_TRUE(p.contains(k)) << name << ": " << k;
      EXPECT_TRUE(props.contains(k)) << k;
    }
    for (const char* k : {"hostname", "cores", "cpu_model", "os"}) {
      EXPECT_TRUE(p["machine"].contains(k)) << name << ": machine." << k;
      EXPECT_TRUE(props["machine"]["properties"].contains(k)) << k;
    }
    EXPECT_FALSE(p["seeds"].empty()) << name;
    EXPECT_FALSE(p["phases"].empty()) << name;
  }
}

}  // namespace
}  // namespace fbv::reports

namespace fbv::reports {
namespace {

/// A certify document with one `certificates` entry as reports/certification_json.cc writes it.
json WithCertificate() {
  json doc = test::LoadFixture("certify_e1_certified.json");
  const json enclosure = {{"lo", 0.01}, {"hi", 0.01}};
  doc["construction"] = "best";
  doc["chosen"] = "paper";
  doc["schema_minor"] = 1;
  doc["certificates"] = json::array({{{"construction", "paper"},
                                      {"title", "The paper's construction"},
                                      {"method", "obc"},
                                      {"verdict", "CERTIFIED"},
                                      {"reason", ""},
                                      {"region", {{"S", enclosure}, {"s", enclosure}, {"c", nullptr}, {"ell", nullptr}}},
                                      {"delta", enclosure},
                                      {"ebar", enclosure},
                                      {"qbar", nullptr},
                                      {"controller", "OBC"},
                                      {"counterexample", nullptr},
                                      {"quantities", json::object()},
                                      {"budget", {{"boxes", 10}, {"stopped_by", "converged"}, {"reproducible", true}}},
                                      {"seconds", 0.1},
                                      {"findings", json::array()}}});
  return doc;
}

TEST(ResultSchemaTest, CertificatesAreDescribedAndChecked) {
  const json& certificate = Schema()["$defs"]["certificate"];
  for (const char* k : {"construction", "method", "verdict", "reason", "region", "delta", "ebar", "qbar",
                        "controller", "counterexample", "quantities", "budget", "seconds", "findings"})
    EXPECT_NE(std::find(certificate["required"].begin(), certificate["required"].end(), k),
              certificate["required"].end())
        << k;
  EXPECT_EQ(Join(Errors(WithCertificate())), "");

  json doc = WithCertificate();
  doc["certificates"][0].erase("verdict");
  EXPECT_EQ(Join(Errors(doc)), "/certificates/0: missing required key \"verdict\"\n");

  doc = WithCertificate();
  doc["certificates"][0]["region"]["c"] = {{"lo", 1.0}};
  EXPECT_EQ(Join(Errors(doc)), "/certificates/0/region/c: missing required key \"hi\"\n");

  doc = WithCertificate();
  doc["certificates"][0]["counterexample"] = {{"x", {0.5}}, {"L", {{"lo", 0.2}, {"hi", 0.3}}}, {"in_band", "yes"}};
  EXPECT_EQ(Join(Errors(doc)), "/certificates/0/counterexample/in_band: expected type [\"boolean\",\"null\"], got string\n");

  doc = WithCertificate();
  doc["certificates"][0]["budget"]["stopped_by"] = "patience";
  EXPECT_EQ(Errors(doc).size(), 1u);
}

}  // namespace
}  // namespace fbv::reports
