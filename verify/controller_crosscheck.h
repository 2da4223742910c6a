#pragma once
/// @file
/// Cross-check of the structured (fast) feedbacks against the general Ipopt path on the same
/// states (docs/reproduction.md, issue 14): both compute kappa(x) from scratch (no warm start) and
/// their inputs are compared. A disagreement is classified as
///  - a search difference: the non-convex sub-problem (DiA aiming point, InfC minimiser, OBC
///    objective) ended in different local minima, or
///  - a tie: the sub-problem values agree and both inputs minimise the (linear) input problem to
///    the tolerance, i.e. its argmin is not unique (a switching function within tolerance of 0).
/// Floating-point searches on both sides: the result is evidence, never a certificate.

#include <vector>

#include "verify/controllers.h"
#include "verify/simulate.h"

namespace fbv::verify {

/// Tolerances of the cross-check.
struct CrossCheckTolerances {
  /// Inputs agree when ||u_structured - u_ipopt||_inf <= input. Ipopt (tol 1e-9) stops its
  /// interior-point iterate inside the box, about 1e-8 from the bang-bang vertex.
  double input = 1e-6;
  /// Sub-problem values (V_r, L_alpha, OBC's L(x + delta f)) agree within value * (1 + |v|).
  double value = 1e-7;
};

/// The outcome on a list of states.
struct CrossCheckResult {
  int states = 0;
  int inputs_agree = 0;         ///< ||du||_inf <= tolerance
  int ties = 0;                 ///< inputs differ, both are minimisers (same sub-problem value)
  int search_differences = 0;   ///< inputs differ, the sub-problem values differ
  int ipopt_better = 0;         ///< search differences where Ipopt's sub-problem value is lower
  double max_input_difference_agreeing = 0;  ///< over the agreeing states
  std::vector<int> disagreeing;              ///< indices of the states that are not "agree"
};

/// Compares MakeController(.., kStructured) with MakeController(.., kGeneral) at every state.
CrossCheckResult CrossCheckControllers(const bounds::Problem& problem, Method method,
                                       const ControllerParams& params,
                                       const std::vector<Vec>& states,
                                       const CrossCheckTolerances& tol = {});

/// The measured states x(k delta) + e_k that the controllers saw along every run of `result`
/// (same seed and noise as the simulation `options` that produced it).
std::vector<Vec> MeasuredStates(const SimulationOptions& options, const SimulationResult& result);

}  // namespace fbv::verify
