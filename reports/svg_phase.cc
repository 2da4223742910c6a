#include "reports/svg_phase.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "reports/html_format.h"
#include "reports/svg_plot.h"

namespace fbv::reports {

namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Inputs at which w is sampled: the corners of U (at most 2^10) and its centre.
std::vector<bounds::Vec> SampleInputs(const std::vector<bounds::Interval>& U) {
  const int m = static_cast<int>(U.size());
  std::vector<bounds::Vec> inputs;
  bounds::Vec centre(m);
  for (int k = 0; k < m; ++k) centre[k] = bounds::Mid(U[k]);
  inputs.push_back(centre);
  if (m > 10) return inputs;
  for (long mask = 0; mask < (1L << m); ++mask) {
    bounds::Vec u(m);
    for (int k = 0; k < m; ++k) u[k] = (mask >> k) & 1 ? U[k].upper() : U[k].lower();
    inputs.push_back(u);
  }
  return inputs;
}

json NumberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::vector<double> Numbers(const json& a) {
  std::vector<double> out;
  if (!a.is_array()) return out;
  for (const json& e : a) out.push_back(e.is_number() ? e.get<double>() : kNaN);
  return out;
}

std::string Num(double v) { return SvgNumber(v); }

}  // namespace

PhasePlaneData SamplePhasePlane(const bounds::Problem& problem, const PhaseSliceRequest& r) {
  const int n = problem.n();
  if (r.i < 0 || r.j < 0 || r.i >= n || r.j >= n || r.i == r.j)
    throw std::invalid_argument("SamplePhasePlane: the coordinates must be two different ones of 0..n-1");
  PhasePlaneData d;
  d.id = r.id;
  d.i = r.i;
  d.j = r.j;
  d.fixed = r.fixed.empty() ? std::vector<double>(static_cast<std::size_t>(n), 0.0) : r.fixed;
  if (static_cast<int>(d.fixed.size()) != n) throw std::invalid_argument("SamplePhasePlane: fixed needs n values");
  d.names = r.names;
  if (static_cast<int>(d.names.size()) != n) {
    d.names.clear();
    for (int k = 0; k < n; ++k) d.names.push_back("x" + std::to_string(k + 1));
  }
  double h = r.half_width;
  if (!(h > 0)) {
    for (const PhaseBall& b : r.balls)
      if (std::isfinite(b.radius)) h = std::max(h, 1.15 * b.radius);
    if (!(h > 0)) h = 1.15 * problem.defaults().S;
  }
  d.x_min = d.fixed[r.i] - h, d.x_max = d.fixed[r.i] + h;
  d.y_min = d.fixed[r.j] - h, d.y_max = d.fixed[r.j] + h;
  d.nx = d.ny = std::max(3, r.grid);
  d.Lhat = r.Lhat;
  d.balls = r.balls;
  d.boxes = r.boxes;
  d.trajectories = r.trajectories;
  d.title = r.title.empty() ? "Phase plane (" + d.names[r.i] + ", " + d.names[r.j] + ")" : r.title;
  if (n > 2) {
    std::string others;
    for (int k = 0; k < n; ++k)
      if (k != r.i && k != r.j) others += (others.empty() ? "" : ", ") + d.names[k] + " = " + FormatApprox(d.fixed[k], 4);
    if (r.title.empty()) d.title += ", slice " + others;
  }
  const std::vector<bounds::Vec> inputs = SampleInputs(problem.input_box());
  d.L.assign(static_cast<std::size_t>(d.nx * d.ny), kNaN);
  d.w.assign(static_cast<std::size_t>(d.nx * d.ny), kNaN);
  bounds::Vec x(n);
  for (int k = 0; k < n; ++k) x[k] = d.fixed[k];
  for (int b = 0; b < d.ny; ++b)
    for (int a = 0; a < d.nx; ++a) {
      x[r.i] = d.x_min + (d.x_max - d.x_min) * a / (d.nx - 1);
      x[r.j] = d.y_min + (d.y_max - d.y_min) * b / (d.ny - 1);
      const bounds::ClfPoint p = problem.EvalL(x);
      d.L[static_cast<std::size_t>(b * d.nx + a)] = p.value;
      if (p.active_gradients.empty()) continue;
      double best = INFINITY;  // min over u of the lower Dini derivative min over gradients
      for (const bounds::Vec& u : inputs) {
        const bounds::Vec f = problem.F(x, u);
        double dini = INFINITY;
        for (const bounds::Vec& g : p.active_gradients) dini = std::min(dini, g.dot(f));
        best = std::min(best, dini);
      }
      d.w[static_cast<std::size_t>(b * d.nx + a)] = std::isfinite(best) ? -best : kNaN;
    }
  // Level sets: fractions of Lhat (when given), else of the largest L on the grid.
  double top = 0.0;
  for (double v : d.L)
    if (std::isfinite(v)) top = std::max(top, v);
  const double base = d.Lhat && *d.Lhat > 0 ? *d.Lhat : top / 2;
  if (base > 0)
    for (double f : {0.125, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0})
      if (f * base <= top) d.levels.push_back(f * base);
  return d;
}

