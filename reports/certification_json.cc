#include "reports/certification_json.h"

#include <algorithm>
#include <cmath>

#include "bounds/quantity_table.h"
#include "bounds/table1.h"
#include "bounds/version.h"

namespace fbv::reports {

namespace {

using nlohmann::json;

json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json VecJson(const bounds::Vec& x) {
  json a = json::array();
  for (int i = 0; i < x.size(); ++i) a.push_back(Number(x[i]));
  return a;
}

json QuantityJson(const bounds::Quantity& q) {
  json j;
  j["lo"] = Number(q.enclosure.lower());
  j["hi"] = Number(q.enclosure.upper());
  j["witness"] = q.witness ? VecJson(*q.witness) : json(nullptr);
  j["rigorous_side"] = bounds::ToString(q.side);
  j["rigorous"] = Number(q.rigorous());
  j["boxes"] = q.boxes;
  j["seconds"] = q.seconds;
  j["stop"] = q.stop;
  j["stopped_by"] = bounds::ToString(q.stopped_by);
  j["note"] = q.note;
  j["ok"] = q.ok();
  j["informational"] = q.informational;
  if (const bounds::QuantityInfo* info = bounds::FindQuantityInfo(q.name)) {
    j["symbol"] = std::string(info->symbol);
    j["theory"] = "docs/theory.md " + std::string(info->theory);
  }
  return j;
}

json TableJson(const bounds::MethodTable& t) {
  json j;
  json paper = json::object(), provable = json::object(), rows = json::array();
  for (const bounds::BoundEntry& e : t.rows) {
    paper[e.key] = e.paper ? IntervalJson(*e.paper) : json(nullptr);
    provable[e.key] = e.provable ? IntervalJson(*e.provable) : json(nullptr);
    json row;
    row["key"] = e.key;
    row["label"] = e.label;
    row["paper"] = paper[e.key];
    row["provable"] = provable[e.key];
    row["errata"] = e.errata;
    row["note"] = e.note;
    row["kind"] = e.kind;
    rows.push_back(row);
  }
  if (t.delta_limit) provable["delta"] = IntervalJson(*t.delta_limit);
  if (!paper.contains("delta")) paper["delta"] = nullptr;
  for (const char* k : {"ebar", "qbar"}) {
    if (!paper.contains(k)) paper[k] = nullptr;
    if (!provable.contains(k)) provable[k] = nullptr;
  }
  if (!provable.contains("delta")) provable["delta"] = nullptr;
  j["paper"] = paper;
  j["provable"] = provable;
  j["rows"] = rows;
  j["status"] = t.status;
  j["beta"] = t.beta;
  return j;
}

json ErrataJson(const bounds::CertifyResult& r) {
  json a = json::array();
  for (const bounds::Erratum& e : bounds::Errata()) {
    json affects = json::array();
    for (const bounds::MethodTable& t : r.tables)
      for (const bounds::BoundEntry& row : t.rows)
        for (const std::string& id : row.errata)
          if (id == e.id) affects.push_back(bounds::ToString(t.method) + "." + row.key);
    a.push_back({{"id", e.id}, {"location", e.location}, {"correction", e.correction}, {"affects", affects}});
  }
  return a;
}

json FindingsJson(const std::vector<bounds::Finding>& findings) {
  json f = json::array();
  for (const bounds::Finding& x : findings) {
    json e = {{"check", x.check}, {"verdict", bounds::ToString(x.verdict)}, {"reason", x.reason},
              {"margin", IntervalJson(x.margin)}, {"detail", x.detail}};
    if (x.witness) e["witness"] = VecJson(*x.witness);
    f.push_back(e);
  }
  return f;
}

/// {lo, hi}, or null for an empty (absent) interval.
json OptionalIntervalJson(const bounds::Interval& x) {
  return bounds::IsEmpty(x) ? json(nullptr) : IntervalJson(x);
}
json OptionalIntervalJson(const std::optional<bounds::Interval>& x) {
  return x ? OptionalIntervalJson(*x) : json(nullptr);
}

json CounterexampleJson(const bounds::Counterexample& c) {
  const bounds::DecayViolation& v = c.violation;
  return {{"x", VecJson(v.x)},
          {"norm", Number(v.norm)},
          {"min_dini", IntervalJson(v.min_dini)},
          {"L", IntervalJson(v.L)},
          {"in_band", c.in_band ? json(*c.in_band) : json(nullptr)},
          {"why_in_annulus", v.why_in_annulus},
          {"refutes", c.refutes}};
}

}  // namespace

json CertificateJson(const bounds::ConstructionResult& c) {
  json j;
  j["construction"] = c.construction;
  j["title"] = c.title;
  j["method"] = bounds::ToString(c.method);
  j["verdict"] = bounds::ToString(c.certificate.verdict);
  j["reason"] = c.certificate.reason;
  j["region"] = {{"S", OptionalIntervalJson(c.region.S)},
                 {"s", OptionalIntervalJson(c.region.s)},
                 {"c", OptionalIntervalJson(c.region.c)},
                 {"ell", OptionalIntervalJson(c.region.ell)}};
  j["delta"] = OptionalIntervalJson(c.delta);
  j["ebar"] = OptionalIntervalJson(c.ebar);
  j["qbar"] = OptionalIntervalJson(c.qbar);
  j["controller"] = c.controller;
  j["counterexample"] = c.counterexample ? CounterexampleJson(*c.counterexample) : json(nullptr);
  json q = json::object();
  for (const bounds::Quantity& x : c.quantities) q[x.name] = QuantityJson(x);
  j["quantities"] = q;
  j["budget"] = {{"boxes", c.budget.boxes},
                 {"stopped_by", bounds::ToString(c.budget.stopped_by)},
                 {"reproducible", c.budget.reproducible}};
  j["seconds"] = Number(c.seconds);
  j["findings"] = FindingsJson(c.certificate.findings);
  return j;
}

json BudgetJson(const bounds::CertifyResult& r) {
  json clock = json::array();
  for (const bounds::Quantity* x : r.quantities.All())
    if (x->stopped_by == bounds::BudgetStop::kSeconds) clock.push_back(x->name);
  if (r.euler_decay && r.euler_decay->stopped_by == bounds::BudgetStop::kSeconds) clock.push_back("A2");
  for (const std::string& pass : r.quantities.clock_stopped) clock.push_back(pass);
  const bool boxes = r.max_boxes.has_value(), seconds = std::isfinite(r.budget_seconds);
  return {{"mode", boxes && seconds ? "boxes and seconds" : boxes ? "boxes" : "seconds"},
          {"max_boxes_per_search", boxes ? json(*r.max_boxes) : json(bounds::QuantityOptions{}.max_boxes)},
          {"seconds", Number(r.budget_seconds)},
          {"stopped_by_seconds", clock},
          {"reproducible", r.reproducible()}};
}

json IntervalJson(const bounds::Interval& x) {
  return {{"lo", Number(x.lower())}, {"hi", Number(x.upper())}};
}

json CertificationJson(const bounds::CertifyResult& r, const Provenance& pv) {
  json j;
  j["command"] = "certify";
  j["schema_version"] = 1;
  j["verdict"] = bounds::ToString(r.certificate.verdict);
  j["reason"] = r.certificate.reason;
  j["method"] = bounds::ToString(r.method);
  json q = json::object();
  for (const bounds::Quantity* x : r.quantities.All()) q[x->name] = QuantityJson(*x);
  if (r.euler_decay) q["A2"] = QuantityJson(*r.euler_decay);
  j["quantities"] = q;
  j["budget"] = BudgetJson(r);
  if (r.counterexample) {
    const bounds::DecayViolation& v = *r.counterexample;
    j["counterexample"] = {{"x", VecJson(v.x)},
                           {"norm", v.norm},
                           {"min_dini", IntervalJson(v.min_dini)},
                           {"L", IntervalJson(v.L)},
                           {"why_in_annulus", v.why_in_annulus},
                           {"in_sublevel_set_Lhat", r.quantities.Lhat.ok() &&
                                                        v.L.upper() <= r.quantities.Lhat.enclosure.lower()},
                           {"meaning", "every u in U increases L at x: lo of the interval enclosure of "
                                       "min_u D_{f(x,u)} L(x) over all of U is > 0"}};
  }
  json b = json::object();
  for (const bounds::MethodTable& t : r.tables) b[bounds::ToString(t.method)] = TableJson(t);
  j["bounds"] = b;
  if (r.certificate.verdict == bounds::Verdict::kCertified) {
    // The claim of the deciding construction (the paper's when it decided).
    const bounds::ConstructionResult* c = r.Chosen();
    const bounds::Interval& ebar = c ? c->ebar : r.ebar;
    const bounds::Interval& qbar = c ? c->qbar : r.qbar;
    const bounds::Interval& delta = c ? c->delta : r.delta;
    const bounds::Interval& S = c ? c->region.S : r.S;
    const bounds::Interval& s = c ? c->region.s : r.s;
    j["certified"] = {{"ebar", Number(ebar.lower())}, {"qbar", Number(qbar.lower())},
                      {"delta", Number(delta.upper())}, {"S", Number(S.upper())},
                      {"s", Number(s.lower())}};
  }
  j["findings"] = FindingsJson(r.certificate.findings);
  j["construction"] = r.construction;
  j["schema_minor"] = kCertifySchemaMinor;
  json certificates = json::array();
  for (const bounds::ConstructionResult& c : r.certificates) certificates.push_back(CertificateJson(c));
  j["certificates"] = certificates;
  j["chosen"] = r.Chosen() ? json(r.Chosen()->construction) : json(nullptr);
  j["errata"] = ErrataJson(r);
  json U = json::array();
  for (const bounds::Interval& u : r.U) U.push_back({Number(u.lower()), Number(u.upper())});
  j["problem"] = {{"name", r.problem_name}, {"description", r.problem_description}, {"n", r.n},
                  {"m", r.m}, {"U", U}, {"S", IntervalJson(r.S)}, {"s", IntervalJson(r.s)}};
  j["parameters"] = {{"S", IntervalJson(r.S)},         {"s", IntervalJson(r.s)},
                     {"ehat", IntervalJson(r.ehat)},   {"qhat", IntervalJson(r.qhat)},
                     {"delta", IntervalJson(r.delta)}, {"delta_source", r.delta_source},
                     {"r", IntervalJson(r.r)},         {"alpha", IntervalJson(r.alpha)},
                     {"Rc", Number(r.quantities.Rc)},  {"shell", Number(r.quantities.shell)},
                     {"ebar", IntervalJson(r.ebar)},   {"qbar", IntervalJson(r.qbar)}};
  Provenance full = pv;
  for (const auto& phase : r.phase_seconds) full.phases.push_back(phase);
  if (!(full.wall_seconds > 0)) full.wall_seconds = r.seconds;
  full.tolerances["abs_tol"] = 0.0;
  full.tolerances["min_box_width"] = bounds::BnbOptions{}.min_width;
  full.seeds["early_counterexample_search"] = bounds::kEarlySearchSeed;
  full.seeds["wbar_candidate_sampling"] = bounds::kWbarSamplingSeed;
  full.seeds["sstar_radius_estimate"] = bounds::kSstarEstimateSeed;
  j["provenance"] = ProvenanceJson(full);
  j["provenance"]["certify_seconds"] = r.seconds;
  json problems = json::array();
  for (const std::string& s : r.quantities.problems) problems.push_back(s);
  j["problems"] = problems;
  return j;
}

json FindSJson(const bounds::FindSResult& fs, const Provenance& pv) {
  const bounds::CertifyResult* base = fs.at_S_max ? &*fs.at_S_max : fs.best_attempt ? &*fs.best_attempt : nullptr;
  json j = base ? CertificationJson(*base, pv) : json{{"command", "certify"}, {"schema_version", 1}};
  if (!base) {
    j["verdict"] = "INCONCLUSIVE";
    j["reason"] = fs.reason;
  }
  json trials = json::array();
  for (const bounds::FindSTrial& t : fs.trials)
    trials.push_back({{"S", t.S}, {"verdict", bounds::ToString(t.verdict)}, {"reason", t.reason},
                      {"seconds", t.seconds}, {"wbar_lower", Number(t.wbar_lower)},
                      {"reproducible", t.reproducible}});
  j["find_S"] = {{"S_max", fs.S_max ? json(*fs.S_max) : json(nullptr)},
                 {"trials", trials},
                 {"reason", fs.reason},
                 {"seconds", fs.seconds},
                 {"reproducible", std::all_of(fs.trials.begin(), fs.trials.end(),
                                              [](const bounds::FindSTrial& t) { return t.reproducible; })},
                 {"quantities_at", fs.at_S_max ? "S_max" : "best attempt (smallest S tried, not certified)"}};
  if (!fs.S_max) {
    j["verdict"] = base ? j["verdict"] : json("INCONCLUSIVE");
    j["find_S"]["message"] = "no S certified: " + fs.reason;
  }
  return j;
}

}  // namespace fbv::reports
