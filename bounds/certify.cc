#include "bounds/certify.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace fbv::bounds {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Interval Lo(const Quantity& q) { return q.ok() ? Interval(q.enclosure.lower()) : Interval::empty(); }
Interval Hi(const Quantity& q) { return q.ok() ? Interval(q.enclosure.upper()) : Interval::empty(); }

/// Positive and finite lower end.
Finding CheckPositive(const std::string& check, const Interval& v, const std::string& reason,
                      const std::string& detail) {
  return CheckLessEq(check, Interval(std::numeric_limits<double>::denorm_min()), v, reason, detail);
}

Table1Inputs MakeInputs(const CertifyResult& r) {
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

IVec PointBox(const Vec& x) {
  IVec b(x.size());
  for (int i = 0; i < x.size(); ++i) b[i] = Interval(x[i]);
  return b;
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

void AddFindings(CertifyResult& r, std::vector<Finding>& out) {
  const Quantities& q = r.quantities;
  const MethodTable& t = r.table();
  if (r.counterexample) {
    Finding f;
    f.check = "decay (eqn:decay) on the annulus sstar/2 <= |x| <= Rc";
    f.verdict = Verdict::kRefuted;
    f.witness = r.counterexample->x;
    f.margin = -r.counterexample->min_dini;
    f.reason = "no-decay-direction";
    f.detail = "at the witness every u in U gives D_{f(x,u)} L(x) >= " +
               std::to_string(r.counterexample->min_dini.lower()) + " >= 0 (interval re-check over all of U): w(x) <= 0";
    out.push_back(f);
  }
  if (r.method == "dia") {
    Finding f;
    f.check = "DiA Theorem 1 with Remark 1";
    f.reason = "dia-seed-infeasible";
    f.detail = t.status;
    out.push_back(f);
  }
  for (const Quantity* x : q.All()) {
    if (x->informational) continue;  // no certificate of this run uses it (Sstar or Sreach)
    Finding f;
    f.check = "enclosure of " + x->name;
    f.detail = x->note;
    if (x->ok()) {
      f.verdict = Verdict::kCertified;
      f.reason.clear();
      f.margin = x->enclosure;
    } else {
      f.reason = x->stop == "not run" ? "not-computed:" + x->name : "nan:" + x->name + ":" + x->stop;
    }
    out.push_back(f);
  }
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
  if (r.method == "dia") need = boost::numeric::max(need, r.r);
  if (r.method == "infc") need = boost::numeric::max(need, r.ebar + Square(r.alpha) * Hi(q.LipL));
  out.push_back(CheckLessEq("Rc fixed point", need, Interval(rho_m.lower()), "hypothesis-unmet:Rc",
                            "Rc - Sstar >= max{delta (Mtilde + qbar), ebar, method term} (docs/theory.md 2.4 item 1)"));
  // Decay domain (docs/theory.md 2.4 item 2).
  const Interval half_core = Lo(q.sstar) / Interval(2.0);
  if (r.method == "infc") {
    out.push_back(CheckLessEq("decay domain", r.ebar + Square(r.alpha) * Hi(q.LipL), half_core,
                              "hypothesis-unmet:decay-domain", "ebar + alpha^2 LipL <= sstar/2"));
  } else {
    out.push_back(CheckLessEq("decay domain", r.ebar, half_core, "hypothesis-unmet:decay-domain", "ebar <= sstar/2"));
    if (r.method == "dia")
      out.push_back(CheckLessEq("decay domain (DiA)", r.r, half_core, "hypothesis-unmet:decay-domain", "r <= sstar/2"));
  }
  out.push_back(CheckLessEq("H3 stay-in", r.delta * Interval(4.0) * Hi(q.LipL) * Mq, Lo(q.lhat),
                            "hypothesis-unmet:H3", "delta <= lhat / (4 LipL (Mtilde + qbar)) (docs/theory.md 3.1)"));
  out.push_back(CheckLessEq("H4 inter-sample margin", jump, r.ehat + r.qhat, "hypothesis-unmet:H4",
                            "delta (Mtilde + qbar) <= ehat + qhat <= s - alpha1^-1(lhat/2) (docs/theory.md 3.1)"));
  out.push_back(CheckLessEq("a-priori ebar <= ehat", r.ebar, r.ehat, "hypothesis-unmet:a-priori", "docs/theory.md 2.4 item 4"));
  out.push_back(CheckLessEq("a-priori qbar <= qhat", r.qbar, r.qhat, "hypothesis-unmet:a-priori", "docs/theory.md 2.4 item 4"));
  out.push_back(CheckLessEq("sanity wbar <= LipL Mtilde", Lo(q.wbar), Hi(q.LipL) * Hi(q.Mtilde),
                            "internal-inconsistency", "docs/theory.md section 1"));
  const auto limit = [&](const std::string& key, const Interval& value, const std::string& reason) {
    const BoundEntry* e = t.Find(key);
    const Interval bound = e && e->provable ? Interval(e->provable->lower()) : Interval::empty();
    out.push_back(CheckLessEq(t.method + " " + key, value, bound, reason, e ? e->label : key));
  };
  if (r.method == "obc") {
    limit("delta_combined", r.delta, "hypothesis-unmet:E9-delta");
    Finding f;
    f.check = "A2 finite step (Assumption 2, E8c)";
    f.detail = "L(x + delta f(x,u_X)) - L(x) <= -delta wbar/2 on every box of the annulus";
    if (r.euler_decay && r.euler_decay->ok()) {
      f.margin = r.euler_decay->enclosure - Lo(q.wbar) / Interval(2.0);
      if (f.margin.lower() > 0.0) {
        f.verdict = Verdict::kCertified;
        f.reason.clear();
      } else {
        f.reason = "hypothesis-unmet:A2:" + r.euler_decay->stop;
      }
    } else {
      f.reason = r.euler_decay ? "nan:A2:" + r.euler_decay->stop : "not-computed:A2";
    }
    out.push_back(f);
  } else if (r.method == "infc") {
    limit("alpha_I2", r.alpha, "hypothesis-unmet:I2");
    limit("alpha_offset", r.alpha, "hypothesis-unmet:infc-offset");
    limit("delta_I3", r.delta, "hypothesis-unmet:I3");
    limit("delta_I5", r.delta, "hypothesis-unmet:I5");
  }
}

}  // namespace

std::optional<std::string> CertifyOptions::Validate() const {
  if (method != "obc" && method != "dia" && method != "infc")
    return "--method must be obc, dia or infc (got '" + method + "')";
  const auto positive = [](const std::optional<Interval>& v) {
    return !v || (IsFinite(*v) && v->lower() > 0.0);
  };
  const auto nonneg = [](const std::optional<Interval>& v) {
    return !v || (IsFinite(*v) && v->lower() >= 0.0);
  };
  if (!positive(S)) return "--S must be a finite number > 0";
  if (!positive(s)) return "--s must be a finite number > 0";
  if (!nonneg(ehat)) return "--ehat must be a finite number >= 0";
  if (!nonneg(qhat)) return "--qhat must be a finite number >= 0";
  if (margin && !(std::isfinite(*margin) && *margin >= 0.0)) return "--margin must be a finite number >= 0";
  if (!positive(delta)) return "--delta must be a finite number > 0";
  if (!positive(r)) return "--r must be a finite number > 0";
  if (!positive(alpha)) return "--alpha must be a finite number > 0";
  if (S && s && !(s->upper() < S->lower())) return "--s must be smaller than --S";
  if (!(tol > 0.0 && tol < 1.0)) return "--tol must be in (0, 1)";
  if (!(budget_seconds > 0.0) || (std::isinf(budget_seconds) && !max_boxes))
    return "--budget-seconds must be > 0";
  if (max_boxes && *max_boxes < 1) return "--max-boxes must be >= 1";
  return std::nullopt;
}

bool CertifyResult::reproducible() const {
  return quantities.reproducible() && !(euler_decay && euler_decay->stopped_by == BudgetStop::kSeconds);
}

const MethodTable& CertifyResult::table() const {
  for (const MethodTable& t : tables)
    if (t.method == method) return t;
  throw std::logic_error("CertifyResult: no table for method " + method);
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
  qo.budget_seconds = o.method == "obc" ? 0.8 * o.budget_seconds : o.budget_seconds;
  if (o.max_boxes) qo.max_boxes = *o.max_boxes;
  return qo;
}

CertifyResult Certify(const Problem& p, const CertifyOptions& o) {
  if (auto msg = o.Validate()) throw std::invalid_argument(*msg);
  const double t_start = Now();
  const ProblemDefaults def = p.defaults();
  CertifyResult r;
  r.method = o.method;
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
    for (const char* m : {"obc", "dia", "infc"}) r.tables.push_back(CalcTable1(m, in));
  };
  r.delta = o.delta ? *o.delta : Interval(def.delta);
  r.delta_source = o.delta ? "user" : "problem default";
  tables();
  if (!o.delta && r.method != "dia") {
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
  } else if (r.method == "dia") {
    r.ebar = Interval(0.0);
    r.qbar = Interval(0.0);
  }

  if (r.method == "obc" && !r.counterexample && r.quantities.wbar.ok() && r.quantities.sstar.ok() &&
      r.quantities.wbar.enclosure.lower() > 0.0) {
    const double t0 = Now();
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
    bo.max_seconds = std::max(0.05, o.budget_seconds - (Now() - t_start));
    if (o.max_boxes) bo.max_boxes = *o.max_boxes;
    bo.threshold = r.quantities.wbar.enclosure.lower() / 2.0;
    const double inner = (Interval(r.quantities.sstar.enclosure.lower()) / Interval(2.0)).lower();
    const BnbResult res = Minimize(f, Region::Annulus(p.n(), inner, r.quantities.Rc), bo);
    a2.boxes = res.boxes_processed;
    a2.seconds = res.seconds;
    a2.stop = ToString(res.stop);
    a2.stopped_by = BudgetOf(res.stop);
    a2.enclosure = IsEmpty(res.enclosure) ? res.enclosure
                                          : Interval(res.enclosure.lower(), kInf, true);
    // ok() needs finite ends: keep the certified lower end with the threshold as the upper.
    if (std::isfinite(res.enclosure.lower()))
      a2.enclosure = Interval(res.enclosure.lower(), std::max(res.enclosure.lower(), *bo.threshold), true);
    r.euler_decay = a2;
    r.phase_seconds.emplace_back("A2", Now() - t0);
  }

  std::vector<Finding> findings;
  AddFindings(r, findings);
  r.certificate = Combine(std::move(findings));
  r.seconds = Now() - t_start;
  return r;
}

