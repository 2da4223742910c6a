#include "reports/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "reports/html_format.h"

namespace fbv::reports {

namespace {

constexpr double kMarginLeft = 72.0;
constexpr double kMarginRight = 24.0;
constexpr double kMarginTop = 34.0;
constexpr double kMarginBottom = 48.0;
constexpr double kLegendRow = 18.0;
constexpr double kCharWidth = 6.6;  // estimate for 12 px sans-serif

/// Maps data values to pixels along one axis.
struct Scale {
  double lo = 0.0, hi = 1.0;  // data range (log10 of it when log)
  double p0 = 0.0, p1 = 1.0;  // pixel range
  bool log = false;

  bool Drawable(double v) const { return std::isfinite(v) && (!log || v > 0.0); }
  double Map(double v) const {
    const double t = log ? std::log10(v) : v;
    return p0 + (t - lo) / (hi - lo) * (p1 - p0);
  }
  /// Like Map, but values below the range (or non-positive on a log axis) go to p0.
  double MapClamped(double v) const {
    if (log && !(v > 0.0)) return p0;
    const double t = log ? std::log10(v) : v;
    return p0 + (std::clamp(t, lo, hi) - lo) / (hi - lo) * (p1 - p0);
  }
};

/// Data range of one axis from every drawable value; nullopt when there is none.
std::optional<std::pair<double, double>> DataRange(const std::vector<double>& values, bool log) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (double v : values) {
    if (!std::isfinite(v) || (log && !(v > 0.0))) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo <= hi)) return std::nullopt;
  return std::make_pair(lo, hi);
}

/// The scale of an axis: fixed ends win; else the data range, padded (linear) or widened to
/// whole decades (log).
Scale MakeScale(const PlotAxis& axis, const std::vector<double>& values, double p0, double p1) {
  Scale s;
  s.log = axis.log;
  s.p0 = p0;
  s.p1 = p1;
  auto range = DataRange(values, axis.log);
  double lo = range ? range->first : (axis.log ? 0.1 : 0.0);
  double hi = range ? range->second : (axis.log ? 10.0 : 1.0);
  if (axis.min && s.Drawable(*axis.min)) lo = *axis.min;
  if (axis.max && s.Drawable(*axis.max)) hi = *axis.max;
  if (axis.log) {
    lo = std::log10(lo);
    hi = std::log10(hi);
    if (!axis.min) lo = std::floor(lo + 1e-9);
    if (!axis.max) hi = std::ceil(hi - 1e-9);
    if (hi - lo < 1e-12) {
      lo -= 1.0;
      hi += 1.0;
    }
  } else {
    if (hi - lo <= 0.0) {
      const double pad = lo == 0.0 ? 1.0 : std::fabs(lo) * 0.1;
      lo -= pad;
      hi += pad;
    } else {
      const double pad = 0.04 * (hi - lo);
      if (!axis.min) lo -= pad;
      if (!axis.max) hi += pad;
    }
  }
  s.lo = lo;
  s.hi = hi;
  return s;
}

std::string Attr(std::string_view name, std::string_view value) {
  return " " + std::string(name) + "=\"" + EscapeHtml(value) + "\"";
}

std::string Text(double x, double y, std::string_view text, std::string_view anchor,
                 std::string_view extra = "") {
  return "<text x=\"" + SvgNumber(x) + "\" y=\"" + SvgNumber(y) + "\" text-anchor=\"" +
         std::string(anchor) + "\"" + std::string(extra) + ">" + EscapeHtml(text) + "</text>\n";
}

std::string Line(double x1, double y1, double x2, double y2, std::string_view style) {
  return "<line x1=\"" + SvgNumber(x1) + "\" y1=\"" + SvgNumber(y1) + "\" x2=\"" +
         SvgNumber(x2) + "\" y2=\"" + SvgNumber(y2) + "\" " + std::string(style) + "/>\n";
}

/// Polyline pieces of the drawable points (a non-drawable point breaks the line).
std::string PolylinePieces(const PlotSeries& s, const Scale& sx, const Scale& sy,
                           const std::string& style) {
  std::string out, points;
  int count = 0;
  auto flush = [&] {
    if (count >= 2) out += "<polyline fill=\"none\" points=\"" + points + "\" " + style + "/>\n";
    points.clear();
    count = 0;
  };
  const std::size_t n = std::min(s.x.size(), s.y.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!sx.Drawable(s.x[i]) || !sy.Drawable(s.y[i])) {
      flush();
      continue;
    }
    if (count > 0) points += ' ';
    points += SvgNumber(sx.Map(s.x[i])) + "," + SvgNumber(sy.Map(s.y[i]));
    ++count;
  }
  flush();
  return out;
}