PhaseSliceRequest PhaseRequestFor(const bounds::CertifyResult& r) {
  PhaseSliceRequest q;
  const int n = r.n;
  q.i = 0;
  q.j = n >= 2 ? 1 : 0;
  q.fixed.assign(static_cast<std::size_t>(std::max(n, 0)), 0.0);
  if (r.counterexample && r.counterexample->x.size() == n)
    for (int k = 2; k < n; ++k) q.fixed[k] = r.counterexample->x[k];
  if (std::isfinite(r.quantities.Lhat.enclosure.upper())) q.Lhat = r.quantities.Lhat.enclosure.upper();
  q.balls = {{"B_s", r.s.lower(), "#2e7d32"}, {"B_S", r.S.upper(), "#1f5fa8"}};
  if (std::isfinite(r.quantities.Rc) && r.quantities.Rc > 0) q.balls.push_back({"B_Rc", r.quantities.Rc, "#555555", true});
  double h = 0.0;
  for (const PhaseBall& b : q.balls)
    if (std::isfinite(b.radius)) h = std::max(h, 1.15 * b.radius);
  if (r.counterexample && r.counterexample->x.size() == n) {
    const bounds::Vec& x = r.counterexample->x;
    std::vector<double> p(x.data(), x.data() + n);
    q.boxes = {{"counterexample (|x| = " + FormatApprox(r.counterexample->norm, 4) + ")", p, p}};
    if (n >= 2) h = std::max(h, 1.15 * std::max(std::abs(x[0]), std::abs(x[1])));
  }
  q.half_width = h;
  return q;
}

json PhasePlaneToJson(const PhasePlaneData& d) {
  json j;
  j["coordinates"] = {d.i, d.j};
  j["names"] = d.names;
  j["fixed"] = d.fixed;
  j["title"] = d.title;
  j["x_range"] = {d.x_min, d.x_max};
  j["y_range"] = {d.y_min, d.y_max};
  j["nx"] = d.nx;
  j["ny"] = d.ny;
  json L = json::array(), w = json::array();
  for (double v : d.L) L.push_back(NumberOrNull(v));
  for (double v : d.w) w.push_back(NumberOrNull(v));
  j["L"] = L;
  j["w_sampled"] = w;
  j["w_note"] = d.w_note;
  j["Lhat"] = d.Lhat ? NumberOrNull(*d.Lhat) : json(nullptr);
  j["levels"] = d.levels;
  json balls = json::array();
  for (const PhaseBall& b : d.balls)
    balls.push_back({{"name", b.name}, {"radius", NumberOrNull(b.radius)}, {"color", b.color}, {"dashed", b.dashed}});
  j["balls"] = balls;
  json boxes = json::array();
  for (const PhaseBox& b : d.boxes) boxes.push_back({{"label", b.label}, {"lo", b.lo}, {"hi", b.hi}});
  j["boxes"] = boxes;
  json tr = json::array();
  for (const PhaseTrajectory& t : d.trajectories) tr.push_back({{"label", t.label}, {"points", t.points}});
  j["trajectories"] = tr;
  return j;
}

