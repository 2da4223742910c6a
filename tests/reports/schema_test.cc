// docs/result_schema.json: its version, and the fixture documents validated against it with a
// small hand-written validator (the subset of JSON Schema the file uses: type, enum, const,
// required, properties, additionalProperties, items, $ref to #/$defs, allOf, if/then).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/reports/report_test_utilities.h"

namespace fbv::reports {
namespace {

using nlohmann::json;

const json& Schema() {
  static const json schema = json::parse(test::ReadText(std::string(FBV_SOURCE_DIR) + "/docs/result_schema.json"));
  return schema;
}

bool HasType(const json& v, const std::string& type) {
  if (type == "object") return v.is_object();
  if (type == "array") return v.is_array();
  if (type == "string") return v.is_string();
  if (type == "number") return v.is_number();
  if (type == "integer") return v.is_number_integer() || (v.is_number_float() && v.get<double>() == static_cast<long long>(v.get<double>()));
  if (type == "boolean") return v.is_boolean();
  if (type == "null") return v.is_null();
  ADD_FAILURE() << "unknown type in the schema: " << type;
  return false;
}

/// Appends "path: problem" for each violation of `schema` by `v`.
void Validate(const json& v, const json& schema, const std::string& path, std::vector<std::string>& errors) {
  if (!schema.is_object()) return;
  if (schema.contains("$ref")) {
    const std::string ref = schema["$ref"];
    ASSERT_EQ(ref.rfind("#/$defs/", 0), 0u) << ref;
    const json& target = Schema()["$defs"][ref.substr(8)];
    ASSERT_FALSE(target.is_null()) << "dangling " << ref;
    Validate(v, target, path, errors);
  }
  if (schema.contains("type")) {
    const json& t = schema["type"];
    bool ok = false;
    for (const json& one : t.is_array() ? t : json::array({t})) ok |= HasType(v, one.get<std::string>());
    if (!ok) errors.push_back(path + ": expected type " + t.dump() + ", got " + v.type_name());
  }
  if (schema.contains("enum")) {
    bool ok = false;
    for (const json& e : schema["enum"]) ok |= e == v;
    if (!ok) errors.push_back(path + ": " + v.dump() + " not in " + schema["enum"].dump());
  }
  if (schema.contains("const") && schema["const"] != v) {
    errors.push_back(path + ": expected " + schema["const"].dump());
  }
  if (v.is_object()) {
    for (const json& r : schema.value("required", json::array())) {
      if (!v.contains(r.get<std::string>())) errors.push_back(path + ": missing required key " + r.dump());
    }
    const json props = schema.value("properties", json::object());
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (props.contains(it.key())) {
        Validate(it.value(), props[it.key()], path + "/" + it.key(), errors);
      } else if (schema.contains("additionalProperties")) {
        Validate(it.value(), schema["additionalProperties"], path + "/" + it.key(), errors);
      }
    }
  }
  if (v.is_array() && schema.contains("items")) {
    for (std::size_t i = 0; i < v.size(); ++i) Validate(v[i], schema["items"], path + "/" + std::to_string(i), errors);
  }
  for (const json& sub : schema.value("allOf", json::array())) Validate(v, sub, path, errors);
  if (schema.contains("if")) {
    std::vector<std::string> probe;
    Validate(v, schema["if"], path, probe);
    if (probe.empty() && schema.contains("then")) Validate(v, schema["then"], path, errors);
  }
}

std::vector<std::string> Errors(const json& doc) {
  std::vector<std::string> errors;
  Validate(doc, Schema(), "", errors);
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
  EXPECT_EQ(Join(Errors(doc)), "/setup/metric_mean: \"mean\" not in [\"norm-of-mean\",\"mean-of-norms\"]\n"
                               "/fit/best_cells/0: missing required key \"D\"\n");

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
