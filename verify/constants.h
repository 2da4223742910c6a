#pragma once
/// @file
/// The constants of the paper's construction that the lemma checks use (docs/theory.md 2.2), as plain
/// doubles with their provenance. The checks use them as given: a check is only as good as its
/// constants, so every result names the source:
///  - "docs/theory.md section 8": the exact values of the worked examples E1-E5, with LipL, Lipf and
///    Mtilde taken in closed form on the enlarged ball B_{R_c} (docs/theory.md 2.4 item 1);
///  - "sampled estimate (not certified)": maxima / minima over sampled states (EstimateConstants);
///    a sampled supremum is a lower estimate of the true one, so a violation found with these
///    constants can also mean the estimate was too small. A NaN at any sampled state makes the
///    estimate NaN (it is never dropped by a comparison);
///  - the main job's certified quantities (CertifiedLemmaConstants), on the main job's balls.
///
/// Balls: certified and sampled constants live on the main job's constants ball
/// R_c = Sstar + margin (margin default ehat + qhat, bounds/quantities.h); whether that ball is
/// large enough for the method (the fixed point of docs/theory.md 2.4 item 1) is a hypothesis of
/// the lemma checks. The closed forms of docs/theory.md 8 hold on any ball, so they are taken on
/// the smallest ball that satisfies the fixed point (TheoryExampleConstantsAtFixedPoint).

#include <cstdint>
#include <optional>
#include <string>

#include "bounds/problem.h"
#include "bounds/quantities.h"
#include "verify/controllers.h"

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
  /// Why certified constants were asked for but not used: which quantity failed and why (empty
  /// when they were used or not asked for).
  std::string certified_unavailable;
};

/// Exact constants of the worked examples (docs/theory.md 8: S = 1, s = 0.4, ehat = qhat = 0.05),
/// with LipL, Lipf, Mtilde in closed form on B_{Rc}; nullopt for other problem names.
std::optional<LemmaConstants> TheoryExampleConstants(const std::string& problem_name, double Rc);

/// The margin rho_m >= max{delta (Mtilde + qbar), ebar, method term} that the constants ball
/// R_c = Sstar + rho_m needs (docs/theory.md 2.4 item 1; the main job's "Rc fixed point"). The method
/// term is r for DiA (aiming points), ebar + alpha^2 LipL for InfC (the minimiser y, section 7),
/// none for OBC. NaN when an input is NaN.
double EnlargementMargin(Method method, double delta, double Mtilde, double ebar, double qbar,
                         double r, double alpha, double LipL);

/// TheoryExampleConstants on the smallest ball found (to 0.1 %) with
/// Rc - Sstar >= EnlargementMargin(method, ...) evaluated with the constants on that ball. When no
/// such ball is found (the margin grows with Rc faster than Rc), the last ball tried: the lemma
/// checks then report the fixed point as an unmet hypothesis. nullopt for other problem names.
std::optional<LemmaConstants> TheoryExampleConstantsAtFixedPoint(const std::string& problem_name,
                                                                 Method method, double delta,
                                                                 double ebar, double qbar, double r,
                                                                 double alpha);

/// Sampled estimates of every constant (deterministic for a seed; flagged not certified), on the
/// ball R_c = Sstar + rho_m. Throws std::invalid_argument when samples < 1.
LemmaConstants EstimateConstants(const bounds::Problem& problem, double S, double s, double ehat,
                                 double qhat, double rho_m, double ebar, int samples,
                                 std::uint64_t seed);

/// Why the quantities cannot serve as constants, naming each quantity that is not finite with
/// its stop reason and the reasons ComputeQuantities gave, and a counterexample to the decay if
/// one was found; empty when every quantity is finite.
std::string QuantityFailures(const bounds::Quantities& quantities);

/// The constants of the main job's certified quantities (rigorous sides), on its balls, or
/// nullopt with `failure` set (QuantityFailures). Lhatstar_e = sup over B_{Sstar + ebar} of L is
/// not among the main job's quantities: it is enclosed here by branch and bound within
/// budget_seconds (upper end), +inf when that fails (InfC's Z and D then take their LipL forms).
std::optional<LemmaConstants> CertifiedLemmaConstants(const bounds::Problem& problem,
                                                      const bounds::Quantities& quantities,
                                                      const bounds::QuantityOptions& options,
                                                      double ebar, double budget_seconds,
                                                      std::string* failure);

}  // namespace fbv::verify