FindSResult FindS(const Problem& p, const CertifyOptions& o, double budget_seconds, int max_trials) {
  const double t_start = Now();
  FindSResult out;
  const ProblemDefaults def = p.defaults();
  const double s = o.s ? o.s->upper() : def.s;
  double S0 = o.S ? o.S->lower() : def.S;
  const int planned = std::max(2, max_trials);
  CertifyOptions co = o;
  co.budget_seconds = std::max(0.5, budget_seconds / planned);
  co.stop_at_counterexample = true;
  const auto trial = [&](double S) {
    co.S = Interval(S);
    if (o.progress) {
      char S_text[32];
      std::snprintf(S_text, sizeof S_text, "%.6g", S);
      std::string context = "find-S step " + std::to_string(out.trials.size() + 1) + "/" +
                            std::to_string(max_trials) + ", S = " + S_text;
      if (!out.trials.empty()) context += ", last " + ToString(out.trials.back().verdict);
      if (std::isfinite(budget_seconds))
        context += ", " + FormatDuration(std::max(0.0, budget_seconds - (Now() - t_start))) + " left";
      o.progress->SetContext(context);
    }
    CertifyResult r = Certify(p, co);
    FindSTrial tr;
    tr.S = S;
    tr.verdict = r.certificate.verdict;
    tr.reason = r.certificate.reason;
    tr.seconds = r.seconds;
    tr.wbar_lower = r.quantities.wbar.ok() ? r.quantities.wbar.enclosure.lower() : std::nan("");
    tr.reproducible = r.reproducible();
    out.trials.push_back(tr);
    return r;
  };
  const auto time_left = [&] {
    return std::isinf(budget_seconds) || budget_seconds - (Now() - t_start) > 0.5 * co.budget_seconds;
  };
  double lo = s;      // largest S known certified (s itself is the trivial lower end)
  double hi = S0;     // smallest S known not certified
  CertifyResult first = trial(S0);
  if (first.certificate.verdict == Verdict::kCertified) {
    out.S_max = S0;
    out.at_S_max = first;
    lo = S0;
    hi = kInf;
    for (int k = 0; k < 4 && static_cast<int>(out.trials.size()) < max_trials && time_left(); ++k) {
      const double S = lo * 1.5;
      CertifyResult r = trial(S);
      if (r.certificate.verdict != Verdict::kCertified) {
        hi = S;
        break;
      }
      lo = S;
      out.S_max = S;
      out.at_S_max = std::move(r);
    }
  } else {
    out.best_attempt = first;
  }
  while (std::isfinite(hi) && hi - lo > 0.01 * hi && static_cast<int>(out.trials.size()) < max_trials &&
         time_left()) {
    const double S = 0.5 * (lo + hi);
    if (!(S > s)) break;
    CertifyResult r = trial(S);
    if (r.certificate.verdict == Verdict::kCertified) {
      lo = S;
      out.S_max = S;
      out.at_S_max = std::move(r);
    } else {
      hi = S;
      out.best_attempt = std::move(r);
    }
  }
  if (!out.S_max) {
    bool all_refuted = !out.trials.empty();
    for (const FindSTrial& t : out.trials) all_refuted = all_refuted && t.verdict == Verdict::kRefuted;
    if (all_refuted) {
      // Every radius tried has a re-checked counterexample in its decay annulus: no budget helps.
      out.reason = "every S tried in (s, " + std::to_string(S0) + "] is REFUTED, down to S = " +
                   std::to_string(out.trials.back().S) + " (" + out.trials.back().reason +
                   "): the counterexamples lie in the decay annulus of every certificate with this s "
                   "(S must exceed s = " + std::to_string(s) + "; a smaller --s may admit one)";
    } else {
      out.reason = "no S in (s, " + std::to_string(S0) + "] certified within the budget; the smallest S tried (" +
                   std::to_string(out.trials.back().S) + ") gave " + ToString(out.trials.back().verdict) +
                   " (" + out.trials.back().reason + ")";
    }
  } else {
    out.reason = std::isfinite(hi) ? "bracket [" + std::to_string(lo) + ", " + std::to_string(hi) + ")"
                                   : "certified up to the largest S tried";
  }
  if (o.progress) o.progress->SetContext("");
  out.seconds = Now() - t_start;
  return out;
}

}  // namespace fbv::bounds
