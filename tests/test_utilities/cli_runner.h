// Running the built bounds-check binary from a test: one helper for the CLI tests.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace fbv::test {

/// The executable under test (FBV_BINARY_DIR comes from tests/CMakeLists.txt).
inline const std::string kBoundsCheck = std::string(FBV_BINARY_DIR) + "/bin/bounds-check";

/// Runs `bounds-check ARGS` through the shell; stdout and stderr together in *out (when given).
/// Returns the exit status.
inline int RunCli(const std::string& args, std::string* out = nullptr) {
  const std::string log = ::testing::TempDir() + "/fbv_cli_" + std::to_string(::getpid()) + ".txt";
  const int status = std::system((kBoundsCheck + " " + args + " > " + log + " 2>&1").c_str());
  if (out) {
    std::ifstream f(log);
    out->assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  return WEXITSTATUS(status);
}

/// One run of a command: its exit status and what it wrote to stdout and stderr.
struct CommandRun {
  int exit_code = -1;
  std::string out, err;
};

/// The whole content of a file (empty when it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The JSON document in `path`.
inline nlohmann::json ReadJson(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

}  // namespace fbv::test
