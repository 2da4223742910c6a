// Constructions as values (bounds/constructions/): the registry, the choice of --construction best,
// the paper's construction as the reference row of Certify, and the dependency direction inside
// bounds/ (README.md "Layout").
#include "bounds/constructions/registry.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "bounds/certify.h"
#include "bounds/constructions/paper/paper_construction.h"
#include "bounds/quantity_table.h"
#include "tests/bounds/test_problems.h"

namespace fbv::bounds {
namespace {

ConstructionResult Result(const std::string& id, Verdict v, double delta) {
  ConstructionResult r;
  r.construction = id;
  r.certificate.verdict = v;
  r.certificate.reason = v == Verdict::kCertified ? "" : "x";
  r.delta = Interval(delta);
  return r;
}

TEST(ConstructionRegistryTest, ThePaperIsRegisteredFirstAndFoundById) {
  ASSERT_FALSE(Constructions().empty());
  EXPECT_EQ(Constructions().front()->id(), "paper");
  EXPECT_EQ(FindConstruction("paper"), &PaperConstruction::Instance());
  EXPECT_EQ(FindConstruction("best"), nullptr);  // best is a choice, not a construction
  EXPECT_EQ(FindConstruction("nonsense"), nullptr);
  for (const Construction* c : Constructions()) {
    EXPECT_EQ(FindConstruction(c->id()), c);
    EXPECT_FALSE(c->title().empty()) << c->id();
  }
}

TEST(ConstructionRegistryTest, BestIsTheCertifiedOneWithTheLargestDelta) {
  const std::vector<ConstructionResult> r = {Result("paper", Verdict::kCertified, 1e-6),
                                             Result("sublevel", Verdict::kRefuted, 0.5),
                                             Result("local", Verdict::kCertified, 0.25)};
  EXPECT_EQ(ChooseBest(r), 2);
  // Ties keep registry order.
  EXPECT_EQ(ChooseBest({Result("a", Verdict::kCertified, 0.1), Result("b", Verdict::kCertified, 0.1)}), 0);
}

TEST(ConstructionRegistryTest, RefutedBeatsInconclusiveWhenNothingIsCertified) {
  EXPECT_EQ(ChooseBest({Result("paper", Verdict::kInconclusive, 0.1), Result("sublevel", Verdict::kRefuted, 0.1),
                        Result("local", Verdict::kRefuted, 0.2)}),
            1);
  EXPECT_EQ(ChooseBest({Result("paper", Verdict::kInconclusive, 0.1), Result("local", Verdict::kInconclusive, 0.2)}), 0);
  EXPECT_EQ(ChooseBest({}), -1);
}

CertifyOptions Seed(const std::string& method, const std::string& construction) {
  CertifyOptions o;
  o.method = method;
  o.construction = construction;
  o.S = Interval(1.0);
  o.s = Exact(2, 5);
  o.ehat = Exact(1, 20);
  o.qhat = Exact(1, 20);
  o.tol = 1e-4;
  o.max_boxes = 20000;
  o.budget_seconds = std::numeric_limits<double>::infinity();
  return o;
}

TEST(ConstructionRegistryTest, UnknownConstructionIsAnErrorNamingTheRegisteredOnes) {
  CertifyOptions o = Seed("obc", "ballistic");
  const std::optional<std::string> msg = o.Validate();
  ASSERT_TRUE(msg.has_value());
  EXPECT_NE(msg->find("--construction"), std::string::npos) << *msg;
  EXPECT_NE(msg->find("'ballistic'"), std::string::npos) << *msg;
  for (const Construction* c : Constructions()) EXPECT_NE(msg->find(c->id()), std::string::npos) << *msg;
  auto p = test::MakeScalarLinear(0.0, "e1");
  EXPECT_THROW(Certify(*p, o), std::invalid_argument);
  o.construction = "best";
  EXPECT_FALSE(o.Validate().has_value());
  o.construction = "paper";
  EXPECT_FALSE(o.Validate().has_value());
  // best runs what applies: the local construction certifies OBC only, so DiA runs paper and sublevel.
  o.construction = "best";
  o.method = "dia";
  EXPECT_FALSE(o.Validate().has_value());
  o.construction = "local";
  EXPECT_TRUE(o.Validate().has_value());
}

TEST(ConstructionRegistryTest, ThePaperEntryCarriesTheVerdictAndDeltaOfCertify) {
  auto p = test::MakeScalarLinear(0.0, "e1");
  for (const char* method : {"obc", "dia", "infc"}) {
    const CertifyResult r = Certify(*p, Seed(method, "paper"));
    ASSERT_EQ(r.certificates.size(), 1u) << method;
    ASSERT_EQ(r.chosen, 0) << method;
    const ConstructionResult& c = r.certificates[0];
    EXPECT_EQ(c.construction, "paper");
    EXPECT_EQ(ToString(c.method), method);
    EXPECT_EQ(c.certificate.verdict, r.certificate.verdict) << method;
    EXPECT_EQ(c.certificate.reason, r.certificate.reason) << method;
    EXPECT_EQ(c.delta.lower(), r.delta.lower()) << method;
    EXPECT_EQ(c.delta.upper(), r.delta.upper()) << method;
    EXPECT_EQ(c.region.S.lower(), r.S.lower());
    EXPECT_EQ(c.region.s.upper(), r.s.upper());
    EXPECT_FALSE(c.region.c.has_value());  // the paper's construction has no levels
    EXPECT_FALSE(c.controller.empty());
    // Every quantity of the paper's run is in the entry, with the same enclosure.
    for (const Quantity* q : r.quantities.All()) {
      bool found = false;
      for (const Quantity& x : c.quantities)
        if (x.name == q->name) {
          found = true;
          EXPECT_EQ(x.enclosure.lower(), q->enclosure.lower()) << q->name;
          EXPECT_EQ(x.enclosure.upper(), q->enclosure.upper()) << q->name;
        }
      EXPECT_TRUE(found) << q->name;
    }
    EXPECT_TRUE(c.budget.reproducible);  // no clock
    EXPECT_GT(c.budget.boxes, 0);
  }
  // E1 OBC is CERTIFIED (certify_test): the entry carries the certified pair.
  const CertifyResult r = Certify(*p, Seed("obc", "best"));
  ASSERT_EQ(r.certificate.verdict, Verdict::kCertified) << r.certificate.reason;
  ASSERT_NE(r.Chosen(), nullptr);
  EXPECT_EQ(r.Chosen()->certificate.verdict, r.certificate.verdict);
  // The paper's fields of CertifyResult are the paper entry's, whichever construction decides.
  EXPECT_EQ(r.certificates[0].ebar.lower(), r.ebar.lower());
  EXPECT_EQ(r.certificates[0].qbar.lower(), r.qbar.lower());
  EXPECT_EQ(r.certificates[0].construction, "paper");
}

TEST(ConstructionRegistryTest, APlantedViolationIsRefutedWithTheCounterexampleInTheEntry) {
  auto p = test::MakePlantedViolation();
  CertifyOptions o = Seed("obc", "paper");
  const CertifyResult r = Certify(*p, o);
  ASSERT_EQ(r.certificate.verdict, Verdict::kRefuted);
  ASSERT_TRUE(r.counterexample.has_value());
  ASSERT_TRUE(r.certificates[0].counterexample.has_value());
  const Counterexample& c = *r.certificates[0].counterexample;
  EXPECT_EQ(c.violation.x, r.counterexample->x);
  EXPECT_GT(c.violation.min_dini.lower(), 0.0);
  EXPECT_FALSE(c.in_band.has_value());  // the paper's construction has no band
}

TEST(QuantityTableTest, ListsThePipelineInOrderWithTheSidesItUses) {
  // The order of Quantities::All() (the JSON, the text output and the findings follow it).
  const Quantities none;
  const std::vector<const Quantity*> all = none.All();
  ASSERT_EQ(QuantityTable().size(), all.size());
  const char* const ids[] = {"Lhat", "Sstar", "Sreach", "Lhatstar", "LipL", "Lipf", "Mtilde",
                             "shat", "lhat", "sstar", "wbar"};
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(QuantityTable()[i].id, ids[i]);
    EXPECT_FALSE(QuantityTable()[i].definition.empty()) << ids[i];
    EXPECT_FALSE(QuantityTable()[i].theory.empty()) << ids[i];
  }
  // docs/theory.md 2.2: radii and constants are certified from above, the lower radii and wbar
  // from below.
  for (const char* id : {"Lhat", "Sstar", "Sreach", "Lhatstar", "LipL", "Lipf", "Mtilde"})
    EXPECT_EQ(FindQuantityInfo(id)->side, RigorousSide::kUpper) << id;
  for (const char* id : {"shat", "lhat", "sstar", "wbar"})
    EXPECT_EQ(FindQuantityInfo(id)->side, RigorousSide::kLower) << id;
  EXPECT_EQ(FindQuantityInfo("A2"), nullptr);
  EXPECT_EQ(NewQuantity("wbar").side, RigorousSide::kLower);
  EXPECT_EQ(NewQuantity("wbar").name, "wbar");
  EXPECT_THROW(NewQuantity("nonsense"), std::logic_error);
}

TEST(QuantityTableTest, ThePipelineNamesAndSidesComeFromTheTable) {
  auto p = test::MakeScalarLinear(0.0, "e1");
  QuantityOptions o;
  o.S = Interval(1.0);
  o.s = Exact(2, 5);
  o.ehat = Exact(1, 20);
  o.qhat = Exact(1, 20);
  o.max_boxes = 20000;
  o.budget_seconds = std::numeric_limits<double>::infinity();
  const Quantities q = ComputeQuantities(*p, o);
  const std::vector<const Quantity*> all = q.All();
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i]->name, QuantityTable()[i].id);
    EXPECT_EQ(all[i]->side, QuantityTable()[i].side) << all[i]->name;
  }
}

