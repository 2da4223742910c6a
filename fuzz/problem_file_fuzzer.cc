/// libFuzzer harness for the problem-file loader (issue 6): every input is a YAML problem file
/// given to clf::LoadProblemText; see FuzzOneProblemFile in fuzz/fuzz_one.h and fuzz/README.md.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz/fuzz_one.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fbv::fuzz::FuzzOneProblemFile(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
