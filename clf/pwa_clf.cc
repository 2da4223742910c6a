#include "clf/pwa_clf.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "bounds/errors.h"
#include "clf/expression.h"
#include "clf/source_text.h"

namespace fbv::clf {

namespace {

using bounds::Interval;
using bounds::IVec;
using bounds::Vec;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Dt2 = CGAL::Delaunay_triangulation_2<
    K, CGAL::Triangulation_data_structure_2<CGAL::Triangulation_vertex_base_with_info_2<int, K>>>;
using Dt3 = CGAL::Delaunay_triangulation_3<
    K, CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_with_info_3<int, K>,
                                            CGAL::Delaunay_triangulation_cell_base_3<K>>>;

/// Orientation of p against the facet (2-D: the line through a, b; 3-D: the plane a, b, c);
/// exact (CGAL filtered predicates).
int Orient(const std::vector<Vec>& v, const int* facet, const Vec& p) {
  if (p.size() == 2) {
    const K::Point_2 a(v[facet[0]][0], v[facet[0]][1]), b(v[facet[1]][0], v[facet[1]][1]);
    return static_cast<int>(CGAL::orientation(a, b, K::Point_2(p[0], p[1])));
  }
  const K::Point_3 a(v[facet[0]][0], v[facet[0]][1], v[facet[0]][2]);
  const K::Point_3 b(v[facet[1]][0], v[facet[1]][1], v[facet[1]][2]);
  const K::Point_3 c(v[facet[2]][0], v[facet[2]][1], v[facet[2]][2]);
  return static_cast<int>(CGAL::orientation(a, b, c, K::Point_3(p[0], p[1], p[2])));
}

/// True if p lies in the closed simplex (exact): on the vertex's side of, or on, every facet.
bool InSimplex(const std::vector<Vec>& v, const std::vector<int>& simplex, const Vec& p) {
  const int n = static_cast<int>(p.size());
  int facet[3];
  for (int i = 0; i <= n; ++i) {
    int k = 0;
    for (int j = 0; j <= n; ++j)
      if (j != i) facet[k++] = simplex[j];
    const int side = Orient(v, facet, p);
    if (side != 0 && side != Orient(v, facet, v[simplex[i]])) return false;
  }
  return true;
}

/// Solves A g = b in interval arithmetic (Gaussian elimination, pivots chosen by midpoint
/// magnitude). Returns false if a pivot may be zero.
bool IntervalSolve(bounds::IMat A, IVec b, IVec* g) {
  const int n = static_cast<int>(A.rows());
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (std::abs(bounds::Mid(A(i, k))) > std::abs(bounds::Mid(A(p, k)))) p = i;
    if (p != k) {
      A.row(k).swap(A.row(p));
      std::swap(b[k], b[p]);
    }
    if (boost::numeric::zero_in(A(k, k)) || bounds::IsEmpty(A(k, k))) return false;
    for (int i = k + 1; i < n; ++i) {
      const Interval f = A(i, k) / A(k, k);
      for (int j = k; j < n; ++j) A(i, j) -= f * A(k, j);
      b[i] -= f * b[k];
    }
  }
  g->resize(n);
  for (int k = n - 1; k >= 0; --k) {
    Interval s = b[k];
    for (int j = k + 1; j < n; ++j) s -= A(k, j) * (*g)[j];
    (*g)[k] = s / A(k, k);
  }
  return true;
}

/// Enclosure of the orientation determinant of (facet, x) over the box X: 2-D
/// (b - a) x (X - a), 3-D det[b - a, c - a, X - a]. Its sign tells the side of the facet.
/// @pre an UpwardScope is alive (FastInterval).
bounds::FastInterval FacetSide(const std::vector<Vec>& v, const int* facet, const IVec& X) {
  using FI = bounds::FastInterval;
  const Vec& a = v[facet[0]];
  const auto d = [&](int k, int j) { return FI(v[facet[k]][j]) - FI(a[j]); };
  const auto x = [&](int j) { return bounds::ToFast(X[j]) - FI(a[j]); };
  if (X.size() == 2) return d(1, 0) * x(1) - d(1, 1) * x(0);
  return d(1, 0) * (d(2, 1) * x(2) - d(2, 2) * x(1)) - d(1, 1) * (d(2, 0) * x(2) - d(2, 2) * x(0)) +
         d(1, 2) * (d(2, 0) * x(1) - d(2, 1) * x(0));
}

/// True if the box certainly misses the simplex: for some facet, the box lies strictly on the
/// other side from the opposite vertex (exact orientation of the vertex, interval orientation
/// determinant of the box). @pre an UpwardScope is alive.
bool CertainlyMisses(const std::vector<Vec>& v, const std::vector<int>& simplex, const IVec& X) {
  const int n = static_cast<int>(X.size());
  int facet[3];
  for (int i = 0; i <= n; ++i) {
    int k = 0;
    for (int j = 0; j <= n; ++j)
      if (j != i) facet[k++] = simplex[j];
    const int inside = Orient(v, facet, v[simplex[i]]);
    const bounds::FastInterval box = FacetSide(v, facet, X);
    if ((inside > 0 && box.upper() < 0.0) || (inside < 0 && box.lower() > 0.0)) return true;
  }
  return false;
}

[[noreturn]] void Fail(const std::string& file, int line, int col, const std::string& m) {
  throw bounds::InputError(file, line, col, m);
}

}  // namespace

