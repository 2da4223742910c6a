#pragma once
/// @file
/// The constants of the paper's construction that the lemma checks use (docs/theory.md 2.2), as plain
/// doubles with their provenance. The checks use them as given: a check is only as good as its
/// constants, so every result names the source:
///  - "docs/theory.md section 8": the exact values of the worked examples E1-E5, with LipL, Lipf and
///    Mtilde taken in closed form on the enlarged ball B_{R_c} (docs/theory.md 2.4 item 1);
///  - "sampled estimate (not certified)": maxima / minima over sampled states (EstimateConstants);
///    a sampled supremum is a lower estimate of the true one, so a violation found with these
///    constants can also mean the estimate was too small.

#include <cstdint>
#include <optional>
#include <string>

#include "bounds/problem.h"

namespace fbv::verify {

/// The constants of docs/theory.md 2.2 (units as there).
struct LemmaConstants {
  double S = 0, s = 0, ehat = 0, qhat = 0;  ///< inputs: radii and a-priori bounds
  double Lhat = 0;       ///< sup over B_S of L
  double Sstar = 0;      ///< sup{|x| : L(x) <= Lhat}
  double Lhatstar = 0;   ///< sup over B_{Sstar} of L
  double Lhatstar_e = 0; ///< sup over B_{Sstar + ebar} of L (InfC's Z and D)
  double LipL = 0;       ///< Lipschitz constant of L on B_{R_c}
  double Lipf = 0;       ///< sup over u of the Lipschitz constant of f(., u) on B_{R_c}
  double Mtilde = 0;     ///< sup of |f| over B_{R_c} x U
  double shat = 0;       ///< s - ehat - qhat
  double lhat = 0;       ///< alpha1(shat) = inf over |x| >= shat of L
  double sstar = 0;      ///< largest radius with sup over B_{sstar} of L <= lhat / 4
  double wbar = 0;       ///< inf of w over sstar/2 <= |x| <= R_c
  double Rc = 0;         ///< the enlarged constant ball radius
  bool certified = false;
  std::string source;
};

/// Exact constants of the worked examples (docs/theory.md 8: S = 1, s = 0.4, ehat = qhat = 0.05),
/// with LipL, Lipf, Mtilde in closed form on B_{Rc}; nullopt for other problem names.
std::optional<LemmaConstants> TheoryExampleConstants(const std::string& problem_name, double Rc);

/// Sampled estimates of every constant (deterministic for a seed; flagged not certified).
/// rho_m is the margin of the enlarged ball R_c = Sstar + rho_m (docs/theory.md 2.4 item 1).
LemmaConstants EstimateConstants(const bounds::Problem& problem, double S, double s, double ehat,
                                 double qhat, double rho_m, double ebar, int samples,
                                 std::uint64_t seed);

/// The margin rho_m of docs/theory.md 2.4 item 1 for the given parameters and constants.
double EnlargementMargin(double delta, double Mtilde, double ebar, double qbar, double r,
                         double alpha, double LipL);

}  // namespace fbv::verify
