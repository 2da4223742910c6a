#include "verify/constants_choice.h"

#include <algorithm>
#include <optional>

#include "bounds/errors.h"
#include "bounds/quantities.h"

namespace fbv::verify {

namespace {

/// Constants from the certified branch and bound (bounds/quantities.h); nullopt if any is not ok.
std::optional<LemmaConstants> CertifiedConstants(const bounds::Problem& p, double S, double s,
                                                 double rho_m, double ebar, double budget,
                                                 bounds::Progress* progress) {
  bounds::QuantityOptions qo;
  qo.S = bounds::Interval(S);
  qo.s = bounds::Interval(s);
  qo.ehat = bounds::Interval(s / 8);
  qo.qhat = bounds::Interval(s / 8);
  qo.margin = rho_m;
  qo.budget_seconds = budget;
  qo.progress = progress;
  const bounds::Quantities q = bounds::ComputeQuantities(p, qo);
  for (const bounds::Quantity* x : q.All())
    if (!x->ok()) return std::nullopt;
  LemmaConstants c;
  c.S = S, c.s = s, c.ehat = s / 8, c.qhat = s / 8;
  c.Lhat = q.Lhat.rigorous(), c.Sstar = q.Sstar.rigorous(), c.Lhatstar = q.Lhatstar.rigorous();
  c.LipL = q.LipL.rigorous(), c.Lipf = q.Lipf.rigorous(), c.Mtilde = q.Mtilde.rigorous();
  c.shat = q.shat.rigorous(), c.lhat = q.lhat.rigorous(), c.sstar = q.sstar.rigorous();
  c.wbar = q.wbar.rigorous(), c.Rc = q.Rc;
  // Not among the certified quantities: sup of L over B_{Sstar + ebar}, sampled.
  c.Lhatstar_e = EstimateConstants(p, S, s, s / 8, s / 8, rho_m, ebar, 2000, 7).Lhatstar_e;
  c.Lhatstar_e = std::max(c.Lhatstar_e, c.Lhatstar);
  c.certified = true;
  c.source = "bounds::ComputeQuantities (certified enclosures, rigorous sides; Lhatstar_e sampled)";
  return c;
}

}  // namespace

ChosenConstants ChooseLemmaConstants(const bounds::Problem& problem, const ConstantsRequest& q) {
  const std::string& mode = q.mode;
  ChosenConstants out;
  // The enlarged ball needs Mtilde and LipL, so the margin is iterated.
  const auto margin = [&](const LemmaConstants& c) {
    return EnlargementMargin(q.controller.delta, c.Mtilde, q.ebar, q.qbar, q.controller.r,
                             q.controller.alpha, c.LipL);
  };
  std::optional<LemmaConstants> k;
  if (mode == "auto" || mode == "theory") {
    k = TheoryExampleConstants(problem.name(), 1.0);
    for (int it = 0; k && it < 3; ++it) k = TheoryExampleConstants(problem.name(), k->Sstar + margin(*k));
    if (!k && mode == "theory")
      throw bounds::UsageError("--constants theory: no docs/theory.md section 8 values for '" + problem.name() + "'");
  }
  if (!k && mode != "certified" && mode != "sampled" && mode != "auto")
    throw bounds::UsageError("--constants must be auto, theory, certified or sampled");
  LemmaConstants est;
  if (!k) {
    est = EstimateConstants(problem, q.S, q.s, q.s / 8, q.s / 8, 0.5, q.ebar, 4000, q.seed);
    est = EstimateConstants(problem, q.S, q.s, q.s / 8, q.s / 8, margin(est), q.ebar, 4000, q.seed);
  }
  if (!k && (mode == "certified" || mode == "auto")) {
    try {
      k = CertifiedConstants(problem, q.S, q.s, margin(est), q.ebar, q.budget_seconds, q.progress);
    } catch (const bounds::Cancelled&) {
      throw;
    } catch (const std::exception& e) {
      if (mode == "certified") throw;
      out.notes.push_back(std::string("certified constants failed (") + e.what() + ")");
    }
    if (!k && mode == "certified")
      throw bounds::UsageError("--constants certified: a quantity could not be enclosed within the budget");
    if (!k) out.notes.push_back("certified constants unavailable; using sampled estimates");
  }
  out.constants = k ? *k : est;
  return out;
}

}  // namespace fbv::verify
