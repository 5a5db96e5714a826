#include "rikc/task_space.hpp"

#include <cmath>
#include <numbers>

namespace bb::rikc {

std::string TaskSpace::coordinate_name(int i) const {
  const int mp = kinematic_dim();
  if (i < mp) return i == 0 ? "x" : i == 1 ? "y" : "psi";
  int k = mp;
  for (int r = 0; r < mp; ++r)
    for (int c = r; c < mp; ++c, ++k)
      if (k == i) return "C" + std::to_string(r + 1) + std::to_string(c + 1);
  return "?";
}

std::string TaskSpace::name() const {
  return kind == TaskKind::kParticlePlanar ? "particle_planar" : "general_planar";
}

void task_difference(const TaskSpace& space, const TaskVector& a, const TaskVector& b, TaskVector& out) {
  out = a - b;
  const int io = space.orientation_index();
  if (io >= 0) out[io] = wrap_angle(out[io]);
}

}  // namespace bb::rikc
