#pragma once
/// @file
/// The picture of the radii of a certificate (docs/theory.md section 2.2): concentric circles for
/// S, S*, s, ŝ, s* (and R_c when present), with the decay annulus s*/2 ≤ ‖x‖ ≤ R_c shaded.
///
/// The radii of a real problem span several decades (ENDI: s* ≈ 1e-3, S* ≈ 3), so circles are
/// drawn with radius proportional to log10(r) when max/min > 20, else proportional to r; the
/// caption says which. The value printed beside each name comes from the caller (already rounded
/// in the right direction); the picture itself is an illustration, not a certificate.

#include <optional>
#include <string>
#include <vector>

namespace fbv::reports {

/// One radius to draw.
struct RadiusMark {
  std::string name;        ///< e.g. "S*" (plain text; escaped on output)
  double value = 0.0;      ///< used for the geometry [x]; must be finite and > 0 to be drawn
  std::string value_text;  ///< the number printed in the legend, e.g. "≤ 2.28825"
  std::string color = "#333333";
  bool dashed = false;
};

/// What the radii picture shows.
struct RadiiSpec {
  std::string id;                 ///< id attribute of the <svg>
  std::string title = "Radii";
  std::vector<RadiusMark> radii;
  /// The shaded annulus [inner, outer] (both > 0), e.g. [s*/2, R_c]; nullopt: none.
  std::optional<std::pair<double, double>> annulus;
  std::string annulus_label = "annulus";
  int width = 640;                ///< [px]
  int height = 340;               ///< [px]
};

/// The <svg> element; radii that are not finite and positive are listed as "not drawn".
std::string RenderSvgRadii(const RadiiSpec& spec);

/// The radii as what they are: 1-D markers on one radius axis |x| (log10 when max/min > 20, else
/// linear, from 0), the annulus as a shaded segment, labels staggered in rows so that close radii
/// do not hide each other. Same spec, "not drawn" rule and class="radius" per drawn radius as
/// RenderSvgRadii, so either can draw the report's radii section.
std::string RenderSvgRadiusAxis(const RadiiSpec& spec);

}  // namespace fbv::reports
