#include "sweep/task_family.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <cstdio>
#include <numbers>

#include "core/error.hpp"
#include "instant/start_projection.hpp"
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

std::string waypoint_list(const std::vector<std::pair<double, double>>& points) {
  std::string out;
  for (const auto& [x, y] : points) out += (out.empty() ? "[" : ", [") + number(x) + ", " + number(y) + "]";
  return out;
}

constexpr double kPi = std::numbers::pi;

double outer_radius(Random& rng) { return rng.uniform(0.52, 0.66); }
double inner_radius(Random& rng) { return rng.uniform(0.37, 0.42); }

GeneratedTask draw_crossings(Random& rng, const TaskFamilySpec& spec, int K, int n) {
  const bool periodic = spec.ends == "periodic";
  std::vector<std::pair<double, double>> points;
  double angle = rng.uniform(0.0, 2.0 * kPi);
  if (periodic) {  // once around the base, in K runs alternately outside and inside d3
    const int m = std::max(K, 8);
    const double step = 2.0 * kPi / m;
    for (int i = 0; i < m; ++i) {
      const int run = i * K / m;  // 0 .. K - 1, each run at least one waypoint
      const double r = run % 2 == 0 ? outer_radius(rng) : inner_radius(rng);
      const double a = angle + step * (i + rng.uniform(-0.2, 0.2));
      points.emplace_back(r * std::cos(a), r * std::sin(a));
    }
  } else {
    for (int i = 0; i <= K; ++i) {
      const double r = i % 2 == 0 ? outer_radius(rng) : inner_radius(rng);
      points.emplace_back(r * std::cos(angle), r * std::sin(angle));
      angle += rng.uniform(18.0, 32.0) * kPi / 180.0;
    }
  }
  if (spec.dwell && K >= 4) {  // an outer waypoint, not at either end (an inner one overshoots below d2)
    if (periodic) {
      const int m = static_cast<int>(points.size());
      int i = 1 + rng.below(m - 1);
      while ((i * K / m) % 2 != 0) i = 1 + (i % (m - 1));  // an outer run's waypoint
      points.insert(points.begin() + i, points[static_cast<size_t>(i)]);
    } else {
      const int i = 2 * (1 + rng.below(K / 2 - 1));
      points.insert(points.begin() + i, points[static_cast<size_t>(i)]);
    }
  }
  if (periodic) points.push_back(points.front());  // closed: the periodic spline's last waypoint is its first
  GeneratedTask t;
  t.crossings = K;
  t.index = n;
  t.name = "ch3_crossings_K" + std::to_string(K) + (spec.dwell ? "_dwell" : "") + (spec.ends != "free" ? "_" + spec.ends : "") +
           "_s" + std::to_string(spec.seed) + "_" + std::to_string(n);
  t.yaml = "name: " + t.name + "\ndescription: >\n  A random " + std::to_string(K) +
           "-crossing spline of the Ch. 3 arm (sweep task family ch3_crossings, seed " + std::to_string(spec.seed) + ", task " +
           std::to_string(n) + (spec.dwell ? ", with a dwell" : "") + (periodic ? ", closed" : "") +
           ").\nrobot:\n  links: [0.4, 1/3, 4/15]\n  transmission_ratios: [1, 0.6, 4/15]\n"
           "task:\n  space: particle_planar\n  motion:\n    type: spline\n    waypoints: [" +
           waypoint_list(points) + "]\n" + (periodic ? "    end_conditions: periodic\n" : "") +
           "start:\n  angles: [0.0, 1.0, 1.0]\n  projection_tolerance: 10\n";
  if (spec.ends == "fixed") t.yaml += "end:\n  angles: [1.2, 1.5, 1.5]\n  projection_tolerance: 10\ndeform:\n  boundary: fixed\n";
  if (periodic) t.yaml += "deform:\n  boundary: periodic\n";
  t.yaml += "planner:\n  criterion: actuator\n";
  return t;
}