struct PwaClf::Impl {
  int n = 0;
  std::vector<Vec> vertices;
  std::vector<double> values;
  std::vector<PwaSimplex> simplices;
  // Uniform grid of simplex bounding boxes (cells_per_dim^n cells).
  Vec grid_lo, grid_h;
  int cells_per_dim = 1;
  std::vector<std::vector<int>> cells;

  int CellCoord(int d, double c) const {
    const double t = std::floor((c - grid_lo[d]) / grid_h[d]);
    if (!(t >= 0.0)) return 0;
    return t >= cells_per_dim - 1 ? cells_per_dim - 1 : static_cast<int>(t);
  }
  template <typename Fn>
  void ForCells(const Vec& lo, const Vec& hi, Fn fn) const {
    std::vector<int> a(n), b(n), idx(n);
    for (int d = 0; d < n; ++d) {
      a[d] = CellCoord(d, lo[d]);
      b[d] = CellCoord(d, hi[d]);
      idx[d] = a[d];
    }
    while (true) {
      int flat = 0;
      for (int d = n - 1; d >= 0; --d) flat = flat * cells_per_dim + idx[d];
      fn(flat);
      int d = 0;
      while (d < n && ++idx[d] > b[d]) idx[d] = a[d], ++d;
      if (d == n) break;
    }
  }
  /// Smallest barycentric coordinate of x in simplex s (double).
  double MinBarycentric(const PwaSimplex& s, const Vec& x) const {
    const Vec lam = s.barycentric * (x - vertices[s.vertices[0]]);
    return std::min(1.0 - lam.sum(), lam.minCoeff());
  }
};

