#pragma once
/// @file
/// Problem files (YAML): a system, its input box and a CLF given as expressions (issue 6).

#include <memory>
#include <string>

#include "bounds/problem.h"

namespace fbv::clf {

/// Loads and compiles the problem file at `path`. Throws bounds::InputError naming file, line and
/// column for every defect (syntax, unknown names, dimensions, non-box input set, empty lambda
/// range, non-finite literals, a CLF that is not positive definite).
std::unique_ptr<bounds::Problem> LoadProblemFile(const std::string& path);

}  // namespace fbv::clf
