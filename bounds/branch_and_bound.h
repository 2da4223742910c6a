#pragma once
/// @file
/// Rigorous branch and bound: enclosures [lo, hi] of sup f and inf f over a region of R^d (a box,
/// or a ball / annulus in the leading coordinates times a box in the others, intersected with
/// level constraints such as sublevel bands). The public entry point of the engine in
/// bounds/engine/ (region.h, objective.h, policies.h, options.h, evaluate.h, search.h).
///
/// Soundness: the region is covered by boxes; a box is dropped only when an outward-rounded test
/// shows that it misses the region, or when its upper bound is below a value attained at a point
/// certainly inside the region. A contractor (BnbOptions::contractors) may shrink a box only to a
/// sub-box whose sup over the region is not smaller (bounds/engine/policies.h). `hi` is the
/// largest upper bound of the remaining boxes, `lo` the best value attained (lower end of the
/// interval value at a point checked to lie in the region). Both are rigorous whatever the stop
/// reason; only the gap depends on the budget.
///
/// Forms (BnbOptions::form): the natural enclosure supplied by the caller, intersected with a
/// mean-value (centred) form f(c) + <g_c, x - c> + <G(X) - g_c, X - c> when a gradient enclosure G
/// is supplied (default), and with the Taylor form f(c) + g(c).(x - c) + 1/2 (x-c)^T H(X) (x-c)
/// for kSecondOrder with a Hessian enclosure. The linear part is maximised over the box *and*
/// over the ball / the half-space that contains the box's part of the annulus, so that boxes
/// crossing the boundary sphere get a second-order bound (no first-order overshoot from box
/// corners outside the ball). For Clarke-differentiable f (min-type CLFs), G must enclose the
/// Clarke gradients over the box (Lebourg's mean-value theorem).
///
/// Splitting (BnbOptions::splitter): the widest side at its midpoint (default), or smear.
///
/// Parallel: each round pops a batch of the best boxes, bisects them and evaluates the children on
/// all cores (oneTBB) when the round's measured work exceeds BnbOptions::parallel_min_round_seconds
/// (serially otherwise). The callbacks must be thread-safe (bounds::Problem is, for const calls).
///
/// Determinism: the batch size is fixed (BnbOptions::batch, not the number of threads), each child
/// is evaluated into its own slot, and the results are absorbed into the queue in the order of the
/// slots. So for callbacks that are functions of their argument, the result after a given number
/// of boxes (enclosure, witness, counts) is the same bit for bit with 1 or many threads, serial or
/// parallel rounds, and does not depend on thread scheduling. Only the wall-clock budget depends on
/// the machine: with max_seconds = infinity a search stops on its tolerance, its decision or
/// max_boxes alone, and two runs on any machine give identical results
/// (tests/bounds/branch_and_bound_test.cc, tests/bounds/engine_test.cc).
///
/// Progress: with BnbOptions::progress, each search is one phase (`progress_label`, counted in
/// boxes out of max_boxes, ETA from the box and time budgets) and each round updates the count
/// and the gap hi - lo from the round's thread (one relaxed store and one clock read per round).

#include "bounds/engine/objective.h"
#include "bounds/engine/options.h"
#include "bounds/engine/policies.h"
#include "bounds/engine/region.h"

namespace fbv::bounds {

/// Enclosure of sup_{x in region} f(x). Throws std::invalid_argument for an invalid region.
BnbResult Maximize(const Objective& f, const Region& region, const BnbOptions& options);
/// Enclosure of inf_{x in region} f(x). Throws std::invalid_argument for an invalid region.
BnbResult Minimize(const Objective& f, const Region& region, const BnbOptions& options);

}  // namespace fbv::bounds
