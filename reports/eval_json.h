#pragma once
/// @file
/// `bounds-check eval` as library functions: L, its lambda minimisers, the decay rate w and a
/// minimising u at a point, and the rigorous enclosure of L over a box, with their JSON documents
/// (the CLI's `--json` output; the Python module's `eval`). Non-finite numbers are written as null.
///   point: {problem, x, L, lambda_minimizers, lambda_degenerate, w, u, u_minimization
///           ("exact" | "candidate"), active_gradients}
///   box:   {problem, box: [[lo, hi], ...], L: {lo, hi}, rigorous}

#include <nlohmann/json.hpp>

#include "bounds/decay.h"
#include "bounds/problem.h"

namespace fbv::reports {

/// What `eval --x` computes at one state (double arithmetic: a candidate, not a certificate).
struct PointEvaluation {
  bounds::Vec x;
  bounds::DecayPoint decay;        ///< L, lambda minimisers, active gradients, w, u
  bool lambda_degenerate = false;  ///< ENDI: G is constant in lambda at x (representatives shown)
};

/// Evaluates L, w and a minimising u at `x` (dimension p.n(); the caller checks it).
PointEvaluation EvaluatePoint(const bounds::Problem& p, const bounds::Vec& x);

/// The JSON document of a point evaluation.
nlohmann::json PointEvaluationJson(const bounds::Problem& p, const PointEvaluation& e);

/// The JSON document of the enclosure `L` of L over `box` (rigorous: L finite).
nlohmann::json BoxEvaluationJson(const bounds::Problem& p, const bounds::IVec& box,
                                 const bounds::Interval& L);

}  // namespace fbv::reports
