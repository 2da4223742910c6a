#pragma once
/// @file
/// Looks a problem up by name: a built-in (endi, ni, e1 ... e5) or the path of a problem file
/// (anything ending in .yaml / .yml or containing a '/'; see clf/problem_file.h).

#include <memory>
#include <string>
#include <vector>

#include "bounds/problem.h"
#include "clf/problem_file.h"

namespace fbv::clf {

/// The built-in problem names.
std::vector<std::string> BuiltinProblemNames();

/// The problem called `name_or_path`. Throws bounds::UsageError for an unknown name and
/// bounds::InputError (file:line:col) for a bad problem file; `limits` apply to problem files
/// (LoadBudgetExhausted when loading passes the deadline).
std::unique_ptr<bounds::Problem> MakeProblem(const std::string& name_or_path, const LoadLimits& limits = {});

}  // namespace fbv::clf
