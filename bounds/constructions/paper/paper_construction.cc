#include "bounds/constructions/paper/paper_construction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bounds/branch_and_bound.h"
#include "bounds/clock.h"
#include "bounds/numeric.h"

namespace fbv::bounds {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();


Interval Lo(const Quantity& q) { return q.ok() ? Interval(q.enclosure.lower()) : Interval::empty(); }
Interval Hi(const Quantity& q) { return q.ok() ? Interval(q.enclosure.upper()) : Interval::empty(); }

/// Positive and finite lower end.
Finding CheckPositive(const std::string& check, const Interval& v, const std::string& reason,
                      const std::string& detail) {
  return CheckLessEq(check, Interval(std::numeric_limits<double>::denorm_min()), v, reason, detail);
}

Table1Inputs MakeInputs(const PaperResult& r) {
  const Quantities& q = r.quantities;
  Table1Inputs in;
  in.delta = r.delta;
  in.wbar = Lo(q.wbar);
  in.LipL = Hi(q.LipL);
  in.Lipf = Hi(q.Lipf);
  in.Mtilde = Hi(q.Mtilde);
  in.lhat = Lo(q.lhat);
  in.sstar = Lo(q.sstar);
  in.Lhatstar = Hi(q.Lhatstar);
  in.ehat = r.ehat;
  in.qhat = r.qhat;
  in.s = r.s;
  in.r = r.r;
  in.alpha = r.alpha;
  return in;
}


/// Lower bound over the box of the finite-step decay rate -(L(x + delta f(x,u)) - L(x)) / delta,
/// maximised over candidate inputs; the upper end is +inf (only the lower end is a proof).
Interval FiniteStepRate(const Problem& p, const IVec& X, const Interval& delta) {
  Vec c(X.size());
  for (int i = 0; i < X.size(); ++i) c[i] = Mid(X[i]);
  double best = p.FiniteStepRateLowerBound(X, delta);
  if (std::isnan(best)) best = -kInf;
  for (const Vec& u : DecayInputCandidates(p, c)) {
    const IVec f = p.F(X, PointBox(u));
    IVec Xp(X.size());
    bool enclosed = true;
    for (int i = 0; i < X.size(); ++i) {
      Xp[i] = Hull(X[i], X[i] + delta * f[i]);
      enclosed = enclosed && !IsEmpty(Xp[i]);
    }
    if (!enclosed) continue;  // f not enclosed on X: no bound from this input
    double worst = -kInf;
    for (const IVec& g : p.EncloseGradients(Xp)) {
      Interval d(0.0);
      for (int i = 0; i < g.size(); ++i) d += g[i] * f[i];
      if (IsEmpty(d)) {
        worst = kInf;
        break;
      }
      worst = std::max(worst, d.upper());
    }
    if (worst == -kInf || std::isnan(worst)) continue;  // no pieces: no bound from this input
    best = std::max(best, -worst);
  }
  if (best == -kInf) return Interval::empty();
  return Interval(best, kInf, true);
}

/// A value of the run that a method's condition compares (an excursion, a parameter, ...).
using Term = Interval (*)(const PaperResult&);

/// A side condition of one method: `value <= sstar/2` (decay domain) or a Table 1 row limit.
struct Condition {
  std::string check;   ///< finding name (decay domain) or Table 1 key (limits)
  Term value;
  std::string reason;
  std::string detail;  ///< decay domain only (limits use the row label)
};

/// What differs between the methods in the paper's findings (docs/theory.md 2.4, 3.1-3.4).
struct MethodRules {
  Method method;
  bool seed_finding;                 ///< DiA: the seed's Theorem 1 with Remark 1 (table status)
  std::vector<Term> excursions;      ///< method terms of the Rc fixed point beside jump and ebar
  std::vector<Condition> domain;     ///< decay domain: each value <= sstar/2
  std::vector<Condition> limits;     ///< parameter <= the provable Table 1 row (lower end)
  bool finite_step_a2;               ///< OBC: Assumption 2 checked directly
};

Interval Ebar(const PaperResult& r) { return r.ebar; }
Interval Rdia(const PaperResult& r) { return r.r; }
Interval Alpha(const PaperResult& r) { return r.alpha; }
Interval Delta(const PaperResult& r) { return r.delta; }
Interval InfcOffset(const PaperResult& r) { return r.ebar + Square(r.alpha) * Hi(r.quantities.LipL); }

const MethodRules& RulesOf(Method m) {
  static const MethodRules kObc{
      Method::kObc, false, {},
      {{"decay domain", Ebar, "hypothesis-unmet:decay-domain", "ebar <= sstar/2"}},
      {{"delta_combined", Delta, "hypothesis-unmet:E9-delta", ""}},
      true};
  static const MethodRules kDia{
      Method::kDia, true, {Rdia},
      {{"decay domain", Ebar, "hypothesis-unmet:decay-domain", "ebar <= sstar/2"},
       {"decay domain (DiA)", Rdia, "hypothesis-unmet:decay-domain", "r <= sstar/2"}},
      {},
      false};
  static const MethodRules kInfc{
      Method::kInfc, false, {InfcOffset},
      {{"decay domain", InfcOffset, "hypothesis-unmet:decay-domain", "ebar + alpha^2 LipL <= sstar/2"}},
      {{"alpha_I2", Alpha, "hypothesis-unmet:I2", ""},
       {"alpha_offset", Alpha, "hypothesis-unmet:infc-offset", ""},
       {"delta_I3", Delta, "hypothesis-unmet:I3", ""},
       {"delta_I5", Delta, "hypothesis-unmet:I5", ""}},
      false};
  switch (m) {
    case Method::kDia: return kDia;
    case Method::kInfc: return kInfc;
    case Method::kObc: break;
  }
  return kObc;
}

Finding CounterexampleFinding(const DecayViolation& v) {
  Finding f;
  f.check = "decay (eqn:decay) on the annulus sstar/2 <= |x| <= Rc";
  f.verdict = Verdict::kRefuted;
  f.witness = v.x;
  f.margin = -v.min_dini;
  f.reason = "no-decay-direction";
  f.detail = "at the witness every u in U gives D_{f(x,u)} L(x) >= " + std::to_string(v.min_dini.lower()) +
             " >= 0 (interval re-check over all of U): w(x) <= 0";
  return f;
}

Finding EnclosureFinding(const Quantity& x) {
  Finding f;
  f.check = "enclosure of " + x.name;
  f.detail = x.note;
  if (x.ok()) {
    f.verdict = Verdict::kCertified;
    f.reason.clear();
    f.margin = x.enclosure;
  } else {
    f.reason = x.stop == "not run" ? "not-computed:" + x.name : "nan:" + x.name + ":" + x.stop;
  }
  return f;
}

Finding FiniteStepFinding(const PaperResult& r) {
  Finding f;
  f.check = "A2 finite step (Assumption 2, E8c)";
  f.detail = "L(x + delta f(x,u_X)) - L(x) <= -delta wbar/2 on every box of the annulus";
  if (r.euler_decay && r.euler_decay->ok()) {
    f.margin = r.euler_decay->enclosure - Lo(r.quantities.wbar) / Interval(2.0);
    if (f.margin.lower() > 0.0) {
      f.verdict = Verdict::kCertified;
      f.reason.clear();
    } else {
      f.reason = "hypothesis-unmet:A2:" + r.euler_decay->stop;
    }
  } else {
    f.reason = r.euler_decay ? "nan:A2:" + r.euler_decay->stop : "not-computed:A2";
  }
  return f;
}

/// The findings of the paper's construction, in the order that decides the first failing reason.
std::vector<Finding> Findings(const PaperResult& r) {
  const Quantities& q = r.quantities;
  const MethodTable& t = r.table();
  const MethodRules& rules = RulesOf(r.method);
  std::vector<Finding> out;
  if (r.counterexample) out.push_back(CounterexampleFinding(*r.counterexample));
  if (rules.seed_finding) {
    Finding f;
    f.check = "DiA Theorem 1 with Remark 1";
    f.reason = "dia-seed-infeasible";
    f.detail = t.status;
    out.push_back(f);
  }
  for (const Quantity* x : q.All())
    if (!x->informational) out.push_back(EnclosureFinding(*x));  // informational: Sstar or Sreach
  out.push_back(CheckPositive("wbar > 0", Lo(q.wbar), "gap:wbar:" + q.wbar.stop,
                              "the certified decay rate must be positive (E1)"));
  out.push_back(CheckPositive("shat > 0", Lo(q.shat), "hypothesis-unmet:shat", "s - ehat - qhat > 0 (E10)"));
  out.push_back(CheckPositive("lhat > 0", Lo(q.lhat), "gap:lhat", "alpha1(shat) > 0"));
  out.push_back(CheckPositive("sstar > 0", Lo(q.sstar), "gap:sstar", "core ball radius > 0"));
  const Interval Mq = Hi(q.Mtilde) + r.qbar;
  const Interval jump = r.delta * Mq;
  out.push_back(CheckLessEq("Sstar shell", jump, Interval(q.shell), "hypothesis-unmet:Sstar-shell",
                            "delta (Mtilde + qbar) <= shell width: samples cannot jump over the shell where L > Lhat"));
  // Rc fixed point (docs/theory.md 2.4 item 1): rho_m = Rc - Sstar >= every excursion.
  const Interval rho_m = Interval(q.Rc) - Interval(q.Rstar);
  Interval need = boost::numeric::max(jump, r.ebar);
  for (Term term : rules.excursions) need = boost::numeric::max(need, term(r));
  out.push_back(CheckLessEq("Rc fixed point", need, Interval(rho_m.lower()), "hypothesis-unmet:Rc",
                            "Rc - Sstar >= max{delta (Mtilde + qbar), ebar, method term} (docs/theory.md 2.4 item 1)"));
  // Decay domain (docs/theory.md 2.4 item 2).
  const Interval half_core = Lo(q.sstar) / Interval(2.0);
  for (const Condition& c : rules.domain)
    out.push_back(CheckLessEq(c.check, c.value(r), half_core, c.reason, c.detail));
  out.push_back(CheckLessEq("H3 stay-in", r.delta * Interval(4.0) * Hi(q.LipL) * Mq, Lo(q.lhat),
                            "hypothesis-unmet:H3", "delta <= lhat / (4 LipL (Mtilde + qbar)) (docs/theory.md 3.1)"));
  out.push_back(CheckLessEq("H4 inter-sample margin", jump, r.ehat + r.qhat, "hypothesis-unmet:H4",
                            "delta (Mtilde + qbar) <= ehat + qhat <= s - alpha1^-1(lhat/2) (docs/theory.md 3.1)"));
  out.push_back(CheckLessEq("a-priori ebar <= ehat", r.ebar, r.ehat, "hypothesis-unmet:a-priori", "docs/theory.md 2.4 item 4"));
  out.push_back(CheckLessEq("a-priori qbar <= qhat", r.qbar, r.qhat, "hypothesis-unmet:a-priori", "docs/theory.md 2.4 item 4"));
  out.push_back(CheckLessEq("sanity wbar <= LipL Mtilde", Lo(q.wbar), Hi(q.LipL) * Hi(q.Mtilde),
                            "internal-inconsistency", "docs/theory.md section 1"));
  for (const Condition& c : rules.limits) {
    const BoundEntry* e = t.Find(c.check);
    const Interval bound = e && e->provable ? Interval(e->provable->lower()) : Interval::empty();
    out.push_back(CheckLessEq(ToString(t.method) + " " + c.check, c.value(r), bound, c.reason, e ? e->label : c.check));
  }
  if (rules.finite_step_a2) out.push_back(FiniteStepFinding(r));
  return out;
}

/// The A2 finite-step check on the wbar annulus (OBC, Assumption 2).
Quantity FiniteStepCheck(const Problem& p, const PaperResult& r, const CertifyOptions& o, double t_start) {
  Quantity a2;
  a2.name = "A2";
  a2.side = RigorousSide::kLower;
  a2.note = "inf over the wbar annulus of the finite-step (Euler) decay-rate bound";
  Objective f;
  const Interval delta = r.delta;
  f.enclose = [&p, delta](const IVec& b) { return FiniteStepRate(p, b, delta); };
  BnbOptions bo;
  bo.rel_tol = o.tol;
  bo.abs_tol = 0.0;
  bo.parallel = o.parallel;
  bo.progress = o.progress;
  bo.progress_label = "A2";
  bo.max_seconds = std::max(0.05, o.budget_seconds - (NowSeconds() - t_start));
  if (o.max_boxes) bo.max_boxes = *o.max_boxes;
  bo.threshold = r.quantities.wbar.enclosure.lower() / 2.0;
  const double inner = (Interval(r.quantities.sstar.enclosure.lower()) / Interval(2.0)).lower();
  const BnbResult res = Minimize(f, Region::Annulus(p.n(), inner, r.quantities.Rc), bo);
  a2.boxes = res.boxes_processed;
  a2.seconds = res.seconds;
  a2.stop = ToString(res.stop);
  a2.stopped_by = BudgetOf(res.stop);
  a2.enclosure = IsEmpty(res.enclosure) ? res.enclosure : Interval(res.enclosure.lower(), kInf, true);
  // ok() needs finite ends: keep the certified lower end with the threshold as the upper.
  if (std::isfinite(res.enclosure.lower()))
    a2.enclosure = Interval(res.enclosure.lower(), std::max(res.enclosure.lower(), *bo.threshold), true);
  return a2;
}

std::string ControllerText(Method m) {
  switch (m) {
    case Method::kDia: return "DiA (Dini aiming, docs/theory.md 3.2) with the certified r";
    case Method::kInfc: return "InfC (inf-convolution control, docs/theory.md 3.4) with the certified alpha";
    case Method::kObc: break;
  }
  return "OBC (optimization-based control, docs/theory.md 3.3): any input minimising the predicted decay";
}

}  // namespace

