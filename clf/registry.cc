#include "clf/registry.h"

#include "bounds/errors.h"
#include "clf/endi_problem.h"
#include "clf/examples.h"
#include "clf/ni_problem.h"
#include "clf/problem_file.h"

namespace fbv::clf {

std::vector<std::string> BuiltinProblemNames() { return {"endi", "ni", "e1", "e2", "e3", "e4", "e5"}; }

std::unique_ptr<bounds::Problem> MakeProblem(const std::string& name_or_path, const LoadLimits& limits) {
  const auto ends_with = [&](const std::string& suf) {
    return name_or_path.size() >= suf.size() &&
           name_or_path.compare(name_or_path.size() - suf.size(), suf.size(), suf) == 0;
  };
  if (ends_with(".yaml") || ends_with(".yml") || name_or_path.find('/') != std::string::npos)
    return LoadProblemFile(name_or_path, limits);
  if (name_or_path == "endi") return std::make_unique<EndiProblem>();
  if (name_or_path == "ni") return MakeNiProblem();
  if (name_or_path == "e1") return MakeE1Problem();
  if (name_or_path == "e2") return MakeE2Problem();
  if (name_or_path == "e3") return MakeE3Problem();
  if (name_or_path == "e4") return MakeE4Problem();
  if (name_or_path == "e5") return MakeE5Problem();
  std::string known;
  for (const std::string& n : BuiltinProblemNames()) known += (known.empty() ? "" : ", ") + n;
  throw bounds::UsageError("unknown problem '" + name_or_path + "' (built-in problems: " + known +
                           "; or a problem file *.yaml)");
}

}  // namespace fbv::clf
