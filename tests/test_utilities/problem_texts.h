#pragma once
/// @file
/// Problem-file texts shared by the tests, and a checked text edit for deriving variants of them.

#include <gtest/gtest.h>

#include <string>

namespace fbv::test {

/// The pendulum x1' = x2, x2' = -a sin x1 + u with the quadratic CLF x1^2 + x1 x2 + x2^2, as
/// problem-file text.
inline const char* const kPendulum = R"(name: pendulum
state: [x1, x2]
input: [u]
input_box: [[-1, 1]]
parameters: {a: 0.5}
dynamics:
  - x2
  - -a*sin(x1) + u
clf:
  expression: x1^2 + x1*x2 + x2^2
defaults: {S: 1.0, s: 0.4, delta: 0.1}
)";

/// Replaces the first occurrence of `from` in `text` (which must occur: a test failure otherwise).
inline std::string Edit(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

}  // namespace fbv::test
