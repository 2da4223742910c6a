#include "verify/constants.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>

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

double SampledSup(const bounds::Problem& problem, std::mt19937_64& rng, double R, int samples) {
  double sup = problem.L(Vec::Zero(problem.n()));
  for (int i = 0; i < samples; ++i) {
    // Half on the sphere (where a radially growing L peaks), half inside.
    const Vec x = (i % 2 == 0) ? Vec(R * RandomUnit(rng, problem.n()))
                               : RandomInAnnulus(rng, problem.n(), 0.0, R);
    sup = std::max(sup, problem.L(x));
  }
  return sup;
}

}  // namespace

double EnlargementMargin(double delta, double Mtilde, double ebar, double qbar, double r,
                         double alpha, double LipL) {
  return std::max({delta * (Mtilde + qbar), ebar, r, ebar + alpha * alpha * LipL});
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
    for (const Vec& g : problem.EvalL(x).active_gradients) c.LipL = std::max(c.LipL, g.norm());
    const Vec u = RandomInput(problem, rng, i % 2 == 0);
    c.Mtilde = std::max(c.Mtilde, problem.F(x, u).norm());
    if (i % 8 == 0) {
      bounds::IVec xi(n), ui(u.size());
      for (int j = 0; j < n; ++j) xi[j] = bounds::Interval(x[j]);
      for (int j = 0; j < u.size(); ++j) ui[j] = bounds::Interval(u[j]);
      const bounds::IMat J = problem.JacobianFx(xi, ui);
      bounds::Mat Jd(J.rows(), J.cols());
      for (int a = 0; a < J.rows(); ++a)
        for (int b = 0; b < J.cols(); ++b) Jd(a, b) = bounds::Mid(J(a, b));
      c.Lipf = std::max(c.Lipf, Eigen::JacobiSVD<bounds::Mat>(Jd).singularValues()[0]);
    }
  }
  c.shat = s - ehat - qhat;
  // lhat = inf over |x| >= shat of L: multi-start descent on the sphere |x| = shat, plus samples
  // of the annulus out to Sstar.
  double lhat_value = 0;
  DiniAimPoint(problem, Vec::Zero(n), c.shat, SolverPath::kStructured, 24, Vec(), &lhat_value);
  c.lhat = lhat_value;
  for (int i = 0; i < samples / 4; ++i)
    c.lhat = std::min(c.lhat, problem.L(RandomInAnnulus(rng, n, c.shat, c.Sstar)));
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
    c.wbar = std::min(c.wbar, PointwiseDecay(problem, x, nullptr));
  }
  return c;
}

}  // namespace fbv::verify