bool PaperResult::reproducible() const {
  return quantities.reproducible() && !(euler_decay && euler_decay->stopped_by == BudgetStop::kSeconds);
}

const MethodTable& PaperResult::table() const {
  for (const MethodTable& t : tables)
    if (t.method == method) return t;
  throw std::logic_error("PaperResult: no table for method " + ToString(method));
}

QuantityOptions MainJobQuantityOptions(const Problem& p, const CertifyOptions& o) {
  const ProblemDefaults def = p.defaults();
  QuantityOptions qo;
  qo.S = o.S ? *o.S : Interval(def.S);
  qo.s = o.s ? *o.s : Interval(def.s);
  if (!(qo.s.upper() < qo.S.lower())) throw std::invalid_argument("s must be smaller than S");
  qo.ehat = o.ehat ? *o.ehat : qo.s / Interval(8.0);
  qo.qhat = o.qhat ? *o.qhat : qo.s / Interval(8.0);
  qo.margin = o.margin;
  qo.tol = o.tol;
  qo.parallel = o.parallel;
  qo.progress = o.progress;
  qo.stop_at_counterexample = o.stop_at_counterexample;
  // A method with the A2 finite-step check (OBC) keeps a fifth of the budget for it.
  const std::optional<Method> method = ParseMethod(o.method);
  qo.budget_seconds = method && RulesOf(*method).finite_step_a2 ? 0.8 * o.budget_seconds : o.budget_seconds;
  if (o.max_boxes) qo.max_boxes = *o.max_boxes;
  return qo;
}

