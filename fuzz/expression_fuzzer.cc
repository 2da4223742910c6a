/// libFuzzer harness for the expression parser and compiler (issue 6); see fuzz/README.md.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz/fuzz_one.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fbv::fuzz::FuzzOneExpression(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
