#include "clf/problem_file.h"

#include "bounds/errors.h"

namespace fbv::clf {

// Stub until the problem-file loader lands (issue 6).
std::unique_ptr<bounds::Problem> LoadProblemFile(const std::string& path) {
  throw bounds::InputError(path, 0, 0, "problem files are not supported by this build yet");
}

}  // namespace fbv::clf
