// In-process fuzz smoke test (CI): replays the libFuzzer corpus of fuzz/corpus through the same
// body as the fuzzer (fuzz/fuzz_one.h), then a few thousand deterministic mutations of it, and
// mutations of the example problem files through the YAML loader, and replays fuzz/corpus_problem
// through the problem-file fuzzer's body. Every input must either be
// accepted or rejected with bounds::InputError; anything else (another exception, a crash, a
// failed soundness check inside FuzzOneExpression) fails the test.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "bounds/errors.h"
#include "clf/problem_file.h"
#include "fuzz/fuzz_one.h"

namespace fbv::fuzz {
namespace {

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<std::string> Corpus(const char* dir = "/fuzz/corpus") {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(std::string(FBV_SOURCE_DIR) + dir))
    if (e.is_regular_file()) out.push_back(ReadFile(e.path()));
  return out;
}

/// One random edit: flip, insert a token, delete a range, or splice in part of another input.
std::string Mutate(std::string s, const std::vector<std::string>& pool, std::mt19937_64& rng) {
  static const char* tokens[] = {"(", ")", "^", "^-", "*", "/", "+", "-", ",", "x1", "lam", "sin(", "min(",
                                 "1e308", "0.1", "e-", ".", "pi", "abs(", "\n", "\"", ":", "- ", "[", "]"};
  std::uniform_int_distribution<int> kind(0, 3);
  const auto pos = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n)(rng); };
  switch (kind(rng)) {
    case 0:
      if (!s.empty()) s[pos(s.size() - 1)] ^= static_cast<char>(1 << pos(7));
      break;
    case 1:
      s.insert(pos(s.size()), tokens[pos(std::size(tokens) - 1)]);
      break;
    case 2:
      if (!s.empty()) {
        const std::size_t a = pos(s.size() - 1);
        s.erase(a, pos(std::min<std::size_t>(8, s.size() - a)));
      }
      break;
    default: {
      const std::string& o = pool[pos(pool.size() - 1)];
      if (!o.empty()) {
        const std::size_t a = pos(o.size() - 1);
        s.insert(pos(s.size()), o.substr(a, pos(std::min<std::size_t>(16, o.size() - a))));
      }
    }
  }
  return s;
}

TEST(ExpressionFuzzSmokeTest, CorpusReplaysCleanly) {
  const std::vector<std::string> corpus = Corpus();
  ASSERT_GE(corpus.size(), 8u);
  int accepted = 0;
  for (const std::string& input : corpus) accepted += FuzzOneExpression(input) ? 1 : 0;
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, static_cast<int>(corpus.size()));
}

TEST(ExpressionFuzzSmokeTest, MutatedInputsAreAcceptedOrRejectedCleanly) {
  const std::vector<std::string> corpus = Corpus();
  std::mt19937_64 rng(6);
  int accepted = 0, total = 0;
  for (int k = 0; k < 5000; ++k) {
    std::string s = corpus[k % corpus.size()];
    for (int m = 0; m < 1 + k % 4; ++m) s = Mutate(s, corpus, rng);
    accepted += FuzzOneExpression(s) ? 1 : 0;
    ++total;
  }
  EXPECT_GT(accepted, total / 50);
  EXPECT_LT(accepted, total);
}

TEST(ExpressionFuzzSmokeTest, MutatedProblemFilesFailWithInputErrors) {
  std::vector<std::string> files;
  for (const char* name : {"pendulum.yaml", "ni.yaml", "endi.yaml"})
    files.push_back(ReadFile(std::string(FBV_SOURCE_DIR) + "/examples/" + name));
  std::mt19937_64 rng(7);
  int loaded = 0;
  for (int k = 0; k < 300; ++k) {
    std::string s = files[k % files.size()];
    s = Mutate(s, files, rng);
    try {
      clf::LoadProblemText(s, std::string(FBV_SOURCE_DIR) + "/examples/mutated.yaml");
      ++loaded;
    } catch (const bounds::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("mutated.yaml"), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(loaded, 0);
  EXPECT_LT(loaded, 300);
}

TEST(ProblemFileFuzzSmokeTest, CorpusReplaysCleanly) {
  // The body of fuzz/problem_file_fuzzer.cc: every file is rejected with InputError or accepted
  // with its double values inside its enclosures (FuzzOneProblemFile aborts otherwise).
  const std::vector<std::string> corpus = Corpus("/fuzz/corpus_problem");
  ASSERT_GE(corpus.size(), 8u);
  int accepted = 0;
  for (const std::string& input : corpus) accepted += FuzzOneProblemFile(input) ? 1 : 0;
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, static_cast<int>(corpus.size()));
}

}  // namespace
}  // namespace fbv::fuzz
