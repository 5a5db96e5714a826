#include "sweep/task_family.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/error.hpp"
#include "io/config.hpp"

namespace bb::sweep {
namespace {

// splitmix64: a fixed, portable sequence (std::uniform_real_distribution is not specified bit for
// bit, so a task family would differ between standard libraries)
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform(double a, double b) { return a + (b - a) * static_cast<double>(next() >> 11) * 0x1.0p-53; }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }

 private:
  std::uint64_t state_;
};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

GeneratedTask draw(Random& rng, const TaskFamilySpec& spec, int K, int n) {
  constexpr double kPi = std::numbers::pi;
  double angle = rng.uniform(0.0, 2.0 * kPi);
  std::vector<std::pair<double, double>> points;
  for (int i = 0; i <= K; ++i) {
    const double r = i % 2 == 0 ? rng.uniform(0.52, 0.66) : rng.uniform(0.37, 0.42);
    points.emplace_back(r * std::cos(angle), r * std::sin(angle));
    angle += rng.uniform(18.0, 32.0) * kPi / 180.0;
  }
  if (spec.dwell && K >= 4) {  // an outer waypoint, not at either end (an inner one overshoots below d2)
    const int i = 2 * (1 + rng.below(K / 2 - 1));
    points.insert(points.begin() + i, points[static_cast<size_t>(i)]);
  }
  GeneratedTask t;
  t.crossings = K;
  t.index = n;
  t.name = "ch3_crossings_K" + std::to_string(K) + (spec.dwell ? "_dwell" : "") + (spec.ends == "fixed" ? "_fixed" : "") + "_s" +
           std::to_string(spec.seed) + "_" + std::to_string(n);
  std::string waypoints;
  for (const auto& [x, y] : points) waypoints += (waypoints.empty() ? "[" : ", [") + number(x) + ", " + number(y) + "]";
  t.yaml = "name: " + t.name + "\ndescription: >\n  A random " + std::to_string(K) +
           "-crossing spline of the Ch. 3 arm (sweep task family ch3_crossings, seed " + std::to_string(spec.seed) + ", task " +
           std::to_string(n) + (spec.dwell ? ", with a dwell" : "") +
           ").\nrobot:\n  links: [0.4, 1/3, 4/15]\n  transmission_ratios: [1, 0.6, 4/15]\n"
           "task:\n  space: particle_planar\n  motion:\n    type: spline\n    waypoints: [" +
           waypoints + "]\nstart:\n  angles: [0.0, 1.0, 1.0]\n  projection_tolerance: 10\n";
  if (spec.ends == "fixed") t.yaml += "end:\n  angles: [1.2, 1.5, 1.5]\n  projection_tolerance: 10\ndeform:\n  boundary: fixed\n";
  t.yaml += "planner:\n  criterion: actuator\n";
  return t;
}

// The task as the toolkit reads it: its distance from the base crosses d3 = 7/15 exactly K times,
// each crossing transversal (every extremum of the distance at least kMargin from d3), and stays
// within (d2, reach) = (1/3, 1) by kMargin: the spline's overshoot between waypoints can leave the
// W-sheets the family is meant for (a K = 16 draw dipped below d2 into W-sheet 2).
bool has_structure(const GeneratedTask& t, int K) {
  constexpr double kD3 = 7.0 / 15.0, kD2 = 1.0 / 3.0, kReach = 1.0, kMargin = 0.01;
  constexpr int kSamples = 4000;
  const io::Config config = io::parse_config(YAML::Load(t.yaml), t.name);
  TaskVector x;
  int crossings = 0;
  double previous = 0.0, before = 0.0;
  for (int i = 0; i <= kSamples; ++i) {
    config.task->evaluate(static_cast<double>(i) / kSamples, x);
    const double r = std::hypot(x[0], x[1]);
    if (r < kD2 + kMargin || r > kReach - kMargin) return false;
    if (i > 0 && (r - kD3) * (previous - kD3) < 0.0) ++crossings;
    if (i > 1 && (previous - before) * (r - previous) <= 0.0 && std::abs(previous - kD3) < kMargin) return false;  // near-tangent
    before = previous;
    previous = r;
  }
  return crossings == K;
}

}  // namespace

void validate(const TaskFamilySpec& spec) {
  if (spec.family != "ch3_crossings")
    throw InvalidInput("tasks.family: '" + spec.family + "' is not a task family (known: ch3_crossings)");
  if (spec.crossings.empty()) throw InvalidInput("tasks.crossings: expected a list of crossing counts");
  for (int k : spec.crossings)
    if (k < 2 || k > 48) throw InvalidInput("tasks.crossings: " + std::to_string(k) + " is outside [2, 48]");
  if (spec.count < 1 || spec.count > 10000) throw InvalidInput("tasks.count: expected 1 to 10000 tasks per crossing count");
  if (spec.ends != "free" && spec.ends != "fixed")
    throw InvalidInput("tasks.ends: '" + spec.ends + "' is not free or fixed (periodic splines are not available yet)");
}

std::vector<GeneratedTask> generate_tasks(const TaskFamilySpec& spec) {
  validate(spec);
  std::vector<GeneratedTask> out;
  for (int K : spec.crossings) {
    // one generator per K, so that adding a crossing count does not change the other tasks
    Random rng(spec.seed * 1000003ULL + static_cast<std::uint64_t>(K));
    for (int n = 0; n < spec.count; ++n) {
      GeneratedTask t;
      int attempt = 0;
      for (;; ++attempt) {  // draw again until the spline has the crossing structure asked for
        if (attempt == 200)
          throw InvalidInput("tasks: no " + std::to_string(K) + "-crossing spline within the band found in 200 draws (seed " +
                             std::to_string(spec.seed) + ")");
        t = draw(rng, spec, K, n);
        if (has_structure(t, K)) break;
      }
      out.push_back(std::move(t));
    }
  }
  return out;
}

}  // namespace bb::sweep