PaperResult PaperConstruction::RunDetailed(const Problem& p, const CertifyOptions& o) const {
  const std::optional<Method> method = ParseMethod(o.method);
  if (!method) throw std::invalid_argument("--method must be obc, dia or infc (got '" + o.method + "')");
  const double t_start = NowSeconds();
  const ProblemDefaults def = p.defaults();
  PaperResult r;
  r.method = *method;
  r.problem_name = p.name();
  r.problem_description = p.description();
  r.n = p.n();
  r.m = p.m();
  r.U = p.input_box();
  const QuantityOptions qo = MainJobQuantityOptions(p, o);
  r.S = qo.S;
  r.s = qo.s;
  r.ehat = qo.ehat;
  r.qhat = qo.qhat;
  r.r = o.r ? *o.r : Interval(def.r);
  r.alpha = o.alpha ? *o.alpha : Interval(def.alpha);
  r.max_boxes = o.max_boxes;
  r.budget_seconds = o.budget_seconds;
  r.quantities = ComputeQuantities(p, qo);
  r.phase_seconds = r.quantities.phase_seconds;
  r.counterexample = r.quantities.violation;

  // delta: user, or the largest admissible (capped by the problem default).
  const auto tables = [&] {
    r.tables.clear();
    const Table1Inputs in = MakeInputs(r);
    for (Method m : {Method::kObc, Method::kDia, Method::kInfc}) r.tables.push_back(CalcTable1(m, in));
  };
  r.delta = o.delta ? *o.delta : Interval(def.delta);
  r.delta_source = o.delta ? "user" : "problem default";
  tables();
  if (!o.delta && r.method != Method::kDia) {
    const std::optional<Interval>& lim = r.table().delta_limit;
    if (lim && !IsEmpty(*lim) && lim->lower() > 0.0 && lim->lower() < def.delta) {
      // A little below the limit, so that the delta conditions hold with outward rounding.
      r.delta = Interval(lim->lower() * (1.0 - 0x1p-20));
      r.delta_source = "largest admissible";
      tables();
    }
  }
  const MethodTable& t = r.table();
  if (t.ebar_certified && t.qbar_certified && !IsEmpty(*t.ebar_certified) && !IsEmpty(*t.qbar_certified) &&
      t.ebar_certified->lower() >= 0.0 && t.qbar_certified->lower() >= 0.0) {
    r.ebar = Interval(std::min(t.ebar_certified->lower(), r.ehat.lower()));
    r.qbar = Interval(std::min(t.qbar_certified->lower(), r.qhat.lower()));
  } else if (r.method == Method::kDia) {
    r.ebar = Interval(0.0);
    r.qbar = Interval(0.0);
  }

  if (RulesOf(r.method).finite_step_a2 && !r.counterexample && r.quantities.wbar.ok() &&
      r.quantities.sstar.ok() && r.quantities.wbar.enclosure.lower() > 0.0) {
    const double t0 = NowSeconds();
    r.euler_decay = FiniteStepCheck(p, r, o, t_start);
    r.phase_seconds.emplace_back("A2", NowSeconds() - t0);
  }

  r.certificate = Combine(Findings(r));
  r.seconds = NowSeconds() - t_start;
  return r;
}

