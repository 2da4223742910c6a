#pragma once
/// @file
/// A small SVG plotting module for the reports: line plots with axes and ticks, shaded bands,
/// scatter points, horizontal/vertical reference lines, shaded x-ranges, linear or base-10 log
/// axes, and a legend. Output is a standalone <svg> element (inline in HTML, or a .svg file),
/// deterministic for a given spec: no timestamps, no random ids, fixed number formatting.
///
/// Data handling: points with a non-finite coordinate, or a non-positive one on a log axis, are
/// not drawn (a line is broken there); band ends below a log axis' range are clamped to the
/// bottom of the plot. A plot without drawable data shows its axes and the text "no data".

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fbv::reports {

/// One axis of a plot.
struct PlotAxis {
  std::string label;           ///< axis title (plain text; escaped on output)
  bool log = false;            ///< base-10 logarithmic scale
  std::optional<double> min;   ///< fixed lower end; default: from the data
  std::optional<double> max;   ///< fixed upper end; default: from the data
};

/// What a series draws.
enum class SeriesKind {
  kLine,     ///< polyline through (x[i], y[i])
  kScatter,  ///< a marker at each (x[i], y[i])
  kBand,     ///< filled area between y[i] (lower) and y_upper[i]
};

/// Marker shape of a scatter series.
enum class Marker { kCircle, kCross };

/// One data series.
struct PlotSeries {
  SeriesKind kind = SeriesKind::kLine;
  std::string label;              ///< legend entry; empty: not in the legend
  std::vector<double> x;
  std::vector<double> y;          ///< kBand: the lower edge
  std::vector<double> y_upper;    ///< kBand only: the upper edge
  std::string color;              ///< CSS colour; empty: the next palette colour
  bool dashed = false;            ///< kLine only
  double stroke_width = 1.5;      ///< kLine only
  Marker marker = Marker::kCircle;///< kScatter only
  double marker_radius = 2.5;     ///< kScatter only [px]
  double opacity = 1.0;           ///< kScatter markers and kLine; kBand uses 0.2 * opacity
};

/// A reference line across the whole plot, e.g. the certified w̄ or the radius s*/2.
struct PlotRule {
  bool vertical = false;  ///< false: y = value; true: x = value
  double value = 0.0;
  std::string label;      ///< listed in the legend
  std::string color = "#444444";
  bool dashed = true;
};

/// A shaded range of x (e.g. the annulus s*/2 ≤ |x| ≤ R_c).
struct PlotSpan {
  double from = 0.0;
  double to = 0.0;
  std::string label;
  std::string color = "#cfe3f7";
};

/// Everything a plot shows.
struct PlotSpec {
  std::string id;      ///< id attribute of the <svg> (unique within a document; used for the clip path)
  std::string title;   ///< drawn above the plot and as the <title> of the svg
  PlotAxis x;
  PlotAxis y;
  std::vector<PlotSpan> spans;
  std::vector<PlotSeries> series;
  std::vector<PlotRule> rules;
  int width = 640;     ///< [px]
  int height = 360;    ///< [px], without the legend rows
};

/// The <svg> element of the plot.
std::string RenderSvgPlot(const PlotSpec& spec);

/// About `target` "nice" tick values (1, 2 or 5 times a power of ten) covering [lo, hi].
/// @pre lo < hi, both finite.
std::vector<double> LinearTicks(double lo, double hi, int target = 6);

/// Tick values of a log axis on [lo, hi] (0 < lo < hi): the powers of ten inside, thinned to at
/// most about 8; when fewer than two decades are inside, also 2 and 5 times them.
std::vector<double> LogTicks(double lo, double hi);

/// Tick label: "%g" with up to 6 significant digits ("0.001", "1e-06", "2.5").
std::string FormatTick(double value);

/// A pixel coordinate with two decimals ("12.5", "-3"); never "-0".
std::string SvgNumber(double value);

/// The default colour palette (10 distinguishable colours).
const std::vector<std::string>& PlotPalette();

}  // namespace fbv::reports