// A crank variant, or none when no start guess projects onto the task at t = 0 within the joint and
// compliance limits (the compliance synthesis fixes q_c by q_p, and some q_p give compliances
// outside [0.001, 10]): the generator then draws again.
std::optional<GeneratedTask> draw_crank(Random& rng, const TaskFamilySpec& spec, int n) {
  double c = 0.0, r = 0.0;
  do {  // the whole circle within (0.1, 0.9) of the base
    c = rng.uniform(0.3, 0.65);
    r = rng.uniform(0.08, 0.25);
  } while (c + r > 0.9 || c - r < 0.1);
  const double direction = rng.uniform(-kPi / 4.0, kPi / 4.0);
  const double gamma = spec.aspect_ratio_min * std::pow(spec.aspect_ratio_max / spec.aspect_ratio_min, rng.uniform(0.0, 1.0));
  // and inside the dexterous W-sheet, 0.02 from its rims: |l1 - l2| + l3 < |p| < l1 + l2 - l3 (0.14
  // and 0.78 for the links below; outside it link 3 cannot turn fully and the Ch. 4 roadmap refuses
  // the task, Sec. 4.2.2). Refused after the draws, as a start that does not project is, so that
  // every crank the family drew inside the sheet before this check is drawn again (seed 3's four)
  constexpr double kInner = 0.14 + 0.02, kOuter = 0.78 - 0.02;
  if (c + r > kOuter || c - r < kInner) return std::nullopt;
  GeneratedTask t;
  t.index = n;
  t.name = "ch4_crank_s" + std::to_string(spec.seed) + "_" + std::to_string(n);
  const std::string head =
      "name: " + t.name + "\ndescription: >\n  A crank variant for the 3R-VSA (sweep task family ch4_crank, seed " +
      std::to_string(spec.seed) + ", task " + std::to_string(n) + "): centre distance " + number(c) + ", radius " + number(r) +
      ", aspect ratio " + number(gamma) +
      ".\nrobot:\n  links: [0.46, 0.43, 0.11]\n  vsa: {c0: 0.001, xi: 5.86, compliance_limits: [0.001, 10]}\n"
      "task:\n  space: particle_planar\n  motion: {type: circle, center: [" +
      number(c * std::cos(direction)) + ", " + number(c * std::sin(direction)) + "], radius: " + number(r) +
      "}\n  compliance:\n    type: eigen\n    lambda2: 0.1\n    aspect_ratio: " + number(gamma) +
      "\n    angle: {linear: [pi/2, 5*pi/2]}\n";
  const std::string tail = "planner:\n  criterion: actuator\ndeform:\n  boundary: periodic\n  nodes: 25\n  arc_half_width: 0.5\n";
  // start guesses, elbow down and up, q1 turned towards the centre (the thesis's start is the first)
  static constexpr std::array<std::array<double, 3>, 6> kGuesses{{{0.7, -1.2, -1.4},
                                                                   {-0.7, 1.2, 1.4},
                                                                   {0.4, -0.6, -2.0},
                                                                   {-0.4, 0.6, 2.0},
                                                                   {1.0, -1.8, -0.6},
                                                                   {-1.0, 1.8, 0.6}}};
  for (const auto& g : kGuesses) {
    const std::string start = "start:\n  angles: [" + number(g[0] + direction) + ", " + number(g[1]) + ", " + number(g[2]) +
                              "]\n  compliances: [0.1, 0.1, 1]\n  projection_tolerance: 10\n";
    const io::Config config = io::parse_config(YAML::Load(head + start + tail), t.name);
    TaskVector x(config.task->space().dim());
    config.task->evaluate(0.0, x);
    if (!instant::project_onto_task_point(*config.chain, config.task->space(), x, *config.start, config.projection).ok()) continue;
    t.yaml = head + start + tail;
    return t;
  }
  return std::nullopt;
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
  if (spec.family != "ch3_crossings" && spec.family != "ch4_crank")
    throw InvalidInput("tasks.family: '" + spec.family + "' is not a task family (known: ch3_crossings, ch4_crank)");
  if (spec.count < 1 || spec.count > 10000) throw InvalidInput("tasks.count: expected 1 to 10000 tasks per crossing count");
  if (spec.family == "ch4_crank") {
    if (!spec.crossings.empty()) throw InvalidInput("tasks.crossings: the ch4_crank family has no crossing count");
    if (spec.dwell) throw InvalidInput("tasks.dwell: the ch4_crank family has no dwell");
    if (spec.ends != "periodic" && spec.ends != "free")  // free: the default, never written for a crank
      throw InvalidInput("tasks.ends: a crank's ends are periodic");
    if (!(spec.aspect_ratio_min >= 1.0 && spec.aspect_ratio_max >= spec.aspect_ratio_min && spec.aspect_ratio_max <= 1000.0))
      throw InvalidInput("tasks.aspect_ratio: expected [lo, hi] with 1 <= lo <= hi <= 1000");
    return;
  }
  if (spec.crossings.empty()) throw InvalidInput("tasks.crossings: expected a list of crossing counts");
  if (spec.dwell)
    for (int k : spec.crossings)
      if (k < 4) throw InvalidInput("tasks.dwell: needs crossing counts of 4 or more (at K = " + std::to_string(k) + " no outer waypoint lies between the ends)");
  for (int k : spec.crossings)
    if (k < 2 || k > 48) throw InvalidInput("tasks.crossings: " + std::to_string(k) + " is outside [2, 48]");
  if (spec.ends != "free" && spec.ends != "fixed" && spec.ends != "periodic")
    throw InvalidInput("tasks.ends: '" + spec.ends + "' is not free, fixed or periodic");
  if (spec.ends == "periodic")
    for (int k : spec.crossings)
      if (k % 2 != 0)
        throw InvalidInput("tasks.crossings: " + std::to_string(k) + " is odd, and a closed task crosses d3 an even number of times");
}

std::vector<GeneratedTask> generate_tasks(const TaskFamilySpec& spec) {
  validate(spec);
  std::vector<GeneratedTask> out;
  if (spec.family == "ch4_crank") {
    Random rng(spec.seed * 1000003ULL + 1000);  // a stream of its own (the ch3 streams add K <= 48)
    for (int n = 0; n < spec.count; ++n) {
      std::optional<GeneratedTask> t;
      for (int attempt = 0; !t; ++attempt) {
        if (attempt == 200)
          throw InvalidInput("tasks: no crank variant with a feasible start found in 200 draws (seed " + std::to_string(spec.seed) + ")");
        t = draw_crank(rng, spec, n);
      }
      out.push_back(std::move(*t));
    }
    return out;
  }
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
        t = draw_crossings(rng, spec, K, n);
        if (has_structure(t, K)) break;
      }
      out.push_back(std::move(t));
    }
  }
  return out;
}

}  // namespace bb::sweep
