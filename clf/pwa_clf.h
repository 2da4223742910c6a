#pragma once
/// @file
/// Continuous piecewise-affine (PWA) CLFs on a triangulation (issue 6, item 4): the numerical
/// CLFs the seed names as satisfying its Assumption 2. L is given by its values at the vertices of
/// a triangulation of a convex domain in R^n (n = 2 or 3: the Delaunay triangulation of the
/// vertices, computed with CGAL inside pwa_clf.cc), and is affine on each simplex.
///
/// Data: the vertex coordinates and values are the doubles read from the file (nearest to the
/// decimals written); L is by definition the interpolant of these exact doubles. Every simplex
/// gradient is then a rational vector, enclosed rigorously by interval Gaussian elimination, so
///  - the Lipschitz constant of L is exactly the largest simplex gradient norm (enclosed);
///  - directional derivatives are exact per simplex: D_theta L(x) = min over the simplices
///    containing x of <g_sigma, theta> (L is piecewise affine, so its lower Dini derivative at x
///    is attained along the simplex that theta points into; the minimum is a lower bound);
///  - over a box, L ranges within the hull of the affine pieces of the simplices meeting the box,
///    each evaluated in interval arithmetic over the intersection of the box with the simplex's
///    bounding box (a superset of box ∩ simplex; the range of an affine function over a box is
///    attained at its vertices, so this is exact up to rounding for that superset).
///
/// Outside the triangulated domain L is undefined, and this class never makes a value up:
/// Eval returns NaN with no gradients, Enclose returns the whole real line and EncloseGradients a
/// single unbounded gradient box, so a box leaving the mesh can never be certified (the
/// containment test is exact: each box corner must lie in a simplex, by CGAL orientation
/// predicates; the domain of a Delaunay triangulation is convex, so the box then lies in it).
///
/// Mesh file format (text, '#' starts a comment, numbers are decimal literals with optional sign):
///
///     dimension 2
///     # x1  x2  L(x)
///     -1  -1  2
///      0   0  0
///     ...
///
/// Thread-safe for concurrent const calls.

#include <memory>
#include <string>
#include <vector>

#include "bounds/interval.h"
#include "bounds/problem.h"

namespace fbv::clf {

/// One simplex of the triangulation with its affine piece L(x) = value0 + <gradient, x - v0>.
struct PwaSimplex {
  std::vector<int> vertices;      ///< n + 1 vertex indices; v0 = vertices[0]
  bounds::IVec gradient;          ///< enclosure of the exact gradient of the affine piece
  bounds::Vec gradient_mid;       ///< its midpoint (double evaluation)
  bounds::Vec lower, upper;       ///< bounding box of the simplex
  bounds::Mat barycentric;        ///< inverse of [v1 - v0, ..., vn - v0] (double, for locating)
};

/// A continuous piecewise-affine function on a Delaunay triangulation.
class PwaClf {
 public:
  /// Triangulates `vertices` (Delaunay, CGAL) and interpolates `values`. Throws
  /// bounds::InputError (naming `source`) if n is not 2 or 3, the vertices do not span R^n, a
  /// point is repeated, or a value or coordinate is not finite.
  PwaClf(std::vector<bounds::Vec> vertices, std::vector<double> values, const std::string& source);
  /// Reads a mesh file (format in the file comment). Throws bounds::InputError with
  /// file:line:col for every defect.
  static PwaClf FromFile(const std::string& path);

  PwaClf(PwaClf&&) noexcept;
  PwaClf& operator=(PwaClf&&) noexcept;
  PwaClf(const PwaClf&) = delete;
  PwaClf& operator=(const PwaClf&) = delete;
  ~PwaClf();

  int dim() const;
  const std::vector<bounds::Vec>& vertices() const;
  const std::vector<double>& values() const;
  const std::vector<PwaSimplex>& simplices() const;

  /// Exact Lipschitz constant of L on its domain (Euclidean norm): max over simplices of
  /// |gradient|, enclosed.
  bounds::Interval LipschitzConstant() const;

  /// True if x lies in the triangulated domain (exact test).
  bool Contains(const bounds::Vec& x) const;
  /// True if the whole box lies in the triangulated domain (exact test of its corners against
  /// the hull; false for a box with a non-finite or NaN end).
  bool ContainsBox(const bounds::IVec& box) const;

  /// L(x) and the gradients of every simplex containing x (value NaN and no gradients outside
  /// the domain).
  bounds::ClfPoint Eval(const bounds::Vec& x) const;
  /// Rigorous enclosure of {L(x) : x in box}; the whole real line if the box leaves the domain.
  bounds::Interval Enclose(const bounds::IVec& box) const;
  /// Enclosures of the gradients of every simplex meeting the box (a superset); one unbounded
  /// box if the box leaves the domain.
  std::vector<bounds::IVec> EncloseGradients(const bounds::IVec& box) const;

  /// Indices of the simplices that may meet the box (a superset of those meeting it): bounding
  /// boxes overlap and no facet certainly separates the simplex from the box.
  std::vector<int> SimplicesMeeting(const bounds::IVec& box) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fbv::clf
