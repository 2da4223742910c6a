#include "clf/registry.h"

#include "bounds/errors.h"
#include "clf/endi_problem.h"
#include "clf/problem_file.h"

namespace fbv::clf {

std::vector<std::string> BuiltinProblemNames() { return {"endi"}; }

std::unique_ptr<bounds::Problem> MakeProblem(const std::string& name_or_path) {
  const auto ends_with = [&](const std::string& suf) {
    return name_or_path.size() >= suf.size() &&
           name_or_path.compare(name_or_path.size() - suf.size(), suf.size(), suf) == 0;
  };
  if (ends_with(".yaml") || ends_with(".yml") || name_or_path.find('/') != std::string::npos)
    return LoadProblemFile(name_or_path);
  if (name_or_path == "endi") return std::make_unique<EndiProblem>();
  throw bounds::UsageError("unknown problem '" + name_or_path + "'");
}

}  // namespace fbv::clf
