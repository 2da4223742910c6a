#include "reports/svg_radii.h"

#include <algorithm>
#include <cmath>

#include "reports/html_format.h"
#include "reports/svg_plot.h"

namespace fbv::reports {

namespace {

bool Drawable(double r) { return std::isfinite(r) && r > 0.0; }

std::string Circle(double cx, double cy, double r, const std::string& style) {
  return "<circle cx=\"" + SvgNumber(cx) + "\" cy=\"" + SvgNumber(cy) + "\" r=\"" +
         SvgNumber(r) + "\" " + style + "/>\n";
}

}  // namespace

std::string RenderSvgRadii(const RadiiSpec& spec) {
  const double w = spec.width, h = spec.height;
  const double cy = h / 2 + 8, max_px = h / 2 - 22, min_px = 10;
  const double cx = max_px + 16;

  double lo = INFINITY, hi = 0;
  for (const auto& r : spec.radii) {
    if (!Drawable(r.value)) continue;
    lo = std::min(lo, r.value);
    hi = std::max(hi, r.value);
  }
  if (spec.annulus && Drawable(spec.annulus->first) && Drawable(spec.annulus->second)) {
    lo = std::min(lo, spec.annulus->first);
    hi = std::max(hi, spec.annulus->second);
  }
  const bool any = hi > 0;
  const bool log = any && hi / lo > 20.0;
  auto to_px = [&](double r) {
    if (!log) return max_px * r / hi;
    return min_px + (std::log10(r) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) *
                        (max_px - min_px);
  };

  std::string out;
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"radii\" id=\"" + EscapeHtml(spec.id) +
         "\" width=\"" + SvgNumber(w) + "\" height=\"" + SvgNumber(h) + "\" viewBox=\"0 0 " +
         SvgNumber(w) + " " + SvgNumber(h) +
         "\" font-family=\"sans-serif\" font-size=\"12\" role=\"img\">\n";
  out += "<title>" + EscapeHtml(spec.title) + "</title>\n";
  out += "<rect x=\"0\" y=\"0\" width=\"" + SvgNumber(w) + "\" height=\"" + SvgNumber(h) +
         "\" fill=\"#ffffff\"/>\n";
  out += "<text x=\"" + SvgNumber(w / 2) + "\" y=\"18\" text-anchor=\"middle\" font-size=\"14\" "
         "font-weight=\"bold\">" + EscapeHtml(spec.title) + "</text>\n";

  double ly = 52;
  const double lx = 2 * cx + 24;
  if (spec.annulus && Drawable(spec.annulus->first) && Drawable(spec.annulus->second) &&
      spec.annulus->first < spec.annulus->second) {
    const double a = to_px(spec.annulus->first), b = to_px(spec.annulus->second);
    // Ring as one path with two opposite circles (even-odd fill).
    out += "<path class=\"annulus\" fill=\"#cfe3f7\" fill-rule=\"evenodd\" stroke=\"none\" d=\"M " +
           SvgNumber(cx - b) + " " + SvgNumber(cy) + " a " + SvgNumber(b) + " " + SvgNumber(b) +
           " 0 1 0 " + SvgNumber(2 * b) + " 0 a " + SvgNumber(b) + " " + SvgNumber(b) +
           " 0 1 0 " + SvgNumber(-2 * b) + " 0 Z M " + SvgNumber(cx - a) + " " + SvgNumber(cy) +
           " a " + SvgNumber(a) + " " + SvgNumber(a) + " 0 1 0 " + SvgNumber(2 * a) + " 0 a " +
           SvgNumber(a) + " " + SvgNumber(a) + " 0 1 0 " + SvgNumber(-2 * a) + " 0 Z\"/>\n";
    out += "<rect x=\"" + SvgNumber(lx) + "\" y=\"" + SvgNumber(ly - 10) +
           "\" width=\"24\" height=\"12\" fill=\"#cfe3f7\"/>\n";
    out += "<text x=\"" + SvgNumber(lx + 32) + "\" y=\"" + SvgNumber(ly) + "\">" +
           EscapeHtml(spec.annulus_label) + "</text>\n";
    ly += 22;
  }
  // Largest first, so that labels of small circles stay on top.
  std::vector<const RadiusMark*> order;
  for (const auto& r : spec.radii) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(), [](const RadiusMark* a, const RadiusMark* b) {
    return (Drawable(a->value) ? a->value : 0) > (Drawable(b->value) ? b->value : 0);
  });
  for (const RadiusMark* r : order) {
    const std::string color = EscapeHtml(r->color);
    const std::string dash = r->dashed ? " stroke-dasharray=\"5 3\"" : "";
    std::string label = r->name + " = " + r->value_text;
    if (Drawable(r->value) && any) {
      out += Circle(cx, cy, to_px(r->value),
                    "class=\"radius\" fill=\"none\" stroke=\"" + color + "\" stroke-width=\"1.8\"" + dash);
      out += "<line x1=\"" + SvgNumber(lx) + "\" y1=\"" + SvgNumber(ly - 4) + "\" x2=\"" +
             SvgNumber(lx + 24) + "\" y2=\"" + SvgNumber(ly - 4) + "\" stroke=\"" + color +
             "\" stroke-width=\"2\"" + dash + "/>\n";
    } else {
      label += " (not drawn)";
    }
    out += "<text x=\"" + SvgNumber(lx + 32) + "\" y=\"" + SvgNumber(ly) + "\">" +
           EscapeHtml(label) + "</text>\n";
    ly += 22;
  }
  out += Circle(cx, cy, 2, "fill=\"#000000\"");
  out += "<text x=\"" + SvgNumber(lx) + "\" y=\"" + SvgNumber(h - 12) + "\" fill=\"#555555\" font-size=\"11\">" +
         EscapeHtml(log ? "radius ∝ log10(r): not to scale (radii span " + FormatTick(hi / lo) + "x)"
                        : "radius ∝ r (to scale)") +
         "</text>\n";
  out += "</svg>\n";
  return out;
}