PwaClf::PwaClf(std::vector<Vec> vertices, std::vector<double> values, const std::string& source)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (vertices.empty()) Fail(source, 0, 0, "piecewise-affine CLF: no vertices");
  m.n = static_cast<int>(vertices[0].size());
  const int n = m.n;
  if (n != 2 && n != 3)
    Fail(source, 0, 0, "piecewise-affine CLF: dimension " + std::to_string(n) + " is not supported (2 or 3)");
  if (values.size() != vertices.size()) Fail(source, 0, 0, "piecewise-affine CLF: one value per vertex expected");
  std::map<std::vector<double>, int> seen;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (vertices[i].size() != n) Fail(source, 0, 0, "piecewise-affine CLF: vertex " + std::to_string(i) + " has the wrong dimension");
    if (!vertices[i].allFinite() || !std::isfinite(values[i]))
      Fail(source, 0, 0, "piecewise-affine CLF: vertex " + std::to_string(i) + " is not finite");
    const std::vector<double> key(vertices[i].data(), vertices[i].data() + n);
    if (!seen.emplace(key, static_cast<int>(i)).second)
      Fail(source, 0, 0, "piecewise-affine CLF: vertex " + std::to_string(i) + " repeats vertex " +
                             std::to_string(seen[key]));
  }
  m.vertices = std::move(vertices);
  m.values = std::move(values);

  std::vector<std::vector<int>> cells;
  if (n == 2) {
    std::vector<std::pair<K::Point_2, int>> pts;
    for (std::size_t i = 0; i < m.vertices.size(); ++i)
      pts.emplace_back(K::Point_2(m.vertices[i][0], m.vertices[i][1]), static_cast<int>(i));
    Dt2 dt(pts.begin(), pts.end());
    if (dt.dimension() != 2) Fail(source, 0, 0, "piecewise-affine CLF: the vertices do not span R^2");
    for (const auto f : dt.finite_face_handles())
      cells.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  } else {
    std::vector<std::pair<K::Point_3, int>> pts;
    for (std::size_t i = 0; i < m.vertices.size(); ++i)
      pts.emplace_back(K::Point_3(m.vertices[i][0], m.vertices[i][1], m.vertices[i][2]), static_cast<int>(i));
    Dt3 dt(pts.begin(), pts.end());
    if (dt.dimension() != 3) Fail(source, 0, 0, "piecewise-affine CLF: the vertices do not span R^3");
    for (const auto c : dt.finite_cell_handles())
      cells.push_back({c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()});
  }
  std::sort(cells.begin(), cells.end());

  for (const std::vector<int>& cell : cells) {
    PwaSimplex s;
    s.vertices = cell;
    const Vec& v0 = m.vertices[cell[0]];
    bounds::IMat A(n, n);
    IVec b(n);
    Eigen::MatrixXd D(n, n);
    for (int k = 0; k < n; ++k) {
      const Vec& vk = m.vertices[cell[k + 1]];
      for (int j = 0; j < n; ++j) {
        A(k, j) = Interval(vk[j]) - Interval(v0[j]);
        D(j, k) = vk[j] - v0[j];
      }
      b[k] = Interval(m.values[cell[k + 1]]) - Interval(m.values[cell[0]]);
    }
    bool ok = IntervalSolve(A, b, &s.gradient);
    for (int j = 0; ok && j < n; ++j) ok = bounds::IsFinite(s.gradient[j]);
    if (!ok)
      Fail(source, 0, 0, "piecewise-affine CLF: a simplex is too flat to interpolate on (vertex " +
                             std::to_string(cell[0]) + ")");
    s.gradient_mid.resize(n);
    for (int j = 0; j < n; ++j) s.gradient_mid[j] = bounds::Mid(s.gradient[j]);
    s.barycentric = D.fullPivLu().inverse();
    s.lower = s.upper = v0;
    for (int k : cell) {
      s.lower = s.lower.cwiseMin(m.vertices[k]);
      s.upper = s.upper.cwiseMax(m.vertices[k]);
    }
    m.simplices.push_back(std::move(s));
  }

  Vec lo = m.vertices[0], hi = m.vertices[0];
  for (const Vec& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  m.cells_per_dim = std::max(1, static_cast<int>(std::ceil(std::pow(static_cast<double>(m.simplices.size()), 1.0 / n))));
  m.grid_lo = lo;
  m.grid_h = ((hi - lo) / m.cells_per_dim).cwiseMax(Vec::Constant(n, 1e-300));
  int total = 1;
  for (int d = 0; d < n; ++d) total *= m.cells_per_dim;
  m.cells.assign(static_cast<std::size_t>(total), {});
  for (std::size_t k = 0; k < m.simplices.size(); ++k)
    m.ForCells(m.simplices[k].lower, m.simplices[k].upper,
               [&](int flat) { m.cells[flat].push_back(static_cast<int>(k)); });
}

PwaClf::PwaClf(PwaClf&&) noexcept = default;
PwaClf& PwaClf::operator=(PwaClf&&) noexcept = default;
PwaClf::~PwaClf() = default;

int PwaClf::dim() const { return impl_->n; }
const std::vector<Vec>& PwaClf::vertices() const { return impl_->vertices; }
const std::vector<double>& PwaClf::values() const { return impl_->values; }
const std::vector<PwaSimplex>& PwaClf::simplices() const { return impl_->simplices; }

Interval PwaClf::LipschitzConstant() const {
  double lo = 0.0, hi = 0.0;
  for (const PwaSimplex& s : impl_->simplices) {
    Interval sq(0.0);
    for (int j = 0; j < s.gradient.size(); ++j) sq += bounds::Square(s.gradient[j]);
    const Interval norm = sqrt(sq);
    lo = std::max(lo, norm.lower());
    hi = std::max(hi, norm.upper());
  }
  return Interval(lo, hi);
}

