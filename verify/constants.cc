#include "verify/constants.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "bounds/branch_and_bound.h"

#include "verify/controllers.h"
#include "verify/sampling.h"

namespace fbv::verify {

namespace {

Vec RandomInput(const bounds::Problem& problem, std::mt19937_64& rng, bool vertex) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto& box = problem.input_box();
  Vec u(box.size());
  for (size_t i = 0; i < box.size(); ++i) {
    const double t = vertex ? (uniform(rng) < 0.5 ? 0.0 : 1.0) : uniform(rng);
    u[i] = box[i].lower() + t * (box[i].upper() - box[i].lower());
  }
  return u;
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

/// max / min that keep a NaN of either argument (std::max and std::min drop a NaN second
/// argument, which would let an undefined sample vanish from an estimate).
double MaxKeepNan(double a, double b) { return std::isnan(a) || std::isnan(b) ? kNan : std::max(a, b); }
double MinKeepNan(double a, double b) { return std::isnan(a) || std::isnan(b) ? kNan : std::min(a, b); }

double SampledSup(const bounds::Problem& problem, std::mt19937_64& rng, double R, int samples) {
  double sup = problem.L(Vec::Zero(problem.n()));
  for (int i = 0; i < samples; ++i) {
    // Half on the sphere (where a radially growing L peaks), half inside.
    const Vec x = (i % 2 == 0) ? Vec(R * RandomUnit(rng, problem.n()))
                               : RandomInAnnulus(rng, problem.n(), 0.0, R);
    sup = MaxKeepNan(sup, problem.L(x));
  }
  return sup;
}

}  // namespace

double EnlargementMargin(Method method, double delta, double Mtilde, double ebar, double qbar,
                         double r, double alpha, double LipL) {
  double margin = MaxKeepNan(delta * (Mtilde + qbar), ebar);
  if (method == Method::kDia) margin = MaxKeepNan(margin, r);
  if (method == Method::kInfc) margin = MaxKeepNan(margin, ebar + alpha * alpha * LipL);
  return margin;
}

std::optional<LemmaConstants> TheoryExampleConstantsAtFixedPoint(const std::string& name,
                                                                 Method method, double delta,
                                                                 double ebar, double qbar, double r,
                                                                 double alpha) {
  std::optional<LemmaConstants> k = TheoryExampleConstants(name, 1.0);
  if (!k) return std::nullopt;
  const auto need = [&](const LemmaConstants& c) {
    return EnlargementMargin(method, delta, c.Mtilde, ebar, qbar, r, alpha, c.LipL);
  };
  double margin = need(*k);
  for (int it = 0; it < 60 && std::isfinite(margin); ++it) {
    k = TheoryExampleConstants(name, k->Sstar + margin);
    const double required = need(*k);
    if (required <= k->Rc - k->Sstar) return k;  // as the lemma checks test it (rounded)
    margin = std::max(required, margin) * (1 + 1e-3);
  }
  return k;
}

std::optional<LemmaConstants> TheoryExampleConstants(const std::string& name, double Rc) {
  LemmaConstants c;
  c.S = 1.0, c.s = 0.4, c.ehat = 0.05, c.qhat = 0.05, c.shat = 0.3, c.Rc = Rc;
  c.certified = false;
  c.source = "docs/theory.md section 8 (exact values; LipL, Lipf, Mtilde in closed form on B_Rc)";
  if (name == "e1" || name == "e2" || name == "e4") {
    c.Lhat = 1, c.Sstar = 1, c.Lhatstar = 1, c.Lhatstar_e = Rc * Rc, c.LipL = 2 * Rc;
    c.lhat = 0.09, c.sstar = 0.15;
    if (name == "e1") c.Lipf = 0, c.Mtilde = 1, c.wbar = 0.15;
    if (name == "e2") c.Lipf = 0.5, c.Mtilde = Rc / 2 + 1, c.wbar = 0.144375;
    if (name == "e4") c.Lipf = 1, c.Mtilde = Rc + std::sqrt(2.0), c.wbar = 0.15;
    return c;
  }
  if (name == "e3") {
    c.Lhat = 1, c.Sstar = 1, c.Lhatstar = 1, c.Lhatstar_e = Rc, c.LipL = 1, c.Lipf = 0;
    c.Mtilde = 1, c.lhat = 0.3, c.sstar = 0.075, c.wbar = 1;
    return c;
  }
  if (name == "e5") {
    c.Lhat = 2, c.Sstar = 2.288245611, c.Lhatstar = 10.47213595, c.Lhatstar_e = 2 * Rc * Rc;
    c.LipL = 2 * std::sqrt(5.0) * Rc, c.Lipf = std::sqrt(2.0);
    c.Mtilde = std::sqrt(2 * (1 + Rc * Rc));
    c.lhat = 0.03437694101, c.sstar = 0.06555240367, c.wbar = 0.001073990694;
    return c;
  }
  return std::nullopt;
}

LemmaConstants EstimateConstants(const bounds::Problem& problem, double S, double s, double ehat,
                                 double qhat, double rho_m, double ebar, int samples,
                                 std::uint64_t seed) {
  if (samples < 1) throw std::invalid_argument("EstimateConstants: samples must be >= 1, got " + std::to_string(samples));
  std::mt19937_64 rng(seed);
  const int n = problem.n();
  LemmaConstants c;
  c.S = S, c.s = s, c.ehat = ehat, c.qhat = qhat;
  c.certified = false;
  c.source = "sampled estimate (not certified)";
  c.Lhat = SampledSup(problem, rng, S, samples);
  // Sstar: along random rays, the outermost radius (on a grid) with L <= Lhat.
  double Rmax = 4 * S;
  c.Sstar = S;
  for (int i = 0; i < std::max(200, samples / 50); ++i) {
    const Vec d = RandomUnit(rng, n);
    while (problem.L(Rmax * d) <= c.Lhat) Rmax *= 2;
    for (int k = 400; k >= 0; --k) {
      const double t = Rmax * k / 400;
      if (problem.L(t * d) <= c.Lhat) {
        c.Sstar = std::max(c.Sstar, std::min(Rmax, t + Rmax / 400));
        break;
      }
    }
  }
  c.Lhatstar = SampledSup(problem, rng, c.Sstar, samples);
  c.Lhatstar_e = SampledSup(problem, rng, c.Sstar + ebar, samples);
  c.Rc = c.Sstar + rho_m;
  // LipL, Lipf, Mtilde on B_Rc.
  for (int i = 0; i < samples; ++i) {
    const Vec x = (i % 4 == 0) ? Vec(c.Rc * RandomUnit(rng, n)) : RandomInAnnulus(rng, n, 0.0, c.Rc);
    for (const Vec& g : problem.EvalL(x).active_gradients) c.LipL = MaxKeepNan(c.LipL, g.norm());
    const Vec u = RandomInput(problem, rng, i % 2 == 0);
    c.Mtilde = MaxKeepNan(c.Mtilde, problem.F(x, u).norm());
    if (i % 8 == 0) {
      bounds::IVec xi(n), ui(u.size());
      for (int j = 0; j < n; ++j) xi[j] = bounds::Interval(x[j]);
      for (int j = 0; j < u.size(); ++j) ui[j] = bounds::Interval(u[j]);
      const bounds::IMat J = problem.JacobianFx(xi, ui);
      bounds::Mat Jd(J.rows(), J.cols());
      for (int a = 0; a < J.rows(); ++a)
        for (int b = 0; b < J.cols(); ++b) Jd(a, b) = bounds::Mid(J(a, b));
      const bool finite = Jd.allFinite();
      c.Lipf = finite ? MaxKeepNan(c.Lipf, Eigen::JacobiSVD<bounds::Mat>(Jd).singularValues()[0]) : kNan;
    }
  }
  c.shat = s - ehat - qhat;
  // lhat = inf over |x| >= shat of L: multi-start descent on the sphere |x| = shat, plus samples
  // of the annulus out to Sstar.
  double lhat_value = 0;
  DiniAimPoint(problem, Vec::Zero(n), c.shat, SolverPath::kStructured, 24, Vec(), &lhat_value);
  c.lhat = lhat_value;
  for (int i = 0; i < samples / 4; ++i)
    c.lhat = MinKeepNan(c.lhat, problem.L(RandomInAnnulus(rng, n, c.shat, c.Sstar)));
  // sstar: bisection on the sampled sup over B_rho against lhat / 4.
  double lo = 0, hi = c.shat;
  for (int it = 0; it < 30; ++it) {
    const double mid = (lo + hi) / 2;
    (SampledSup(problem, rng, mid, std::max(200, samples / 20)) <= c.lhat / 4 ? lo : hi) = mid;
  }
  c.sstar = lo;
  // wbar = inf of w over the annulus sstar/2 <= |x| <= Rc.
  c.wbar = std::numeric_limits<double>::infinity();
  for (int i = 0; i < samples; ++i) {
    const Vec x = (i % 4 == 0) ? Vec(c.sstar / 2 * RandomUnit(rng, n))
                               : RandomInAnnulus(rng, n, c.sstar / 2, c.Rc);
    c.wbar = MinKeepNan(c.wbar, PointwiseDecay(problem, x, nullptr));
  }
  return c;
}

std::string QuantityFailures(const bounds::Quantities& q) {
  std::string failed, not_run;
  for (const bounds::Quantity* x : q.All()) {
    if (x->ok() || x->informational) continue;
    if (x->stop == "not run") {
      not_run += (not_run.empty() ? "" : ", ") + x->name;
    } else {
      failed += (failed.empty() ? "" : "; ") + x->name + " not finite (search stopped: " + x->stop + ")";
    }
  }
  std::string out = failed;
  if (!not_run.empty()) out += (out.empty() ? "" : "; ") + std::string("not computed: ") + not_run;
  // The reasons explain failures; alone (an informational quantity's) they are no failure.
  if (!out.empty() && !q.problems.empty()) {
    out += " (";
    for (size_t i = 0; i < q.problems.size(); ++i) out += (i ? "; " : "") + q.problems[i];
    out += ")";
  }
  if (q.violation)
    out += (out.empty() ? "" : "; ") + std::string("a state with no decay direction was found at |x| = ") +
           std::to_string(q.violation->norm) + " (the main job is REFUTED there)";
  return out;
}

std::optional<LemmaConstants> CertifiedLemmaConstants(const bounds::Problem& p,
                                                      const bounds::Quantities& q,
                                                      const bounds::QuantityOptions& qo,
                                                      double ebar, double budget_seconds,
                                                      std::string* failure) {
  const std::string why = QuantityFailures(q);
  if (!why.empty()) {
    if (failure) *failure = why;
    return std::nullopt;
  }
  LemmaConstants c;
  c.S = qo.S.upper(), c.s = qo.s.lower(), c.ehat = qo.ehat.lower(), c.qhat = qo.qhat.lower();
  c.Lhat = q.Lhat.rigorous(), c.Sstar = q.Rstar, c.Lhatstar = q.Lhatstar.rigorous();
  c.LipL = q.LipL.rigorous(), c.Lipf = q.Lipf.rigorous(), c.Mtilde = q.Mtilde.rigorous();
  c.shat = q.shat.rigorous(), c.lhat = q.lhat.rigorous(), c.sstar = q.sstar.rigorous();
  c.wbar = q.wbar.rigorous(), c.Rc = q.Rc;
  // sup of L over B_{Sstar + ebar}: upper end of a branch and bound (InfC's Z and D).
  c.Lhatstar_e = std::numeric_limits<double>::infinity();
  std::string lhatstar_e_note = "Lhatstar_e not enclosed: Z, D take their LipL forms";
  if (ebar == 0.0) {
    c.Lhatstar_e = c.Lhatstar, lhatstar_e_note = "Lhatstar_e = Lhatstar (ebar = 0)";
  } else {
    bounds::Objective f;
    f.enclose = [&p](const bounds::IVec& b) { return p.EncloseL(b); };
    bounds::BnbOptions bo;
    bo.rel_tol = qo.tol;
    bo.max_seconds = std::max(0.05, budget_seconds);
    const double R = (bounds::Interval(c.Sstar) + bounds::Interval(ebar)).upper();
    const bounds::BnbResult r = bounds::Maximize(f, bounds::Region::Ball(p.n(), R), bo);
    if (r.finite()) c.Lhatstar_e = r.enclosure.upper(), lhatstar_e_note = "Lhatstar_e by branch and bound";
  }
  c.certified = true;
  c.source = "bounds::ComputeQuantities on the main job's balls (certified enclosures, rigorous sides; " +
             lhatstar_e_note + ")";
  return c;
}

}  // namespace fbv::verify
