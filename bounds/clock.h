#pragma once
/// @file
/// The one monotonic clock of the project (std::chrono::steady_clock), for budgets and progress.

#include <chrono>
#include <cstdint>

namespace fbv::bounds {

/// Seconds on the monotonic clock since an arbitrary fixed origin (differences are meaningful).
inline double NowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Nanoseconds on the same clock (for lock-free atomics).
inline std::int64_t NowNanoseconds() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Seconds since construction.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace fbv::bounds