bool PwaClf::Contains(const Vec& x) const {
  const Impl& m = *impl_;
  if (x.size() != m.n || !x.allFinite()) return false;
  // The domain is the union of the simplices; the grid cell of x lists every simplex whose
  // bounding box contains x (a point outside the grid is clamped to a boundary cell).
  bool found = false;
  m.ForCells(x, x, [&](int flat) {
    for (int k : m.cells[flat]) {
      if (found) return;
      found = InSimplex(m.vertices, m.simplices[k].vertices, x);
    }
  });
  return found;
}

bool PwaClf::ContainsBox(const IVec& box) const {
  const int n = impl_->n;
  if (box.size() != n) return false;
  for (int j = 0; j < n; ++j)
    if (!bounds::IsFinite(box[j])) return false;
  Vec corner(n);
  for (int mask = 0; mask < (1 << n); ++mask) {
    for (int j = 0; j < n; ++j) corner[j] = (mask >> j) & 1 ? box[j].upper() : box[j].lower();
    if (!Contains(corner)) return false;
  }
  return true;
}

std::vector<int> PwaClf::SimplicesMeeting(const IVec& box) const {
  const Impl& m = *impl_;
  Vec lo(m.n), hi(m.n);
  for (int j = 0; j < m.n; ++j) {
    lo[j] = box[j].lower();
    hi[j] = box[j].upper();
  }
  std::vector<int> out;
  m.ForCells(lo, hi, [&](int flat) {
    for (int k : m.cells[flat]) {
      const PwaSimplex& s = m.simplices[k];
      bool meets = true;
      for (int j = 0; j < m.n && meets; ++j) meets = s.lower[j] <= hi[j] && lo[j] <= s.upper[j];
      if (meets) out.push_back(k);
    }
  });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  bounds::UpwardScope upward;
  out.erase(std::remove_if(out.begin(), out.end(),
                           [&](int k) {
                             const PwaSimplex& s = m.simplices[k];
                             bool inside = true;  // bounding box inside the box: it meets it
                             for (int j = 0; j < m.n && inside; ++j) inside = lo[j] <= s.lower[j] && s.upper[j] <= hi[j];
                             return !inside && CertainlyMisses(m.vertices, s.vertices, box);
                           }),
            out.end());
  return out;
}

