#pragma once
/// @file
/// The seed's case-study numbers, transcribed from its LaTeX source (the paper,
/// DOI 10.1109/LCSYS.2025.3546990; tables "tab:computation-times",
/// "tab:result-example-delta2" (delta = 0.5) and "tab:result-example-delta3" (delta = 0.25)).

#include <optional>

#include "verify/controllers.h"

namespace fbv::verify {

/// Mean (M) and standard deviation (D) of one cell of the seed's Tables 3 and 4.
struct PaperMD {
  double M = 0.0;
  double D = 0.0;
};

/// The seed's (M, D) for method, delta in {0.5, 0.25}, ebar and qbar in {0, 0.01, 0.1, 1};
/// nullopt for other values.
std::optional<PaperMD> PaperTableValue(Method method, double delta, double ebar, double qbar);

/// The seed's Table 2: compute time per initial value [s] (DiA 83.1 / 95.7, OBC 28.4 / 39.9,
/// InfC 80.8 / 105.1 for delta = 0.5 / 0.25); nullopt for other delta.
std::optional<double> PaperSecondsPerRun(Method method, double delta);

}  // namespace fbv::verify