ConstructionResult PaperConstruction::Summary(const PaperResult& r) {
  ConstructionResult c;
  c.construction = "paper";
  c.method = r.method;
  c.certificate = r.certificate;
  c.region.S = r.S;
  c.region.s = r.s;
  c.delta = r.delta;
  c.ebar = r.ebar;
  c.qbar = r.qbar;
  c.controller = ControllerText(r.method);
  if (r.counterexample) {
    Counterexample x;
    x.violation = *r.counterexample;
    x.refutes = "the paper's decay hypothesis on the annulus sstar/2 <= |x| <= Rc (no input decreases L there)";
    c.counterexample = x;
  }
  for (const Quantity* q : r.quantities.All()) c.quantities.push_back(*q);
  if (r.euler_decay) c.quantities.push_back(*r.euler_decay);
  for (const Quantity& q : c.quantities) {
    c.budget.boxes += q.boxes;
    c.budget.stopped_by = Worse(c.budget.stopped_by, q.stopped_by);
  }
  c.budget.reproducible = r.reproducible();
  c.seconds = r.seconds;
  return c;
}

ConstructionResult PaperConstruction::Run(const Problem& p, const CertifyOptions& options,
                                          const Evidence& evidence) const {
  (void)evidence;
  return Summary(RunDetailed(p, options));
}

const PaperConstruction& PaperConstruction::Instance() {
  static const PaperConstruction kPaper;
  return kPaper;
}

}  // namespace fbv::bounds