bounds::ClfPoint PwaClf::Eval(const Vec& x) const {
  const Impl& m = *impl_;
  bounds::ClfPoint r;
  if (!Contains(x)) {
    r.value = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  constexpr double kTol = 1e-12;
  int best = -1;
  double best_bary = -std::numeric_limits<double>::infinity();
  m.ForCells(x, x, [&](int flat) {
    for (int k : m.cells[flat]) {
      const PwaSimplex& s = m.simplices[k];
      const double b = m.MinBarycentric(s, x);
      if (b > best_bary) best_bary = b, best = k;
      if (b >= -kTol) {
        const bool dup = std::any_of(r.active_gradients.begin(), r.active_gradients.end(),
                                     [&](const Vec& g) { return g == s.gradient_mid; });
        if (!dup) r.active_gradients.push_back(s.gradient_mid);
      }
    }
  });
  if (best < 0) {
    r.value = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  const PwaSimplex& s = m.simplices[best];
  const int v0 = s.vertices[0];
  r.value = m.values[v0] + s.gradient_mid.dot(x - m.vertices[v0]);
  if (r.active_gradients.empty()) r.active_gradients.push_back(s.gradient_mid);
  return r;
}

Interval PwaClf::Enclose(const IVec& box) const {
  const Impl& m = *impl_;
  if (!ContainsBox(box)) return Interval::whole();
  const std::vector<int> meeting = SimplicesMeeting(box);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  bounds::UpwardScope upward;
  for (int k : meeting) {
    const PwaSimplex& s = m.simplices[k];
    const int v0 = s.vertices[0];
    bounds::FastInterval v(m.values[v0]);
    // The piece over box ∩ bbox(simplex), a superset of box ∩ simplex (sound, and tight when the
    // simplices are small against the box).
    for (int j = 0; j < m.n; ++j) {
      const bounds::FastInterval xj(std::max(box[j].lower(), s.lower[j]), std::min(box[j].upper(), s.upper[j]));
      v += bounds::ToFast(s.gradient[j]) * (xj - bounds::FastInterval(m.vertices[v0][j]));
    }
    if (!bounds::IsFinite(bounds::ToInterval(v))) return Interval::whole();
    lo = std::min(lo, v.lower());
    hi = std::max(hi, v.upper());
  }
  if (!(lo <= hi)) return Interval::whole();
  return Interval(lo, hi);
}

std::vector<IVec> PwaClf::EncloseGradients(const IVec& box) const {
  const Impl& m = *impl_;
  if (!ContainsBox(box)) return {IVec::Constant(m.n, Interval::whole())};
  std::vector<IVec> out;
  for (int k : SimplicesMeeting(box)) {
    const IVec& g = m.simplices[k].gradient;
    const bool dup = std::any_of(out.begin(), out.end(), [&](const IVec& h) {
      for (int j = 0; j < m.n; ++j)
        if (h[j].lower() != g[j].lower() || h[j].upper() != g[j].upper()) return false;
      return true;
    });
    if (!dup) out.push_back(g);
  }
  if (out.empty()) return {IVec::Constant(m.n, Interval::whole())};
  return out;
}

PwaClf PwaClf::FromFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) Fail(path, 0, 0, "cannot open the piecewise-affine mesh file");
  std::stringstream text;
  text << file.rdbuf();
  CheckUtf8(text.str(), path);
  std::istringstream in(text.str());
  std::string line;
  int lineno = 0, n = 0;
  std::vector<Vec> vertices;
  std::vector<double> values;
  std::map<std::vector<double>, int> first_line;
  while (std::getline(in, line)) {
    ++lineno;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::vector<std::pair<std::string, int>> fields;  // text, 1-based column
    for (std::size_t i = 0; i < line.size();) {
      if (line[i] == ' ' || line[i] == '\t' || line[i] == '\r' || line[i] == ',') {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r' && line[j] != ',') ++j;
      fields.emplace_back(line.substr(i, j - i), static_cast<int>(i) + 1);
      i = j;
    }
    if (fields.empty()) continue;
    if (n == 0) {
      if (fields[0].first != "dimension" || fields.size() != 2)
        Fail(path, lineno, fields[0].second, "expected 'dimension N' as the first line of the mesh");
      const std::string& d = fields[1].first;
      if (d != "2" && d != "3")
        Fail(path, lineno, fields[1].second, "dimension must be 2 or 3, got '" + d + "'");
      n = d[0] - '0';
      continue;
    }
    if (static_cast<int>(fields.size()) != n + 1)
      Fail(path, lineno, fields[0].second, "expected " + std::to_string(n) + " coordinates and a value, got " +
                                               std::to_string(fields.size()) + " numbers");
    Vec v(n);
    double value = 0.0;
    for (int k = 0; k <= n; ++k) {
      std::string t = fields[k].first;
      double sign = 1.0;
      if (!t.empty() && (t[0] == '-' || t[0] == '+')) {
        sign = t[0] == '-' ? -1.0 : 1.0;
        t.erase(0, 1);
      }
      Constant c;
      if (!ParseDecimal(t, &c))
        Fail(path, lineno, fields[k].second, "'" + fields[k].first + "' is not a finite decimal number");
      (k < n ? v[k] : value) = sign * c.nearest;
    }
    const std::vector<double> key(v.data(), v.data() + n);
    if (const auto [it, fresh] = first_line.emplace(key, lineno); !fresh)
      Fail(path, lineno, fields[0].second, "vertex repeats the vertex of line " + std::to_string(it->second));
    vertices.push_back(v);
    values.push_back(value);
  }
  if (n == 0) Fail(path, 0, 0, "empty mesh file (expected 'dimension N' and vertex lines)");
  if (static_cast<int>(vertices.size()) < n + 1)
    Fail(path, lineno, 0, "a mesh in dimension " + std::to_string(n) + " needs at least " + std::to_string(n + 1) + " vertices");
  return PwaClf(std::move(vertices), std::move(values), path);
}

}  // namespace fbv::clf