std::string BandPieces(const PlotSeries& s, const Scale& sx, const Scale& sy,
                       const std::string& color, double opacity) {
  std::string out;
  std::vector<std::pair<double, double>> upper, lower;
  auto flush = [&] {
    if (upper.size() >= 2) {
      std::string points;
      for (const auto& [x, y] : upper) points += SvgNumber(x) + "," + SvgNumber(y) + " ";
      for (auto it = lower.rbegin(); it != lower.rend(); ++it) {
        points += SvgNumber(it->first) + "," + SvgNumber(it->second) + " ";
      }
      points.pop_back();
      out += "<polygon class=\"band\" points=\"" + points + "\"" + Attr("fill", color) +
             " fill-opacity=\"" + SvgNumber(0.2 * opacity) + "\" stroke=\"none\"/>\n";
    }
    upper.clear();
    lower.clear();
  };
  const std::size_t n = std::min({s.x.size(), s.y.size(), s.y_upper.size()});
  for (std::size_t i = 0; i < n; ++i) {
    const double lo = s.y[i], hi = s.y_upper[i];
    if (!sx.Drawable(s.x[i]) || !std::isfinite(lo) || !sy.Drawable(hi)) {
      flush();
      continue;
    }
    const double px = sx.Map(s.x[i]);
    upper.emplace_back(px, sy.MapClamped(hi));
    lower.emplace_back(px, sy.MapClamped(lo));
  }
  flush();
  return out;
}

std::string DrawMarker(Marker marker, double x, double y, double r, const std::string& color,
                   double opacity) {
  const std::string op = opacity < 1.0 ? " opacity=\"" + SvgNumber(opacity) + "\"" : "";
  if (marker == Marker::kCross) {
    const std::string style = "stroke=\"" + EscapeHtml(color) + "\" stroke-width=\"2\"" + op;
    return Line(x - r, y - r, x + r, y + r, style) + Line(x - r, y + r, x + r, y - r, style);
  }
  return "<circle cx=\"" + SvgNumber(x) + "\" cy=\"" + SvgNumber(y) + "\" r=\"" + SvgNumber(r) +
         "\"" + Attr("fill", color) + op + "/>\n";
}

}  // namespace

