#pragma once
/// @file
/// The phase-plane picture of a result (issue 13, item 3): a 2-D slice through the state space,
/// coordinates (x_i, x_j) with the others fixed (for n = 2 the whole plane), showing
///  - level sets of the CLF L, with the sublevel set {L <= Lhat} hatched;
///  - the sign map of the decay rate w(x) = -min over u in U of D_{f(x,u)} L(x), SAMPLED in double
///    at the grid nodes (labelled as sampled: it is not a certificate);
///  - the balls B_s, B_S, B_Rc (their intersections with the slice plane) as circles;
///  - a counterexample as its interval box (projected onto the two coordinates);
///  - trajectories given as input (e.g. of a simulation), projected.
///
/// Two steps, so that a saved result can be rendered without the problem: SamplePhasePlane
/// evaluates L and w on a grid (where the problem is at hand: the main job, simulate), the data go
/// into the result document as `phase_plane` (PhasePlaneToJson), and RenderSvgPhase draws them
/// (from PhasePlaneFromJson in the report). Deterministic for given data.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bounds/certify.h"
#include "bounds/problem.h"

namespace fbv::reports {

/// A ball {|x| <= radius} to draw.
struct PhaseBall {
  std::string name;  ///< "B_s", "B_S", "B_Rc"
  double radius = 0.0;
  std::string color = "#333333";
  bool dashed = false;
};

/// An interval box in the full state space (e.g. a counterexample's enclosure).
struct PhaseBox {
  std::string label;
  std::vector<double> lo, hi;  ///< n ends each
};

/// A trajectory in the full state space.
struct PhaseTrajectory {
  std::string label;
  std::vector<std::vector<double>> points;  ///< each of size n
};

/// The sampled slice and what is drawn on it.
struct PhasePlaneData {
  std::string id = "phase-plane";       ///< id of the <svg>
  std::string title = "Phase plane";
  int i = 0, j = 1;                     ///< the plotted coordinates
  std::vector<std::string> names;       ///< state names (n), for the axis labels
  std::vector<double> fixed;            ///< the slice point: x_k = fixed[k] for k != i, j (n values)
  double x_min = -1, x_max = 1, y_min = -1, y_max = 1;
  int nx = 0, ny = 0;                   ///< grid nodes per axis
  std::vector<double> L;                ///< L at node (a, b) at [b * nx + a]; NaN: undefined
  std::vector<double> w;                ///< sampled decay rate, same layout; NaN: not sampled
  std::optional<double> Lhat;           ///< the sublevel set to hatch
  std::vector<double> levels;           ///< level sets to draw (Lhat among them when set)
  std::vector<PhaseBall> balls;
  std::vector<PhaseBox> boxes;
  std::vector<PhaseTrajectory> trajectories;
  std::string w_note = "w sampled in double at the grid nodes, u at the corners and centre of U: not certified";
};

/// What to sample.
struct PhaseSliceRequest {
  int i = 0, j = 1;
  std::vector<double> fixed;            ///< n values; empty: the origin
  double half_width = 0.0;              ///< the square [-h, h]^2 around the slice point; 0: 1.15 x the largest ball (or S)
  int grid = 41;                        ///< nodes per axis (>= 3)
  std::optional<double> Lhat;
  std::vector<PhaseBall> balls;
  std::vector<PhaseBox> boxes;
  std::vector<PhaseTrajectory> trajectories;
  std::string id = "phase-plane";
  std::string title;                    ///< default: "Phase plane (x_i, x_j)" with the slice point
  std::vector<std::string> names;       ///< default: x1 ... xn
};

/// Samples L (double) and w (the minimum over the corners of U and its centre of the lower Dini
/// derivative min over the active gradients, double) on the grid. Throws std::invalid_argument
/// for coordinates out of range or i == j.
PhasePlaneData SamplePhasePlane(const bounds::Problem& problem, const PhaseSliceRequest& request);

/// The request for the main job's result: coordinates (x1, x2), the other coordinates fixed at
/// the counterexample's (0 without one), Lhat (upper end), the balls B_s (lower end of s), B_S
/// (upper end of S) and B_Rc, and the counterexample as a box. The view is the square around the
/// slice point that holds B_Rc (or B_S), enlarged to hold the counterexample.
/// @pre result.n >= 2 (a 1-D problem has no phase plane: skip the picture).
PhaseSliceRequest PhaseRequestFor(const bounds::CertifyResult& result);

/// The data as a JSON object (NaN as null) and back; PhasePlaneFromJson ignores what it does not
/// know and returns nullopt when the grid is missing or inconsistent.
nlohmann::json PhasePlaneToJson(const PhasePlaneData& data);
std::optional<PhasePlaneData> PhasePlaneFromJson(const nlohmann::json& value);

/// The <svg> element (well-formed XML, strings escaped).
std::string RenderSvgPhase(const PhasePlaneData& data);

}  // namespace fbv::reports
