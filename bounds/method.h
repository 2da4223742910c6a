#pragma once
/// @file
/// The three controllers of the paper (docs/theory.md section 3): Dini aiming, optimization-based
/// control and inf-convolution control. Everything that depends on the method switches on this
/// enum; the strings "dia", "obc", "infc" exist only at the edges (command line, JSON, reports).

#include <optional>
#include <string>
#include <string_view>

namespace fbv::bounds {

enum class Method { kDia, kObc, kInfc };

/// "dia", "obc" or "infc".
std::string ToString(Method m);
/// The method named by "dia", "obc" or "infc"; nullopt for anything else.
std::optional<Method> ParseMethod(std::string_view name);
/// All methods in the order of the paper's Table 1 columns used by the reports: obc, dia, infc.
inline constexpr Method kAllMethods[] = {Method::kObc, Method::kDia, Method::kInfc};

}  // namespace fbv::bounds