std::string RenderSvgRadiusAxis(const RadiiSpec& spec) {
  std::vector<const RadiusMark*> drawn, missing;
  for (const auto& r : spec.radii) (Drawable(r.value) ? drawn : missing).push_back(&r);
  std::stable_sort(drawn.begin(), drawn.end(), [](const RadiusMark* a, const RadiusMark* b) { return a->value < b->value; });
  double lo = INFINITY, hi = 0;
  for (const RadiusMark* r : drawn) lo = std::min(lo, r->value), hi = std::max(hi, r->value);
  const bool annulus = spec.annulus && Drawable(spec.annulus->first) && Drawable(spec.annulus->second) &&
                       spec.annulus->first < spec.annulus->second;
  if (annulus) lo = std::min(lo, spec.annulus->first), hi = std::max(hi, spec.annulus->second);
  const bool any = hi > 0;
  const bool log = any && hi / lo > 20.0;
  const double w = spec.width, left = 30, right = w - 30;
  // Log axis from the decade below the smallest radius to the one above the largest.
  const double a0 = log ? std::floor(std::log10(lo)) : 0.0, a1 = log ? std::ceil(std::log10(hi)) : hi * 1.08;
  const auto to_px = [&](double r) {
    const double t = log ? (std::log10(r) - a0) / std::max(1.0, a1 - a0) : r / (a1 > 0 ? a1 : 1.0);
    return left + t * (right - left);
  };
  constexpr int kRows = 3;  // label rows above the axis, assigned so that neighbours do not collide
  const double axis_y = 40 + 18 * kRows + 10;
  const double h = axis_y + 58 + 18 * static_cast<double>(missing.size());
  std::string out;
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"radius-axis\" id=\"" + EscapeHtml(spec.id) +
         "\" width=\"" + SvgNumber(w) + "\" height=\"" + SvgNumber(h) + "\" viewBox=\"0 0 " + SvgNumber(w) + " " +
         SvgNumber(h) + "\" font-family=\"sans-serif\" font-size=\"12\" role=\"img\">\n";
  out += "<title>" + EscapeHtml(spec.title) + "</title>\n";
  out += "<rect x=\"0\" y=\"0\" width=\"" + SvgNumber(w) + "\" height=\"" + SvgNumber(h) + "\" fill=\"#ffffff\"/>\n";
  out += "<text x=\"" + SvgNumber(w / 2) + "\" y=\"18\" text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\">" +
         EscapeHtml(spec.title) + "</text>\n";
  if (annulus) {
    const double x0 = to_px(spec.annulus->first), x1 = to_px(spec.annulus->second);
    out += "<rect class=\"annulus\" x=\"" + SvgNumber(x0) + "\" y=\"" + SvgNumber(axis_y - 7) + "\" width=\"" +
           SvgNumber(x1 - x0) + "\" height=\"14\" fill=\"#cfe3f7\"/>\n";
    out += "<text x=\"" + SvgNumber((x0 + x1) / 2) + "\" y=\"" + SvgNumber(axis_y + 34) +
           "\" text-anchor=\"middle\" fill=\"#355f8a\">" + EscapeHtml(spec.annulus_label) + "</text>\n";
  }
  out += "<line x1=\"" + SvgNumber(left) + "\" y1=\"" + SvgNumber(axis_y) + "\" x2=\"" + SvgNumber(right) + "\" y2=\"" +
         SvgNumber(axis_y) + "\" stroke=\"#333333\" stroke-width=\"1.2\"/>\n";
  if (any) {
    if (log) {
      for (double e = a0; e <= a1 + 0.5; e += 1.0) {
        const double x = to_px(std::pow(10.0, e));
        out += "<line x1=\"" + SvgNumber(x) + "\" y1=\"" + SvgNumber(axis_y) + "\" x2=\"" + SvgNumber(x) + "\" y2=\"" +
               SvgNumber(axis_y + 5) + "\" stroke=\"#333333\"/><text x=\"" + SvgNumber(x) + "\" y=\"" +
               SvgNumber(axis_y + 18) + "\" text-anchor=\"middle\" fill=\"#555555\">" +
               EscapeHtml(FormatTick(std::pow(10.0, e))) + "</text>\n";
      }
    } else {
      for (double t : LinearTicks(0.0, a1, 6)) {
        const double x = to_px(t);
        out += "<line x1=\"" + SvgNumber(x) + "\" y1=\"" + SvgNumber(axis_y) + "\" x2=\"" + SvgNumber(x) + "\" y2=\"" +
               SvgNumber(axis_y + 5) + "\" stroke=\"#333333\"/><text x=\"" + SvgNumber(x) + "\" y=\"" +
               SvgNumber(axis_y + 18) + "\" text-anchor=\"middle\" fill=\"#555555\">" + EscapeHtml(FormatTick(t)) +
               "</text>\n";
      }
    }
  }
  // Markers: a tick through the axis, the label in the lowest row whose last label ends left of it.
  std::vector<double> row_end(kRows, -INFINITY);
  for (const RadiusMark* r : drawn) {
    const double x = to_px(r->value);
    const std::string label = r->name + " = " + r->value_text;
    const double width = 7.0 * static_cast<double>(label.size()) * 0.8;
    int row = 0;
    while (row + 1 < kRows && row_end[row] > x - 4) ++row;
    row_end[row] = x + width;
    const double ty = axis_y - 14 - 18 * row;
    const std::string color = EscapeHtml(r->color);
    out += "<line class=\"radius\" x1=\"" + SvgNumber(x) + "\" y1=\"" + SvgNumber(ty + 3) + "\" x2=\"" +
           SvgNumber(x) + "\" y2=\"" + SvgNumber(axis_y + 7) + "\" stroke=\"" + color + "\" stroke-width=\"2\"" +
           (r->dashed ? " stroke-dasharray=\"3 2\"" : "") + "/>\n";
    out += "<text x=\"" + SvgNumber(x + 3) + "\" y=\"" + SvgNumber(ty) + "\" fill=\"" + color + "\">" +
           EscapeHtml(label) + "</text>\n";
  }
  double ly = axis_y + 52;
  for (const RadiusMark* r : missing) {
    out += "<text x=\"" + SvgNumber(left) + "\" y=\"" + SvgNumber(ly) + "\">" + EscapeHtml(r->name + " = " + r->value_text + " (not drawn)") +
           "</text>\n";
    ly += 18;
  }
  out += "<text x=\"" + SvgNumber(right) + "\" y=\"" + SvgNumber(h - 6) + "\" text-anchor=\"end\" fill=\"#555555\" font-size=\"11\">" +
         EscapeHtml(log ? "radius |x|, log scale" : "radius |x|, linear scale") + "</text>\n";
  out += "</svg>\n";
  return out;
}

}  // namespace fbv::reports
