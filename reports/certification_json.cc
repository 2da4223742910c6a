#include "reports/certification_json.h"

#include <algorithm>
#include <cmath>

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
          if (id == e.id) affects.push_back(t.method + "." + row.key);
    a.push_back({{"id", e.id}, {"location", e.location}, {"correction", e.correction}, {"affects", affects}});
  }
  return a;
}

}  // namespace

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
  j["method"] = r.method;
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
  for (const bounds::MethodTable& t : r.tables) b[t.method] = TableJson(t);
  j["bounds"] = b;
  if (r.certificate.verdict == bounds::Verdict::kCertified)
    j["certified"] = {{"ebar", Number(r.ebar.lower())}, {"qbar", Number(r.qbar.lower())},
                      {"delta", Number(r.delta.upper())}, {"S", Number(r.S.upper())},
                      {"s", Number(r.s.lower())}};
  json f = json::array();
  for (const bounds::Finding& x : r.certificate.findings) {
    json e = {{"check", x.check}, {"verdict", bounds::ToString(x.verdict)}, {"reason", x.reason},
              {"margin", IntervalJson(x.margin)}, {"detail", x.detail}};
    if (x.witness) e["witness"] = VecJson(*x.witness);
    f.push_back(e);
  }
  j["findings"] = f;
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
