#include "io/config.hpp"

#include "io/option_registry.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <numbers>

#include "instant/start_projection.hpp"
#include "rikc/forward_map.hpp"

namespace bb::io {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

rikc::SplineEnd parse_spline_end(const ConfigNode& parent) {
  const auto n = parent.find("end_conditions");
  if (!n) return rikc::SplineEnd::kNotAKnot;
  const auto choice = n->as_choice({"not_a_knot", "natural", "periodic"});
  if (choice == "natural") return rikc::SplineEnd::kNatural;
  return choice == "periodic" ? rikc::SplineEnd::kPeriodic : rikc::SplineEnd::kNotAKnot;
}

TwistVector to_twist(const std::vector<double>& v) {
  TwistVector t(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) t[static_cast<Eigen::Index>(i)] = v[i];
  return t;
}

std::vector<std::optional<rikc::JointInterval>> parse_limits(const ConfigNode& n, size_t np, double unit) {
  if (n.size() != np) n.fail("expected " + std::to_string(np) + " entries (one per joint, null for none), got " + std::to_string(n.size()));
  std::vector<std::optional<rikc::JointInterval>> out(np);
  for (size_t i = 0; i < np; ++i) {
    const ConfigNode e = n[i];
    if (e.is_null()) continue;
    const auto v = e.as_doubles(2);
    if (!(v[0] < v[1])) e.fail("expected [lower, upper] with lower < upper");
    out[i] = rikc::JointInterval{v[0] * unit, v[1] * unit};
  }
  return out;
}

std::shared_ptr<const rikc::MotionPath> parse_motion(const ConfigNode& n, int mp) {
  n.expect_map();
  const auto type = n.at("type").as_choice({"linear", "circle", "spline"});
  if (type == "linear") {
    n.allow_keys({"type", "start", "end"});
    return std::make_shared<rikc::LinearMotion>(to_twist(n.at("start").as_doubles(static_cast<size_t>(mp))),
                                                to_twist(n.at("end").as_doubles(static_cast<size_t>(mp))));
  }
  if (type == "circle") {
    n.allow_keys({"type", "center", "radius", "phase", "turns", "orientation"});
    const auto c = n.at("center").as_doubles(2);
    const double radius = n.at("radius").as_double();
    if (!(radius > 0.0)) n.at("radius").fail("expected a positive radius");
    std::shared_ptr<const rikc::ScalarProfile> orientation;
    if (mp == 3) orientation = std::make_shared<rikc::ScalarProfile>(parse_profile(n.at("orientation")));
    else if (n.has("orientation")) n.at("orientation").fail("only general_planar tasks have an orientation");
    return std::make_shared<rikc::CircleMotion>(Vector2(c[0], c[1]), radius, n.get("phase", 0.0), n.get("turns", 1.0),
                                                orientation);
  }
  n.allow_keys({"type", "waypoints", "end_conditions"});
  const ConfigNode w = n.at("waypoints");
  const size_t k = w.size();
  if (k < 2) w.fail("expected at least 2 waypoints, got " + std::to_string(k));
  Eigen::MatrixXd values(static_cast<Eigen::Index>(k), mp);
  for (size_t i = 0; i < k; ++i) {
    const auto p = w[i].as_doubles(static_cast<size_t>(mp));
    for (int j = 0; j < mp; ++j) values(static_cast<Eigen::Index>(i), j) = p[static_cast<size_t>(j)];
  }
  const rikc::SplineEnd end = parse_spline_end(n);
  if (end == rikc::SplineEnd::kPeriodic) {
    if (k < 3) w.fail("periodic end conditions need at least 3 waypoints (the last repeating the first), got " + std::to_string(k));
    if (values.row(0) != values.row(static_cast<Eigen::Index>(k - 1)))
      w[k - 1].fail("periodic end conditions need the last waypoint equal to the first");
  }
  return std::make_shared<rikc::SplineMotion>(rikc::CubicSpline(std::move(values), end));
}

std::shared_ptr<const rikc::CompliancePath> parse_compliance(const ConfigNode& n, int mp) {
  n.expect_map();
  const auto type = n.at("type").as_choice({"linear", "eigen"});
  if (type == "linear") {
    n.allow_keys({"type", "start", "end"});
    return std::make_shared<rikc::LinearCompliance>(parse_compliance_matrix(n.at("start"), mp),
                                                    parse_compliance_matrix(n.at("end"), mp));
  }
  n.allow_keys({"type", "lambda1", "aspect_ratio", "lambda2", "angle", "rotational"});
  rikc::EigenCompliance::Profiles p;
  if (n.has("lambda1") == n.has("aspect_ratio")) n.fail("give exactly one of lambda1 and aspect_ratio");
  if (n.has("lambda1")) p.lambda1 = parse_profile(n.at("lambda1"));
  if (n.has("aspect_ratio")) p.aspect_ratio = parse_profile(n.at("aspect_ratio"));
  p.lambda2 = parse_profile(n.at("lambda2"));
  if (n.has("angle")) p.angle = parse_profile(n.at("angle"));
  if (mp == 3) p.rotational = parse_profile(n.at("rotational"));
  else if (n.has("rotational")) n.at("rotational").fail("only general_planar tasks have a rotational compliance");
  return std::make_shared<rikc::EigenCompliance>(std::move(p));
}

}  // namespace