const std::vector<std::string>& PlotPalette() {
  static const std::vector<std::string> palette = {
      "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
      "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return palette;
}

std::string SvgNumber(double value) {
  if (!std::isfinite(value)) return "0";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.2f", value);
  std::string s = buffer;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string FormatTick(double value) {
  if (std::fabs(value) < 1e-300) return "0";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

std::vector<double> LinearTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / std::max(target, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first; k * step <= hi + 1e-9 * step; k += 1.0) {
    const double t = k * step;
    ticks.push_back(std::fabs(t) < 1e-12 * step ? 0.0 : t);
    if (ticks.size() > 50) break;
  }
  return ticks;
}

std::vector<double> LogTicks(double lo, double hi) {
  std::vector<double> ticks;
  if (!(lo > 0.0) || !(lo < hi) || !std::isfinite(hi)) return ticks;
  const int e0 = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
  const int e1 = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
  const int decades = e1 - e0 + 1;
  if (decades < 2) {
    for (int e = e0 - 1; e <= e1; ++e) {
      for (double m : {1.0, 2.0, 5.0}) {
        const double t = m * std::pow(10.0, e);
        if (t >= lo * (1 - 1e-9) && t <= hi * (1 + 1e-9)) ticks.push_back(t);
      }
    }
    return ticks;
  }
  const int stride = std::max(1, (decades + 7) / 8);
  for (int e = e0; e <= e1; e += stride) ticks.push_back(std::pow(10.0, e));
  return ticks;
}

std::string RenderSvgPlot(const PlotSpec& spec) {
  const std::string id = spec.id.empty() ? "plot" : spec.id;
  const double w = spec.width, h = spec.height;
  const double left = kMarginLeft, right = w - kMarginRight;
  const double top = kMarginTop, bottom = h - kMarginBottom;

  std::vector<double> xs, ys;
  for (const auto& s : spec.series) {
    xs.insert(xs.end(), s.x.begin(), s.x.end());
    ys.insert(ys.end(), s.y.begin(), s.y.end());
    if (s.kind == SeriesKind::kBand) ys.insert(ys.end(), s.y_upper.begin(), s.y_upper.end());
  }
  for (const auto& r : spec.rules) (r.vertical ? xs : ys).push_back(r.value);
  for (const auto& sp : spec.spans) {
    xs.push_back(sp.from);
    xs.push_back(sp.to);
  }
  const Scale sx = MakeScale(spec.x, xs, left, right);
  const Scale sy = MakeScale(spec.y, ys, bottom, top);

  // Colours: series without a colour take palette entries in order.
  std::vector<std::string> colors;
  std::size_t next = 0;
  for (const auto& s : spec.series) {
    colors.push_back(s.color.empty() ? PlotPalette()[next++ % PlotPalette().size()] : s.color);
  }

  // Legend entries and their layout below the x-axis title.
  struct Entry {
    std::string label, color, kind;
    bool dashed;
  };
  std::vector<Entry> legend;
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const auto& s = spec.series[i];
    if (s.label.empty()) continue;
    const char* kind = s.kind == SeriesKind::kBand      ? "band"
                       : s.kind == SeriesKind::kScatter ? (s.marker == Marker::kCross ? "cross" : "dot")
                                                        : "line";
    legend.push_back({s.label, colors[i], kind, s.dashed});
  }
  for (const auto& sp : spec.spans) {
    if (!sp.label.empty()) legend.push_back({sp.label, sp.color, "span", false});
  }
  for (const auto& r : spec.rules) {
    if (!r.label.empty()) legend.push_back({r.label, r.color, "line", r.dashed});
  }
  std::vector<std::pair<double, double>> legend_pos;
  double lx = left, ly = h + 4.0;
  for (const auto& e : legend) {
    const double ew = 30.0 + kCharWidth * static_cast<double>(e.label.size()) + 16.0;
    if (lx + ew > w - 4.0 && lx > left) {
      lx = left;
      ly += kLegendRow;
    }
    legend_pos.emplace_back(lx, ly);
    lx += ew;
  }
  const double total_h = legend.empty() ? h : ly + kLegendRow;

  std::string out;
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\"" + Attr("id", id) +
         " width=\"" + SvgNumber(w) + "\" height=\"" + SvgNumber(total_h) + "\" viewBox=\"0 0 " +
         SvgNumber(w) + " " + SvgNumber(total_h) +
         "\" font-family=\"sans-serif\" font-size=\"12\" role=\"img\">\n";
  out += "<title>" + EscapeHtml(spec.title) + "</title>\n";
  out += "<defs><clipPath" + Attr("id", id + "-clip") + "><rect x=\"" + SvgNumber(left) +
         "\" y=\"" + SvgNumber(top) + "\" width=\"" + SvgNumber(right - left) + "\" height=\"" +
         SvgNumber(bottom - top) + "\"/></clipPath></defs>\n";
  out += "<rect x=\"0\" y=\"0\" width=\"" + SvgNumber(w) + "\" height=\"" + SvgNumber(total_h) +
         "\" fill=\"#ffffff\"/>\n";
  out += Text(w / 2, 20, spec.title, "middle", " font-size=\"14\" font-weight=\"bold\"");

  // Grid and ticks.
  const auto xticks = sx.log ? LogTicks(std::pow(10.0, sx.lo), std::pow(10.0, sx.hi))
                             : LinearTicks(sx.lo, sx.hi);
  const auto yticks = sy.log ? LogTicks(std::pow(10.0, sy.lo), std::pow(10.0, sy.hi))
                             : LinearTicks(sy.lo, sy.hi, 5);
  out += "<g class=\"grid\" stroke=\"#e4e4e4\" stroke-width=\"1\">\n";
  for (double t : xticks) out += Line(sx.Map(t), top, sx.Map(t), bottom, "");
  for (double t : yticks) out += Line(left, sy.Map(t), right, sy.Map(t), "");
  out += "</g>\n";

  // Spans, bands, lines, markers (clipped to the plot area).
  out += "<g" + Attr("clip-path", "url(#" + id + "-clip)") + ">\n";
  for (const auto& sp : spec.spans) {
    if (!sx.Drawable(sp.from) || !sx.Drawable(sp.to)) continue;
    const double a = sx.MapClamped(std::min(sp.from, sp.to));
    const double b = sx.MapClamped(std::max(sp.from, sp.to));
    out += "<rect class=\"span\" x=\"" + SvgNumber(a) + "\" y=\"" + SvgNumber(top) +
           "\" width=\"" + SvgNumber(b - a) + "\" height=\"" + SvgNumber(bottom - top) + "\"" +
           Attr("fill", sp.color) + " fill-opacity=\"0.6\"/>\n";
  }
  bool drew_data = false;
  for (int pass = 0; pass < 3; ++pass) {  // bands below lines below markers
    for (std::size_t i = 0; i < spec.series.size(); ++i) {
      const auto& s = spec.series[i];
      const auto& color = colors[i];
      if (pass == 0 && s.kind == SeriesKind::kBand) {
        const std::string band = BandPieces(s, sx, sy, color, s.opacity);
        drew_data |= !band.empty();
        out += band;
      } else if (pass == 1 && s.kind == SeriesKind::kLine) {
        std::string style = "stroke=\"" + EscapeHtml(color) + "\" stroke-width=\"" +
                            SvgNumber(s.stroke_width) + "\"";
        if (s.dashed) style += " stroke-dasharray=\"6 4\"";
        if (s.opacity < 1.0) style += " stroke-opacity=\"" + SvgNumber(s.opacity) + "\"";
        const std::string line = PolylinePieces(s, sx, sy, style);
        drew_data |= !line.empty();
        out += line;
      } else if (pass == 2 && s.kind == SeriesKind::kScatter) {
        const std::size_t n = std::min(s.x.size(), s.y.size());
        for (std::size_t k = 0; k < n; ++k) {
          if (!sx.Drawable(s.x[k]) || !sy.Drawable(s.y[k])) continue;
          out += DrawMarker(s.marker, sx.Map(s.x[k]), sy.Map(s.y[k]), s.marker_radius, color,
                        s.opacity);
          drew_data = true;
        }
      }
    }
  }
  for (const auto& r : spec.rules) {
    const Scale& s = r.vertical ? sx : sy;
    if (!s.Drawable(r.value)) continue;
    const double p = s.Map(r.value);
    std::string style = "class=\"rule\" stroke=\"" + EscapeHtml(r.color) + "\" stroke-width=\"1.5\"";
    if (r.dashed) style += " stroke-dasharray=\"5 3\"";
    out += r.vertical ? Line(p, top, p, bottom, style) : Line(left, p, right, p, style);
  }
  out += "</g>\n";
  if (!drew_data) {
    out += Text((left + right) / 2, (top + bottom) / 2, "no data", "middle",
                " fill=\"#888888\" font-size=\"16\"");
  }

  // Axes, tick labels and axis titles.
  out += "<g class=\"axes\" stroke=\"#333333\" stroke-width=\"1\">\n";
  out += Line(left, bottom, right, bottom, "");
  out += Line(left, top, left, bottom, "");
  for (double t : xticks) out += Line(sx.Map(t), bottom, sx.Map(t), bottom + 5, "");
  for (double t : yticks) out += Line(left - 5, sy.Map(t), left, sy.Map(t), "");
  out += "</g>\n<g class=\"tick-labels\" fill=\"#333333\">\n";
  for (double t : xticks) out += Text(sx.Map(t), bottom + 18, FormatTick(t), "middle");
  for (double t : yticks) out += Text(left - 8, sy.Map(t) + 4, FormatTick(t), "end");
  out += "</g>\n";
  out += Text((left + right) / 2, h - 10, spec.x.label, "middle");
  out += "<text transform=\"translate(16," + SvgNumber((top + bottom) / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + EscapeHtml(spec.y.label) + "</text>\n";

  if (!legend.empty()) {
    out += "<g class=\"legend\">\n";
    for (std::size_t i = 0; i < legend.size(); ++i) {
      const auto& e = legend[i];
      const auto [x, y] = legend_pos[i];
      const double cy = y + kLegendRow / 2;
      if (e.kind == "band" || e.kind == "span") {
        out += "<rect x=\"" + SvgNumber(x) + "\" y=\"" + SvgNumber(cy - 5) +
               "\" width=\"24\" height=\"10\"" + Attr("fill", e.color) + " fill-opacity=\"" +
               (e.kind == "band" ? "0.3" : "0.8") + "\"/>\n";
      } else if (e.kind == "dot") {
        out += DrawMarker(Marker::kCircle, x + 12, cy, 3.0, e.color, 1.0);
      } else if (e.kind == "cross") {
        out += DrawMarker(Marker::kCross, x + 12, cy, 4.0, e.color, 1.0);
      } else {
        out += Line(x, cy, x + 24, cy,
                    "stroke=\"" + EscapeHtml(e.color) + "\" stroke-width=\"2\"" +
                        (e.dashed ? " stroke-dasharray=\"5 3\"" : ""));
      }
      out += Text(x + 30, cy + 4, e.label, "start");
    }
    out += "</g>\n";
  }
  out += "</svg>\n";
  return out;
}

}  // namespace fbv::reports
