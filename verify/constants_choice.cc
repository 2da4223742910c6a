#include "verify/constants_choice.h"

#include <cmath>
#include <stdexcept>

#include "bounds/certify.h"
#include "bounds/errors.h"
#include "bounds/quantities.h"

namespace fbv::verify {

ChosenConstants ChooseLemmaConstants(const bounds::Problem& problem, const ConstantsRequest& q) {
  const std::string& mode = q.mode;
  if (mode != "auto" && mode != "theory" && mode != "certified" && mode != "sampled")
    throw bounds::UsageError("--constants must be auto, theory, certified or sampled");
  if (q.margin && !(std::isfinite(*q.margin) && *q.margin >= 0))
    throw bounds::UsageError("--margin must be a finite number >= 0");
  bounds::CertifyOptions main_job;
  main_job.method = MethodName(q.method);
  if (q.S) main_job.S = bounds::Interval(*q.S);
  if (q.s) main_job.s = bounds::Interval(*q.s);
  main_job.margin = q.margin;
  main_job.budget_seconds = q.budget_seconds;
  main_job.progress = q.progress;
  main_job.parallel = q.parallel;
  main_job.ehat = q.ehat;
  main_job.qhat = q.qhat;
  bounds::QuantityOptions qo;
  try {
    qo = bounds::MainJobQuantityOptions(problem, main_job);
  } catch (const std::invalid_argument& e) {
    throw bounds::UsageError(std::string("verify: ") + e.what());
  }
  const double ehat = qo.ehat.lower(), qhat = qo.qhat.lower();
  const double main_margin = qo.margin ? *qo.margin : (qo.ehat + qo.qhat).upper();
  // The closed forms are for S = 1, s = 0.4 (docs/theory.md 8): another S or s is not theirs.
  const bool theory_radii = (!q.S || *q.S == 1.0) && (!q.s || *q.s == 0.4) && !q.margin;
  ChosenConstants out;
  std::optional<LemmaConstants> k;
  if ((mode == "auto" && theory_radii) || mode == "theory") {
    k = TheoryExampleConstantsAtFixedPoint(problem.name(), q.method, q.controller.delta, q.ebar, q.qbar,
                                           q.controller.r, q.controller.alpha);
    if (mode == "theory" && (!k || !theory_radii))
      throw bounds::UsageError("--constants theory: no docs/theory.md section 8 values for '" + problem.name() +
                               "'" + (k ? " with these --S, --s, --margin (they are for S = 1, s = 0.4)" : ""));
  }
  std::string certified_unavailable;
  if (!k && (mode == "certified" || mode == "auto")) {
    try {
      const bounds::Quantities quantities = bounds::ComputeQuantities(problem, qo);
      k = CertifiedLemmaConstants(problem, quantities, qo, q.ebar, 0.1 * q.budget_seconds, &certified_unavailable);
    } catch (const bounds::Cancelled&) {
      throw;
    } catch (const std::exception& e) {
      if (mode == "certified") throw;
      certified_unavailable = e.what();
    }
    if (!k && mode == "certified")
      throw bounds::UsageError("--constants certified: unavailable: " + certified_unavailable);
    if (!k)
      out.notes.push_back("certified constants unavailable (" + certified_unavailable + "); using sampled estimates");
  }
  if (!k) {
    k = EstimateConstants(problem, qo.S.upper(), qo.s.lower(), ehat, qhat, main_margin, q.ebar, 4000, q.seed);
    k->certified_unavailable = certified_unavailable;
  }
  out.constants = *k;
  return out;
}

}  // namespace fbv::verify
