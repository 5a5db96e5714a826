#include "arms/planar_3r_vsa/rikc_roadmap.hpp"
#include "arms/planar_3r_vsa/surface_classes.hpp"
#include "io/config.hpp"
#include "core/stopwatch.hpp"
#include <chrono>
#include <cstdio>
#include <cstdlib>
using namespace bb;
int main(int argc, char** argv) {
  const auto c = io::load_config(argv[1]);
  const arms::RikcSelfMotionManifolds m(*c.chain);
  const auto v = arms::rikc_coregular_values(m, *c.task);
  feasible::BoundaryEdgeOptions eo; eo.planner = c.planner;
  auto t0 = std::chrono::steady_clock::now();
  const auto lim = arms::rikc_joint_limit_bifurcations(m, *c.task, v, eo);
  auto t1 = std::chrono::steady_clock::now();
  const auto r = arms::rikc_roadmap(m, *c.task, v, lim);
  auto t2 = std::chrono::steady_clock::now();
  std::printf("limits %.2fs roadmap %.2fs nodes %zu crossings %zu edges %zu corners %d\n", std::chrono::duration<double>(t1-t0).count(), std::chrono::duration<double>(t2-t1).count(), r.nodes.size(), r.crossings.size(), r.edges.size(), r.corners);
  std::printf("roadmap total %g %g cyclic %g %g\n", r.total_by_elbow[0], r.total_by_elbow[1], r.cyclic_by_elbow[0], r.cyclic_by_elbow[1]);
  for (auto& s : r.inconsistencies) std::printf("  ! %s\n", s.c_str());
  if (argc > 2) {
    arms::SurfaceClassOptions o; o.times = 401;
    const auto g = arms::surface_classes(m, *c.task, v, o);
    std::printf("grid    total %g %g cyclic %g %g\n", g.total_by_elbow[0], g.total_by_elbow[1], g.cyclic_by_elbow[0], g.cyclic_by_elbow[1]);
  }
  if (std::getenv("LIST")) {
    for (size_t i = 0; i < r.nodes.size(); ++i) { const auto& n = r.nodes[i]; if ((int)n.elbow != std::atoi(std::getenv("LIST"))) continue;
      std::printf("%-4s %-22s %-16s t %.9f  m %d -> %d  psi %.5f %.5f src %d ->", n.label.c_str(), arms::to_string(n.kind).c_str(), n.branch.c_str(), n.t, n.before.manifold, n.after.manifold, n.before.psi, n.after.psi, n.source);
      for (const auto& e : r.edges) if (e.from == (int)i) { std::printf(" %s", r.nodes[e.to].label.c_str()); for (int c : e.via) std::printf("(C%d)", c); }
      std::printf("\n"); }
    for (size_t i = 0; i < r.crossings.size(); ++i) { const auto& c = r.crossings[i]; std::printf("C%zu t %.9f elbow %d m %d -> %d\n", i, c.t, (int)c.elbow, c.before.manifold, c.after.manifold); }
  }
  if (std::getenv("DOT")) std::puts(arms::to_dot(r).c_str());
}
// dump
struct Dumper { };