rikc::ScalarProfile parse_profile(const ConfigNode& n) {
  if (n.is_scalar()) return rikc::ScalarProfile::constant(n.as_double());
  n.expect_map();
  if (n.has("linear")) {
    n.allow_keys({"linear"});
    const auto v = n.at("linear").as_doubles(2);
    return rikc::ScalarProfile::linear(v[0], v[1]);
  }
  if (n.has("power")) {
    n.allow_keys({"power"});
    const ConfigNode p = n.at("power");
    p.allow_keys({"offset", "scale", "base"});
    const double base = p.at("base").as_double();
    if (!(base > 0.0)) p.at("base").fail("expected a positive base");
    return rikc::ScalarProfile::power(p.get("offset", 0.0), p.get("scale", 1.0), base);
  }
  if (n.has("spline")) {
    n.allow_keys({"spline", "end_conditions"});
    const auto v = n.at("spline").as_doubles();
    if (v.size() < 2) n.at("spline").fail("expected at least 2 values");
    const rikc::SplineEnd end = parse_spline_end(n);
    if (end == rikc::SplineEnd::kPeriodic && (v.size() < 3 || v.front() != v.back()))
      n.at("spline").fail("periodic end conditions need at least 3 values, the last equal to the first");
    return rikc::ScalarProfile::spline(v, end);
  }
  n.fail("expected a number or one of {linear: [a, b]}, {power: {offset, scale, base}}, {spline: [...]}");
}

ComplianceMatrix parse_compliance_matrix(const ConfigNode& n, int mp) {
  ComplianceMatrix c = ComplianceMatrix::Zero(mp, mp);
  if (n.size() != static_cast<size_t>(mp))
    n.fail("expected a " + std::to_string(mp) + "x" + std::to_string(mp) + " matrix or its " + std::to_string(mp) +
           " diagonal entries, got " + std::to_string(n.size()) + " entries");
  if (n[0].is_scalar()) {
    const auto d = n.as_doubles();
    for (int i = 0; i < mp; ++i) c(i, i) = d[static_cast<size_t>(i)];
  } else {
    for (int i = 0; i < mp; ++i) {
      const auto row = n[static_cast<size_t>(i)].as_doubles(static_cast<size_t>(mp));
      for (int j = 0; j < mp; ++j) c(i, j) = row[static_cast<size_t>(j)];
    }
    if ((c - c.transpose()).cwiseAbs().maxCoeff() > 1e-12 * std::max(1.0, c.cwiseAbs().maxCoeff()))
      n.fail("the compliance matrix is not symmetric");
  }
  const Eigen::SelfAdjointEigenSolver<ComplianceMatrix> eig(c, Eigen::EigenvaluesOnly);
  if (!(eig.eigenvalues().minCoeff() > 0.0)) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "the compliance matrix is not positive definite (smallest eigenvalue %.6g)",
                  eig.eigenvalues().minCoeff());
    n.fail(buf);
  }
  return c;
}

