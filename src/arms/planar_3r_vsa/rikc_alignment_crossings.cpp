#include "arms/planar_3r_vsa/rikc_alignment_crossings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bb::arms {

RikcAlignmentCrossings rikc_alignment_crossings(const RikcSelfMotionManifolds& manifolds, const rikc::TaskManipulationPath& task,
                                                const std::vector<RikcCoregularValue>& coregular, double tau) {
  RikcAlignmentCrossings out;
  const auto& chain = manifolds.chain();
  for (size_t c = 0; c < coregular.size(); ++c) {
    const auto& v = coregular[c];
    if (v.tangency) continue;
    const int ck = 3 + v.independent;
    if (v.independent_compliance < chain.lower_limit(ck) || v.independent_compliance > chain.upper_limit(ck)) continue;
    if (!(v.psi_c_min < v.psi_c_max)) continue;  // q(psi_c) nowhere feasible
    if (!v.singularity_located) {  // its branches and their directions are unknown
      ++out.unresolved;
      continue;
    }
    TaskVector x;
    task.evaluate(v.t + tau, x);
    const Vector2 p(x[0], x[1]);
    JointVector q1;
    if (!manifolds.configuration(x, v.elbow, manifolds.alignment_configuration(p, v.elbow, v.alignment).sum() + tau, q1)) {
      ++out.unresolved;
      continue;
    }
    // q_ci at u = 1 is a + b: b, with q_ci -> psi_c q_cc as u -> infinity
    const double b = q1[3 + v.aligned_i] - v.psi_c_singular * v.combined_compliance;
    for (const bool upper : {true, false}) {
      const double lo = upper ? std::max(v.psi_c_min, v.psi_c_singular) : v.psi_c_min;
      const double hi = upper ? v.psi_c_max : std::min(v.psi_c_max, v.psi_c_singular);
      if (!(lo < hi)) continue;
      RikcCrossingBranch br;
      br.value = static_cast<int>(c);
      br.upper = upper;
      br.psi_c_lower = lo;
      br.psi_c_upper = hi;
      br.psi_c = 0.5 * (lo + hi);
      const double dl = std::abs(lo - v.psi_c_singular), dh = std::abs(hi - v.psi_c_singular);
      br.ratio = std::min(dl, dh) > 0.0 ? std::max(dl, dh) / std::min(dl, dh) : std::numeric_limits<double>::infinity();
      br.u = b / (v.combined_compliance * (br.psi_c - v.psi_c_singular));
      const double u_lo = dh > 0.0 ? b / (v.combined_compliance * (hi - v.psi_c_singular)) : 0.0;
      const double u_hi = dl > 0.0 ? b / (v.combined_compliance * (lo - v.psi_c_singular)) : 0.0;
      const bool rising = br.u > 0.0;  // below before t*, above after
      br.u_near = std::min(std::abs(u_lo), std::abs(u_hi)) * (rising ? 1 : -1);
      br.u_far = std::max(std::abs(u_lo), std::abs(u_hi)) * (rising ? 1 : -1);
      br.from = rising ? v.manifold_below : v.manifold_above;
      br.to = rising ? v.manifold_above : v.manifold_below;
      br.at_singularity = v.feasible && (dl == 0.0 || dh == 0.0);
      out.branches.push_back(br);
    }
  }
  return out;
}

}  // namespace bb::arms