std::optional<PhasePlaneData> PhasePlaneFromJson(const json& v) {
  if (!v.is_object()) return std::nullopt;
  PhasePlaneData d;
  try {
    const auto c = v.at("coordinates");
    d.i = c.at(0).get<int>();
    d.j = c.at(1).get<int>();
    if (v.contains("names") && v["names"].is_array())
      for (const json& s : v["names"]) d.names.push_back(s.is_string() ? s.get<std::string>() : "");
    d.fixed = Numbers(v.value("fixed", json::array()));
    if (v.contains("title") && v["title"].is_string()) d.title = v["title"];
    const auto xr = Numbers(v.at("x_range")), yr = Numbers(v.at("y_range"));
    if (xr.size() != 2 || yr.size() != 2) return std::nullopt;
    d.x_min = xr[0], d.x_max = xr[1], d.y_min = yr[0], d.y_max = yr[1];
    d.nx = v.at("nx").get<int>();
    d.ny = v.at("ny").get<int>();
    d.L = Numbers(v.at("L"));
    d.w = Numbers(v.value("w_sampled", json::array()));
    if (v.contains("w_note") && v["w_note"].is_string()) d.w_note = v["w_note"];
    if (v.contains("Lhat") && v["Lhat"].is_number()) d.Lhat = v["Lhat"].get<double>();
    d.levels = Numbers(v.value("levels", json::array()));
    for (const json& b : v.value("balls", json::array()))
      if (b.is_object())
        d.balls.push_back({b.value("name", ""), b.contains("radius") && b["radius"].is_number() ? b["radius"].get<double>() : kNaN,
                           b.contains("color") && b["color"].is_string() ? b["color"].get<std::string>() : "#333333",
                           b.contains("dashed") && b["dashed"].is_boolean() && b["dashed"].get<bool>()});
    for (const json& b : v.value("boxes", json::array()))
      if (b.is_object()) d.boxes.push_back({b.value("label", ""), Numbers(b.value("lo", json::array())), Numbers(b.value("hi", json::array()))});
    for (const json& t : v.value("trajectories", json::array())) {
      if (!t.is_object()) continue;
      PhaseTrajectory tr;
      tr.label = t.value("label", "");
      for (const json& p : t.value("points", json::array())) tr.points.push_back(Numbers(p));
      d.trajectories.push_back(std::move(tr));
    }
  } catch (const json::exception&) {
    return std::nullopt;
  }
  const bool sizes = d.nx >= 2 && d.ny >= 2 && d.L.size() == static_cast<std::size_t>(d.nx) * d.ny &&
                     (d.w.empty() || d.w.size() == d.L.size());
  const bool ranges = std::isfinite(d.x_min) && std::isfinite(d.x_max) && d.x_min < d.x_max &&
                      std::isfinite(d.y_min) && std::isfinite(d.y_max) && d.y_min < d.y_max;
  if (!sizes || !ranges || d.i < 0 || d.j < 0 || d.i == d.j) return std::nullopt;
  if (d.w.empty()) d.w.assign(d.L.size(), kNaN);
  return d;
}