/// The includes of every .h/.cc under `dir` (recursively), as "file: header" lines.
std::vector<std::pair<std::string, std::string>> Includes(const std::filesystem::path& dir) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::regex include("^\\s*#\\s*include\\s+\"([^\"]+)\"");
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string ext = e.path().extension().string();
    if (ext != ".h" && ext != ".cc") continue;
    std::ifstream in(e.path());
    std::string line;
    std::smatch m;
    while (std::getline(in, line))
      if (std::regex_search(line, m, include)) out.emplace_back(e.path().string(), m[1].str());
  }
  return out;
}

TEST(ConstructionRegistryTest, TheDependencyDirectionInsideBoundsHolds) {
  // README.md "Layout": bounds/ core <- bounds/constructions/<id>/ <- bounds/constructions/registry
  // <- bounds/certify (the orchestrator). A construction never includes the orchestrator or the
  // registry; the core never includes a construction.
  const std::filesystem::path root = std::filesystem::path(FBV_SOURCE_DIR) / "bounds";
  for (const auto& [file, header] : Includes(root / "constructions")) {
    EXPECT_NE(header, "bounds/certify.h") << file;
    if (file.find("registry.") == std::string::npos)
      EXPECT_NE(header, "bounds/constructions/registry.h") << file;
  }
  for (const auto& e : std::filesystem::directory_iterator(root)) {
    if (!e.is_regular_file() || e.path().stem() == "certify") continue;
    std::ifstream in(e.path());
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    const std::size_t at = s.find("#include \"bounds/constructions/");
    // certify_options.h is shared by the constructions and the orchestrator: it includes none.
    EXPECT_EQ(at, std::string::npos) << e.path();
  }
}

}  // namespace
}  // namespace fbv::bounds
