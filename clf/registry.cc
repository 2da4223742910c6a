#include "clf/registry.h"

#include "bounds/errors.h"
#include "clf/problem_file.h"

namespace fbv::clf {

// Stub until the built-in models land (issue 2).
std::vector<std::string> BuiltinProblemNames() { return {}; }

std::unique_ptr<bounds::Problem> MakeProblem(const std::string& name_or_path) {
  const auto ends_with = [&](const std::string& suf) {
    return name_or_path.size() >= suf.size() &&
           name_or_path.compare(name_or_path.size() - suf.size(), suf.size(), suf) == 0;
  };
  if (ends_with(".yaml") || ends_with(".yml") || name_or_path.find('/') != std::string::npos)
    return LoadProblemFile(name_or_path);
  throw bounds::UsageError("unknown problem '" + name_or_path + "'");
}

}  // namespace fbv::clf
