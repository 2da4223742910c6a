#pragma once
/// @file
/// The branch-and-bound loop of the engine, separate from its policies (bounds/engine/policies.h).
///
/// Each round pops a fixed batch (BnbOptions::batch) of the boxes with the largest upper bounds,
/// bisects each on the coordinate its splitter chose, evaluates the children (EvaluateBox:
/// contract, bound, sample) into one slot each, on several threads when the round's measured
/// work pays for it, and absorbs the slots in order. The queue is touched only by the calling
/// thread between rounds; the workers share nothing but read-only inputs and their own slots, so
/// the hot path takes no lock at all. A concurrent queue popped by the workers would let thread
/// timing decide which boxes are bisected, and so the enclosure after a given number of boxes:
/// the fixed batch is what keeps results bit-identical with 1 or many threads.

#include "bounds/engine/options.h"

namespace fbv::bounds::engine {

/// Enclosure of sup f over the region (the body of bounds::Maximize).
BnbResult SearchSup(const Objective& f, const Region& region, const BnbOptions& options);

}  // namespace fbv::bounds::engine