rikc::PlanarChain parse_robot(const ConfigNode& n) {
  n.allow_keys({"links", "joint_limits", "joint_limits_deg", "vsa", "gravity", "transmission_ratios"});
  rikc::PlanarChain::Parameters p;
  p.link_lengths = n.at("links").as_doubles();
  const size_t np = p.link_lengths.size();
  if (n.has("joint_limits") && n.has("joint_limits_deg")) n.fail("give joint_limits or joint_limits_deg, not both");
  if (auto l = n.find("joint_limits")) p.joint_limits = parse_limits(*l, np, 1.0);
  if (auto l = n.find("joint_limits_deg")) p.joint_limits = parse_limits(*l, np, kDeg);
  if (auto v = n.find("vsa")) {
    v->allow_keys({"c0", "xi", "compliance_limits"});
    rikc::VsaProfile vsa;
    vsa.c0 = v->get("c0", vsa.c0);
    vsa.xi = v->get("xi", vsa.xi);
    if (auto lim = v->find("compliance_limits")) {
      const auto c = lim->as_doubles(2);
      if (!(c[0] > 0.0 && c[1] > c[0])) lim->fail("expected [c_min, c_max] with 0 < c_min < c_max");
      vsa.compliance_min = c[0];
      vsa.compliance_max = c[1];
    }
    if (!(vsa.c0 > 0.0)) v->at("c0").fail("expected a positive number");
    if (!(vsa.xi > 0.0)) v->at("xi").fail("expected a positive number");
    p.vsa = vsa;
  }
  if (auto g = n.find("gravity")) {
    g->allow_keys({"weights"});
    const ConfigNode w = g->at("weights");
    if (w.is_scalar()) {
      if (w.as_string() != "proportional") w.fail("expected a list of link weights or 'proportional'");
      double total = 0.0;
      for (double l : p.link_lengths) total += l;
      for (double l : p.link_lengths) p.gravity_weights.push_back(l / total);
    } else {
      p.gravity_weights = w.as_doubles(np);
    }
  }
  if (auto t = n.find("transmission_ratios")) p.transmission_ratios = t->as_doubles(np);
  return rikc::PlanarChain(std::move(p));
}

rikc::TaskManipulationPath parse_task(const ConfigNode& n) {
  n.allow_keys({"space", "motion", "compliance"});
  rikc::TaskSpace space;
  space.kind = n.at("space").as_choice({"particle_planar", "general_planar"}) == "general_planar"
                   ? rikc::TaskKind::kGeneralPlanar
                   : rikc::TaskKind::kParticlePlanar;
  const int mp = space.kinematic_dim();
  auto motion = parse_motion(n.at("motion"), mp);
  std::shared_ptr<const rikc::CompliancePath> compliance;
  if (auto c = n.find("compliance")) compliance = parse_compliance(*c, mp);
  space.compliance = compliance != nullptr;
  rikc::TaskManipulationPath task(space, std::move(motion), std::move(compliance));
  task.validate();
  return task;
}

