#pragma once
/// @file
/// The registered constructions, in the order they run and are reported: the paper's first (the
/// reference row), then the sharper ones. Adding a construction: a folder under
/// bounds/constructions/ and one line in registry.cc.

#include <string_view>
#include <vector>

#include "bounds/constructions/construction.h"

namespace fbv::bounds {

/// Every registered construction (static lifetime).
const std::vector<const Construction*>& Constructions();
/// The construction with this id, or nullptr.
const Construction* FindConstruction(std::string_view id);

/// The verdict of --construction best over the results of every construction: CERTIFIED by the
/// certified result with the largest certified delta (lower end; ties: registry order); else
/// REFUTED if some construction refuted its claim (the first such); else INCONCLUSIVE (the first
/// result). Returns an index into `results`; -1 when `results` is empty.
int ChooseBest(const std::vector<ConstructionResult>& results);

}  // namespace fbv::bounds
