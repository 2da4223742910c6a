#include "bounds/certify.h"

#include "bounds/constructions/registry.h"
#include "bounds/clock.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace fbv::bounds {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();


/// "paper, sublevel, local": the registered ids, for messages.
std::string RegisteredIds() {
  std::string ids;
  for (const Construction* c : Constructions()) ids += (ids.empty() ? "" : ", ") + c->id();
  return ids;
}

}  // namespace

std::optional<std::string> CertifyOptions::Validate() const {
  if (!ParseMethod(method))
    return "--method must be obc, dia or infc (got '" + method + "')";
  if (construction != "best" && !FindConstruction(construction))
    return "--construction must be best or a registered construction (" + RegisteredIds() + "), got '" +
           construction + "'";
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
  if (construction == "best") {
    // "best" runs the constructions that apply (local certifies OBC only); one must.
    std::string why;
    for (const Construction* c : Constructions()) {
      const auto msg = c->Validate(*this);
      if (!msg) return std::nullopt;
      why += (why.empty() ? "" : "; ") + c->id() + ": " + *msg;
    }
    return "no registered construction applies to these options (" + why + ")";
  } else if (auto msg = FindConstruction(construction)->Validate(*this)) {
    return *msg;
  }
  return std::nullopt;
}

bool CertifyResult::reproducible() const {
  if (chosen < 0 || certificates.empty()) return PaperResult::reproducible();
  for (const ConstructionResult& c : certificates)
    if (!c.budget.reproducible) return false;
  return true;
}

const ConstructionResult* CertifyResult::Chosen() const {
  return chosen >= 0 && chosen < static_cast<int>(certificates.size()) ? &certificates[chosen] : nullptr;
}

CertifyResult Certify(const Problem& p, const CertifyOptions& o) {
  if (auto msg = o.Validate()) throw std::invalid_argument(*msg);
  const double t_start = NowSeconds();
  std::vector<const Construction*> run;
  if (o.construction == "best") {
    for (const Construction* c : Constructions())
      if (!c->Validate(o)) run.push_back(c);
  } else {
    run.push_back(FindConstruction(o.construction));
  }
  CertifyResult r;
  r.construction = o.construction;
  Evidence evidence;
  for (const Construction* c : run) {
    if (c == &PaperConstruction::Instance()) {
      // The reference row: its full result fills the paper's fields of CertifyResult.
      static_cast<PaperResult&>(r) = PaperConstruction::Instance().RunDetailed(p, o);
      r.certificates.push_back(PaperConstruction::Summary(r));
      evidence.paper = &r.quantities;
    } else {
      r.certificates.push_back(c->Run(p, o, evidence));
    }
    if (r.certificates.back().construction.empty()) r.certificates.back().construction = c->id();
    if (r.certificates.back().title.empty()) r.certificates.back().title = c->title();
  }
  r.chosen = run.size() == 1 ? 0 : ChooseBest(r.certificates);
  const bool paper_ran = evidence.paper != nullptr;
  if (!paper_ran) {
    // The problem and the radii are the same for every construction; the rest is the chosen one's.
    const QuantityOptions qo = MainJobQuantityOptions(p, o);
    r.method = *ParseMethod(o.method);
    r.problem_name = p.name();
    r.problem_description = p.description();
    r.n = p.n();
    r.m = p.m();
    r.U = p.input_box();
    r.S = qo.S;
    r.s = qo.s;
    r.ehat = qo.ehat;
    r.qhat = qo.qhat;
    r.max_boxes = o.max_boxes;
    r.budget_seconds = o.budget_seconds;
  }
  if (const ConstructionResult* c = r.Chosen()) {
    r.certificate = c->certificate;
    if (!paper_ran) {
      r.delta = c->delta;
      r.ebar = c->ebar;
      r.qbar = c->qbar;
      if (c->counterexample) r.counterexample = c->counterexample->violation;
    }
  }
  r.seconds = NowSeconds() - t_start;
  return r;
}

FindSResult FindS(const Problem& p, const CertifyOptions& o, double budget_seconds, int max_trials) {
  const double t_start = NowSeconds();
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
        context += ", " + FormatDuration(std::max(0.0, budget_seconds - (NowSeconds() - t_start))) + " left";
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
    return std::isinf(budget_seconds) || budget_seconds - (NowSeconds() - t_start) > 0.5 * co.budget_seconds;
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
  out.seconds = NowSeconds() - t_start;
  return out;
}

}  // namespace fbv::bounds