JointVector parse_start(const ConfigNode& n, const rikc::PlanarChain& chain) {
  n.allow_keys({"angles", "angles_deg", "compliances", "projection_tolerance"});
  const int np = chain.kinematic_joints();
  if (n.has("angles") == n.has("angles_deg")) n.fail("give exactly one of angles (radians) and angles_deg");
  const bool deg = n.has("angles_deg");
  const ConfigNode a = n.at(deg ? "angles_deg" : "angles");
  const auto angles = a.as_doubles(static_cast<size_t>(np));
  JointVector q(chain.joint_coordinates());
  for (int i = 0; i < np; ++i) q[i] = angles[static_cast<size_t>(i)] * (deg ? kDeg : 1.0);
  if (chain.has_vsa()) {
    const ConfigNode c = n.at("compliances");
    const auto qc = c.as_doubles(static_cast<size_t>(np));
    for (int i = 0; i < np; ++i) {
      const double v = qc[static_cast<size_t>(i)];
      if (v < chain.vsa().compliance_min || v > chain.vsa().compliance_max) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "%.6g is outside the compliance limits [%.6g, %.6g] of robot.vsa", v,
                      chain.vsa().compliance_min, chain.vsa().compliance_max);
        c[static_cast<size_t>(i)].fail(buf);
      }
      q[np + i] = v;
    }
  } else if (n.has("compliances")) {
    n.at("compliances").fail("the chain is rigid (no robot.vsa): a start has no compliances");
  }
  for (int i = 0; i < np; ++i)
    if (q[i] < chain.lower_limit(i) || q[i] > chain.upper_limit(i))
      a[static_cast<size_t>(i)].fail("the angle is outside the joint limits of robot.joint_limits");
  return q;
}

namespace {
template <typename F>
void validated(F&& f) {
  try {
    f();
  } catch (const ConfigError&) {
    throw;
  } catch (const InvalidInput& e) {
    throw ConfigError(e.what());
  }
}
}  // namespace

instant::InstantaneousOptions parse_planner(const ConfigNode& n, const rikc::PlanarChain& chain) {
  Config c;
  c.chain = chain;  // presaturated names coordinates
  read_section(n, "planner", c);
  validated([&] { c.planner.validate(); });
  return c.planner;
}

namespace {

// Throws ConfigError naming the first key or value (by its path) that is not valid UTF-8.
bool valid_utf8(const std::string& s) {
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    const size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + n > s.size()) return false;
    for (size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return false;
    i += n;
  }
  return true;
}

void check_utf8(const YAML::Node& node, const std::string& path) {
  const std::string where = path.empty() ? "the config" : path;
  if (node.IsScalar() && !valid_utf8(node.Scalar())) throw ConfigError(where + ": the text is not valid UTF-8");
  if (node.IsSequence())
    for (size_t i = 0; i < node.size(); ++i) check_utf8(node[i], path + "[" + std::to_string(i) + "]");
  if (node.IsMap())
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      if (!valid_utf8(key)) throw ConfigError(where + ": a key that is not valid UTF-8");
      check_utf8(kv.second, path.empty() ? key : path + "." + key);
    }
}

}  // namespace

