/// libFuzzer harness for the expression parser and compiler (issue 6); see fuzz/README.md.
/// Accepted inputs also feed the batched native-vs-interpreter differential check
/// (fbv::fuzz::NativeDifferential), limited to about a quarter of the run time; with
/// FBV_FUZZ_NATIVE_EACH=1 every accepted input is checked on its own, at once (to replay one).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "fuzz/fuzz_one.h"

namespace {

bool CheckEachInput() {
  static const bool each = fbv::clf::NativeDisabledByEnvironment(std::getenv("FBV_FUZZ_NATIVE_EACH"));
  return each;
}

fbv::fuzz::NativeDifferential& Differential() {
  static fbv::fuzz::NativeDifferential* d = [] {
    auto* n = new fbv::fuzz::NativeDifferential(CheckEachInput() ? 1.0 : 0.25);
    std::atexit([] {
      Differential().Flush();
      std::fprintf(stderr, "native differential: %zu accepted inputs checked in %d native programs\n",
                   Differential().checked(), Differential().batches());
    });
    return n;
  }();
  return *d;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (fbv::fuzz::FuzzOneExpression(text)) {
    Differential().Add(text);
    if (CheckEachInput()) Differential().Flush();
  }
  return 0;
}
