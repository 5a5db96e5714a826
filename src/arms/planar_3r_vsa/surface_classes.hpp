#pragma once
// The homotopy classes of the feasible RIKC solution surface of the 3R-VSA counted on a sampled
// grid: the independent check of the bb-roadmap's connectivity (Sec. 4.5). A joint path is a graph
// over t, so its class is the sequence of feasible self-motion paths it runs through, slice by
// slice; the classes are the directed paths through the graph of sampled feasible runs.
//
// The grid follows the surface's structure. Each open manifold is a strip between two alignment
// curves, sampled at its own times in its normalised coordinate sigma = (psi - psi_lower(t)) / (psi_upper(t) -
// psi_lower(t)) in (0, 1), uniformly in the middle and geometrically towards both ends, where the
// feasible set near a coregular value is a thin wedge sigma ~ u |t - t*| with its apex on the
// alignment (Fig. 4.5). The slices are uniform, geometric about each coregular value down to
// t* +- apex_min (finer than the wedge, so every wedge is resolved), and bisected wherever the runs
// of consecutive slices do not pair off one to one. Runs of feasible samples on one manifold join the
// runs of the next slice they overlap in sigma; between the two slices that bracket a coregular
// value only where the overlap holds a feasible sample at t* itself. Across an alignment a path
// passes only through the apex, along a branch of q(psi_c): the wedge psi - psi*(t) = u (t - t*)
// of the branch's middle joins the run it lies in before t* to the one after.
#include <array>
#include <vector>

#include "arms/planar_3r_vsa/rikc_coregular_values.hpp"

namespace bb::arms {

struct SurfaceClassOptions {
  int times = 501;             ///< uniform slices (features shorter than their spacing can be missed)
  int sigma_uniform = 400;     ///< uniform samples of sigma in [sigma_split, 1 - sigma_split]
  int sigma_per_decade = 24;   ///< geometric samples below sigma_split (and above 1 - sigma_split)
  double sigma_split = 0.02;
  double sigma_min = 1e-12;
  double apex_ratio = 1.5;     ///< ratio of the geometric slices about a coregular value
  double apex_min = 1e-8;      ///< the innermost slices t* +- apex_min
  /// Consecutive slices of a strip are bisected until their runs pair off one to one by overlap
  /// (each slice sampled about its neighbours' runs first), or until they are refine_min apart (a genuine event: a joint-limit
  /// bifurcation, a premature termination), at most max_slices per strip.
  double refine_min = 1e-9;
  long max_slices = 200000;
};

/// One crossing of a twist alignment through a branch of a coregular value's q(psi_c).
struct SurfaceCrossing {
  int coregular = 0;       ///< index into the coregular values
  bool upper = false;      ///< the branch psi_c > psi_c_singular (else below)
  double psi_c = 0.0;      ///< the middle of the branch's feasible part (in 1 / u)
  int from = -1, to = -1;  ///< runs of the slices before and after; -1 when not resolved
};

struct SurfaceClasses {
  int slices = 0, runs = 0;
  double total = 0.0;   ///< every route (free ends)
  double cyclic = 0.0;  ///< routes from a first-slice run back to the last-slice run on the same set
  std::array<double, 2> total_by_elbow{0.0, 0.0}, cyclic_by_elbow{0.0, 0.0};
  /// routes from each first-slice run (elbow, manifold, sigma range) to each last-slice run
  struct EndRun {
    Elbow elbow = Elbow::kUp;
    int manifold = 0;
    double sigma_lower = 0.0, sigma_upper = 0.0;
  };
  std::vector<EndRun> starts, ends;
  std::vector<std::vector<double>> routes;
  std::vector<SurfaceCrossing> crossings;
  /// Where the runs of a strip change (bisected down to refine_min, away from its coregular values):
  /// a split or merge (a joint-limit bifurcation), a birth or death (a premature termination).
  struct Event {
    double t = 0.0;
    Elbow elbow = Elbow::kUp;
    int manifold = 0;
    int runs_before = 0, runs_after = 0;
  };
  std::vector<Event> events;
  int unresolved = 0;        ///< crossings the grid does not resolve (sample finer)
  int refined_to_limit = 0;  ///< slice pairs bisected down to refine_min: the events of the surface
};

/// Throws bb::InvalidInput for options out of range, a coregular value at a task end, or a slice
/// outside the dexterous W-sheet (naming its time).
[[nodiscard]] SurfaceClasses surface_classes(const RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                                             const std::vector<RikcCoregularValue>& coregular,
                                             const SurfaceClassOptions& options = {});

}  // namespace bb::arms