Config parse_config(const YAML::Node& root, const std::string& source) {
  Config c;
  c.source = source;
  c.raw = root;
  const ConfigNode top(root, "");  // error paths start at the top-level key: "robot.links[1]"
  if (!root.IsMap()) throw ConfigError(source + ": expected a YAML mapping with keys robot, task, start, planner");
  for (const auto& kv : root)
    if (!kv.first.IsScalar()) throw ConfigError(source + ": a top-level key that is not a plain name (a list or a mapping as key)");
  check_utf8(root, "");  // every text is echoed into summary.json, which is UTF-8
  top.allow_keys({"robot", "task", "start", "end", "planner", "deform", "bb", "multistart", "dp", "name", "description"});
  for (const char* text : {"name", "description"})  // echoed into every summary as text
    if (auto n = top.find(text); n && !n->is_scalar()) n->fail("expected text");
  c.chain.emplace(parse_robot(top.at("robot")));
  c.task.emplace(parse_task(top.at("task")));
  rikc::check_compatible(*c.chain, c.task->space());
  instant::check_reachable(*c.chain, *c.task);
  if (auto start = top.find("start")) {
    c.start = parse_start(*start, *c.chain);
    c.projection.tolerance = start->get("projection_tolerance", c.projection.tolerance);
    if (!(c.projection.tolerance > 0.0)) start->at("projection_tolerance").fail("expected a positive distance");
  }
  if (auto end = top.find("end")) {  // the same keys as start: the configuration of a fixed end
    c.end = parse_start(*end, *c.chain);
    c.end_projection.tolerance = end->get("projection_tolerance", c.end_projection.tolerance);
    if (!(c.end_projection.tolerance > 0.0)) end->at("projection_tolerance").fail("expected a positive distance");
  }
  if (auto planner = top.find("planner")) c.planner = parse_planner(*planner, *c.chain);
  if (auto d = top.find("deform")) c.deform = parse_deform(*d);
  c.deform.criterion = c.planner.criterion;
  if (auto b = top.find("bb")) c.bb = parse_bb(*b);
  c.bb.deform = c.deform;
  c.bb.roadmap.criterion = c.planner.criterion;
  if (auto m = top.find("multistart")) c.multistart = parse_multistart(*m);
  if (auto d = top.find("dp")) c.dp = parse_dp(*d);
  c.bb.dp = c.dp;  // the grid of the solve's DP priming
  return c;
}


rikc::Problem make_problem(const Config& config) {
  rikc::EndConditions ends;
  ends.boundary = config.deform.boundary;
  if (rikc::holds_end(ends.boundary, 0)) {
    if (!config.start)
      throw ConfigError(std::string("start: required by deform.boundary ") + rikc::to_string(ends.boundary) +
                        " (the fixed start configuration)");
    ends.start = instant::project_onto_task(*config.chain, *config.task, 0.0, *config.start, config.projection).q;
  }
  if (rikc::holds_end(ends.boundary, 1)) {
    if (!config.end)
      throw ConfigError(std::string("end: required by deform.boundary ") + rikc::to_string(ends.boundary) +
                        " (the fixed end configuration: angles or angles_deg)");
    ends.end = instant::project_onto_task(*config.chain, *config.task, 1.0, *config.end, config.end_projection).q;
  }
  return rikc::Problem(*config.chain, *config.task, config.planner.criterion, std::move(ends));
}

global::SolveOptions parse_bb(const ConfigNode& n) {
  Config c;
  read_section(n, "bb", c);
  const global::SolveOptions& o = c.bb;
  validated([&] {
    o.roadmap.validate();
    o.subtask.validate();
    if (o.initial_paths_per_class < 1) throw InvalidInput("bb.initial_paths_per_class: expected at least 1");
    if (o.retry_initial_paths < 0) throw InvalidInput("bb.retry_initial_paths: expected 0 or more");
    if (o.complete_nodes_per_subtask < 2) throw InvalidInput("bb.complete_nodes_per_subtask: expected at least 2");
    if (o.prime_upper_bound < 0) throw InvalidInput("bb.prime_upper_bound: expected 0 or more");
    if (o.bound_window < 1) throw InvalidInput("bb.bound_window: expected 1 (the sub-task bounds alone) or more sub-tasks");
    if (o.route_bound_window < 1 || o.route_bound_window > 100)
      throw InvalidInput("bb.route_bound_window: expected 1 (the sub-task bounds alone) to 100 sub-tasks, got " + std::to_string(o.route_bound_window));
    if (!(o.time_budget > 0.0)) throw InvalidInput("bb.time_budget: expected a positive number of seconds");
    if (o.max_deformed_classes < 0) throw InvalidInput("bb.max_deformed_classes: expected 0 (no limit) or more");
    if (!(o.progress_interval >= 0.0)) throw InvalidInput("bb.progress_interval: expected 0 or more seconds");
    if (o.threads < 0) throw InvalidInput("bb.threads: expected 0 (every core) or more threads");
  });
  return o;
}