std::string RenderSvgPhase(const PhasePlaneData& d) {
  const double W = 660, left = 56, top = 34, plot = 420;
  const double legend_rows = 4 + static_cast<double>(d.balls.size() + d.boxes.size() + (d.trajectories.empty() ? 0 : 1));
  const double H = top + plot + 44 + 18 * legend_rows;
  const auto sx = [&](double x) { return left + (x - d.x_min) / (d.x_max - d.x_min) * plot; };
  const auto sy = [&](double y) { return top + plot - (y - d.y_min) / (d.y_max - d.y_min) * plot; };
  const double cw = plot / (d.nx - 1), ch = plot / (d.ny - 1);
  const auto at = [&](const std::vector<double>& v, int a, int b) { return v[static_cast<std::size_t>(b * d.nx + a)]; };
  const std::string id = EscapeHtml(d.id);

  std::string out;
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"phase-plane\" id=\"" + id + "\" width=\"" + Num(W) +
         "\" height=\"" + Num(H) + "\" viewBox=\"0 0 " + Num(W) + " " + Num(H) +
         "\" font-family=\"sans-serif\" font-size=\"12\" role=\"img\">\n";
  out += "<title>" + EscapeHtml(d.title) + "</title>\n";
  out += "<defs><clipPath id=\"" + id + "-clip\"><rect x=\"" + Num(left) + "\" y=\"" + Num(top) + "\" width=\"" +
         Num(plot) + "\" height=\"" + Num(plot) + "\"/></clipPath>"
         "<pattern id=\"" + id + "-hatch\" width=\"8\" height=\"8\" patternUnits=\"userSpaceOnUse\" "
         "patternTransform=\"rotate(45)\"><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"8\" stroke=\"#ef6c00\" "
         "stroke-width=\"1.2\" stroke-opacity=\"0.55\"/></pattern></defs>\n";
  out += "<rect x=\"0\" y=\"0\" width=\"" + Num(W) + "\" height=\"" + Num(H) + "\" fill=\"#ffffff\"/>\n";
  out += "<text x=\"" + Num(W / 2) + "\" y=\"18\" text-anchor=\"middle\" font-size=\"13\" font-weight=\"bold\">" +
         EscapeHtml(d.title) + "</text>\n";
  out += "<g clip-path=\"url(#" + id + "-clip)\">\n";

  // Sign map of the sampled w: one rect per horizontal run of cells of the same sign (a cell is
  // "w <= 0" when a sampled corner has w <= 0, "w > 0" when all four are > 0, else not drawn).
  const auto cell_class = [&](int a, int b) {
    int positive = 0;
    for (int da = 0; da < 2; ++da)
      for (int db = 0; db < 2; ++db) {
        const double v = at(d.w, a + da, b + db);
        if (!std::isfinite(v)) return 0;
        if (v <= 0) return -1;
        ++positive;
      }
    return positive == 4 ? 1 : 0;
  };
  const auto runs = [&](auto&& cls, int want, const std::string& attrs) {
    std::string s;
    for (int b = 0; b + 1 < d.ny; ++b)
      for (int a = 0; a + 1 < d.nx;) {
        if (cls(a, b) != want) {
          ++a;
          continue;
        }
        int e = a;
        while (e + 1 < d.nx && cls(e, b) == want) ++e;
        const double x0 = left + (a + 0.0) * cw, x1 = left + e * cw;
        const double y1 = top + plot - b * ch, y0 = y1 - ch;
        s += "<rect x=\"" + Num(x0) + "\" y=\"" + Num(y0) + "\" width=\"" + Num(x1 - x0) + "\" height=\"" + Num(ch) +
             "\" " + attrs + "/>\n";
        a = e;
      }
    return s;
  };
  out += "<g shape-rendering=\"crispEdges\">\n";
  out += runs(cell_class, 1, "class=\"w-positive\" fill=\"#e3f3e3\" stroke=\"none\"");
  out += runs(cell_class, -1, "class=\"w-nonpositive\" fill=\"#f9d9d9\" stroke=\"none\"");
  out += "</g>\n";
  // {L <= Lhat}: cells whose four corners have L <= Lhat, hatched.
  if (d.Lhat) {
    const double lh = *d.Lhat;
    const auto sub = [&](int a, int b) {
      for (int da = 0; da < 2; ++da)
        for (int db = 0; db < 2; ++db) {
          const double v = at(d.L, a + da, b + db);
          if (!(std::isfinite(v) && v <= lh)) return 0;
        }
      return 1;
    };
    out += runs(sub, 1, "class=\"sublevel\" fill=\"url(#" + id + "-hatch)\" stroke=\"none\"");
  }
  // Level sets by marching squares (linear interpolation on the cell edges).
  for (double c : d.levels) {
    if (!std::isfinite(c)) continue;
    std::string path;
    for (int b = 0; b + 1 < d.ny; ++b)
      for (int a = 0; a + 1 < d.nx; ++a) {
        const double v[4] = {at(d.L, a, b), at(d.L, a + 1, b), at(d.L, a + 1, b + 1), at(d.L, a, b + 1)};
        if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]))) continue;
        const double px[4] = {left + a * cw, left + (a + 1) * cw, left + (a + 1) * cw, left + a * cw};
        const double py[4] = {top + plot - b * ch, top + plot - b * ch, top + plot - (b + 1) * ch, top + plot - (b + 1) * ch};
        std::vector<std::pair<double, double>> cuts;
        for (int e = 0; e < 4; ++e) {
          const int f = (e + 1) % 4;
          if ((v[e] < c) == (v[f] < c)) continue;
          const double t = (c - v[e]) / (v[f] - v[e]);
          cuts.emplace_back(px[e] + t * (px[f] - px[e]), py[e] + t * (py[f] - py[e]));
        }
        for (std::size_t k = 0; k + 1 < cuts.size(); k += 2)
          path += "M" + Num(cuts[k].first) + " " + Num(cuts[k].second) + "L" + Num(cuts[k + 1].first) + " " +
                  Num(cuts[k + 1].second);
      }
    if (path.empty()) continue;
    const bool is_lhat = d.Lhat && c == *d.Lhat;
    out += std::string("<path class=\"") + (is_lhat ? "level lhat" : "level") + "\" fill=\"none\" stroke=\"" +
           (is_lhat ? "#ef6c00" : "#7a8ca8") + "\" stroke-width=\"" + (is_lhat ? "2" : "0.9") + "\" d=\"" + path +
           "\"/>\n";
  }
  // Balls: their circles in the slice plane (radius sqrt(R^2 - |fixed off the plane|^2)).
  double off2 = 0.0;
  for (int k = 0; k < static_cast<int>(d.fixed.size()); ++k)
    if (k != d.i && k != d.j) off2 += d.fixed[k] * d.fixed[k];
  for (const PhaseBall& b : d.balls) {
    if (!(std::isfinite(b.radius) && b.radius * b.radius > off2)) continue;
    const double r = std::sqrt(b.radius * b.radius - off2);
    out += "<ellipse class=\"ball\" cx=\"" + Num(sx(0.0)) + "\" cy=\"" + Num(sy(0.0)) + "\" rx=\"" +
           Num(r / (d.x_max - d.x_min) * plot) + "\" ry=\"" + Num(r / (d.y_max - d.y_min) * plot) +
           "\" fill=\"none\" stroke=\"" + EscapeHtml(b.color) + "\" stroke-width=\"1.6\"" +
           (b.dashed ? " stroke-dasharray=\"6 3\"" : "") + "/>\n";
  }
  // Trajectories (projected).
  for (const PhaseTrajectory& t : d.trajectories) {
    std::string pts;
    for (const auto& p : t.points) {
      if (static_cast<int>(p.size()) <= std::max(d.i, d.j)) continue;
      if (!(std::isfinite(p[d.i]) && std::isfinite(p[d.j]))) continue;
      pts += (pts.empty() ? "" : " ") + Num(sx(p[d.i])) + "," + Num(sy(p[d.j]));
    }
    if (!pts.empty())
      out += "<polyline class=\"trajectory\" fill=\"none\" stroke=\"#6a3d9a\" stroke-width=\"1.2\" points=\"" + pts +
             "\"/>\n";
  }
  // Boxes (a counterexample's enclosure), at least 5 px wide so that they stay visible.
  for (const PhaseBox& b : d.boxes) {
    if (static_cast<int>(b.lo.size()) <= std::max(d.i, d.j) || b.hi.size() != b.lo.size()) continue;
    double x0 = sx(b.lo[d.i]), x1 = sx(b.hi[d.i]), y0 = sy(b.hi[d.j]), y1 = sy(b.lo[d.j]);
    if (!(std::isfinite(x0) && std::isfinite(x1) && std::isfinite(y0) && std::isfinite(y1))) continue;
    if (x1 - x0 < 5) x0 = (x0 + x1) / 2 - 2.5, x1 = x0 + 5;
    if (y1 - y0 < 5) y0 = (y0 + y1) / 2 - 2.5, y1 = y0 + 5;
    out += "<rect class=\"box\" x=\"" + Num(x0) + "\" y=\"" + Num(y0) + "\" width=\"" + Num(x1 - x0) + "\" height=\"" +
           Num(y1 - y0) + "\" fill=\"#c62828\" fill-opacity=\"0.35\" stroke=\"#c62828\" stroke-width=\"1.5\"/>\n";
  }
  out += "</g>\n";
  // Frame, ticks and axis labels.
  out += "<rect x=\"" + Num(left) + "\" y=\"" + Num(top) + "\" width=\"" + Num(plot) + "\" height=\"" + Num(plot) +
         "\" fill=\"none\" stroke=\"#333333\"/>\n";
  for (double t : LinearTicks(d.x_min, d.x_max, 6)) {
    const double x = sx(t);
    out += "<line x1=\"" + Num(x) + "\" y1=\"" + Num(top + plot) + "\" x2=\"" + Num(x) + "\" y2=\"" + Num(top + plot + 4) +
           "\" stroke=\"#333333\"/><text x=\"" + Num(x) + "\" y=\"" + Num(top + plot + 16) +
           "\" text-anchor=\"middle\">" + EscapeHtml(FormatTick(t)) + "</text>\n";
  }
  for (double t : LinearTicks(d.y_min, d.y_max, 6)) {
    const double y = sy(t);
    out += "<line x1=\"" + Num(left - 4) + "\" y1=\"" + Num(y) + "\" x2=\"" + Num(left) + "\" y2=\"" + Num(y) +
           "\" stroke=\"#333333\"/><text x=\"" + Num(left - 6) + "\" y=\"" + Num(y + 4) + "\" text-anchor=\"end\">" +
           EscapeHtml(FormatTick(t)) + "</text>\n";
  }
  const auto name = [&](int k) {
    return k < static_cast<int>(d.names.size()) ? d.names[k] : "x" + std::to_string(k + 1);
  };
  out += "<text x=\"" + Num(left + plot / 2) + "\" y=\"" + Num(top + plot + 32) + "\" text-anchor=\"middle\">" +
         EscapeHtml(name(d.i)) + "</text>\n";
  out += "<text x=\"14\" y=\"" + Num(top + plot / 2) + "\" text-anchor=\"middle\" transform=\"rotate(-90 14 " +
         Num(top + plot / 2) + ")\">" + EscapeHtml(name(d.j)) + "</text>\n";
  // Legend.
  double ly = top + plot + 52;
  const auto row = [&](const std::string& swatch, const std::string& text) {
    out += swatch + "<text x=\"" + Num(left + 34) + "\" y=\"" + Num(ly + 4) + "\">" + EscapeHtml(text) + "</text>\n";
    ly += 18;
  };
  const auto patch = [&](const std::string& fill) {
    return "<rect x=\"" + Num(left) + "\" y=\"" + Num(ly - 6) + "\" width=\"24\" height=\"12\" fill=\"" + fill +
           "\" stroke=\"#999999\"/>";
  };
  const auto line = [&](const std::string& color, bool dashed) {
    return "<line x1=\"" + Num(left) + "\" y1=\"" + Num(ly) + "\" x2=\"" + Num(left + 24) + "\" y2=\"" + Num(ly) +
           "\" stroke=\"" + EscapeHtml(color) + "\" stroke-width=\"2\"" + (dashed ? " stroke-dasharray=\"6 3\"" : "") + "/>";
  };
  row("<rect x=\"" + Num(left) + "\" y=\"" + Num(ly - 6) + "\" width=\"12\" height=\"12\" fill=\"#e3f3e3\"/><rect x=\"" +
          Num(left + 12) + "\" y=\"" + Num(ly - 6) + "\" width=\"12\" height=\"12\" fill=\"#f9d9d9\"/>",
      "sign of the decay rate w: green w > 0, red w ≤ 0");
  out += "<text x=\"" + Num(left + 34) + "\" y=\"" + Num(ly + 2) + "\" font-size=\"11\" fill=\"#555555\">" +
         EscapeHtml(d.w_note) + "</text>\n";
  ly += 16;
  if (d.Lhat)
    row(patch("url(#" + id + "-hatch)"), "{L ≤ Lhat} hatched, boundary orange; Lhat = " + FormatApprox(*d.Lhat, 4) +
                                            " (L sampled at the nodes)");
  std::string lv;
  for (double c : d.levels) lv += (lv.empty() ? "" : ", ") + FormatApprox(c, 3);
  row(line("#7a8ca8", false), "level sets of L" + (lv.empty() ? std::string(" (none in view)") : " at " + lv));
  for (const PhaseBall& b : d.balls) {
    const bool drawn = std::isfinite(b.radius) && b.radius * b.radius > off2;
    row(line(b.color, b.dashed), b.name + " (radius " + FormatApprox(b.radius, 4) + ")" + (drawn ? "" : ": misses this slice"));
  }
  for (const PhaseBox& b : d.boxes) row(patch("#e9a9a9"), b.label + " (interval box, projected)");
  if (!d.trajectories.empty())
    row(line("#6a3d9a", false), std::to_string(d.trajectories.size()) +
                                    (d.trajectories.size() == 1 ? " trajectory" : " trajectories") + " (projected)");
  out += "</svg>\n";
  return out;
}

}  // namespace fbv::reports