global::MultistartOptions parse_multistart(const ConfigNode& n) {
  Config c;
  read_section(n, "multistart", c);
  validated([&] { c.multistart.validate(); });
  return c.multistart;
}

global::DpOptions parse_dp(const ConfigNode& n) {
  Config c;
  read_section(n, "dp", c);
  validated([&] { c.dp.validate(); });
  return c.dp;
}

deform::DeformOptions parse_deform(const ConfigNode& n) {
  Config c;
  read_section(n, "deform", c);
  validated([&] { c.deform.validate(); });
  return c.deform;
}

std::vector<instant::PathSample> read_path_csv(const std::string& path, const rikc::PlanarChain& chain) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": is a folder, not a path file");
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the path file");
  std::string header;
  if (!std::getline(in, header) || header.empty() || header == "\r")
    throw ConfigError(path + ": the file is empty (expected a CSV header t," + chain.coordinate_name(0) + ",...)");
  if (header.back() == '\r') header.pop_back();
  std::vector<std::string> names;
  {
    std::stringstream ss(header);
    std::string c;
    while (std::getline(ss, c, ',')) names.push_back(c);
  }
  auto column = [&](const std::string& name) {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    throw ConfigError(path + ": no column '" + name + "' in the header");
  };
  const int ct = column("t");
  std::vector<int> cq;
  for (int i = 0; i < chain.joint_coordinates(); ++i) cq.push_back(column(chain.coordinate_name(i)));
  for (const auto& name : names) {  // a joint coordinate this arm does not have: a path of another arm
    const bool coordinate_like = name.size() >= 2 && name[0] == 'q' &&
                                 name.find_first_not_of("0123456789", name[1] == 'p' || name[1] == 'c' ? 2 : 1) == std::string::npos;
    bool known = false;
    for (int i = 0; i < chain.joint_coordinates(); ++i) known = known || name == chain.coordinate_name(i);
    if (coordinate_like && !known)
      throw ConfigError(path + ": a column '" + name + "', but the arm has " + std::to_string(chain.joint_coordinates()) +
                        " joint coordinates (" + chain.coordinate_name(0) + ".." + chain.coordinate_name(chain.joint_coordinates() - 1) + ")");
  }
  std::vector<instant::PathSample> out;
  std::string line;
  for (int row = 2; std::getline(in, line); ++row) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) {
      char* end = nullptr;
      const double d = std::strtod(c.c_str(), &end);
      while (end && (*end == ' ' || *end == '\t')) ++end;
      if (end == c.c_str() || *end != '\0' || !std::isfinite(d)) throw ConfigError(path + ": row " + std::to_string(row) + ": '" + c + "' is not a number");
      v.push_back(d);
    }
    if (v.size() != names.size()) throw ConfigError(path + ": row " + std::to_string(row) + " has " + std::to_string(v.size()) + " values for " + std::to_string(names.size()) + " columns");
    instant::PathSample s;
    s.t = v[static_cast<size_t>(ct)];
    s.q.resize(chain.joint_coordinates());
    for (int i = 0; i < chain.joint_coordinates(); ++i) s.q[i] = v[static_cast<size_t>(cq[static_cast<size_t>(i)])];
    if (!(s.t >= 0.0 && s.t <= 1.0))
      throw ConfigError(path + ": row " + std::to_string(row) + ": t = " + std::to_string(s.t) + " is outside the task's times [0, 1]");
    if (!out.empty() && !(s.t > out.back().t)) throw ConfigError(path + ": row " + std::to_string(row) + ": times must increase");
    out.push_back(s);
  }
  if (out.size() < 2) throw ConfigError(path + ": a path needs at least 2 rows");
  return out;
}

Config load_config(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": is a folder, not a config file");
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the config file");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return parse_config(root, path);
}

}  // namespace bb::io
