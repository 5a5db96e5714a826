#include "global/route_joiner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <boost/graph/adjacency_list.hpp>

#include "global/rikc_step_cost.hpp"
#include "instant/start_projection.hpp"

namespace bb::global {

std::optional<JointVector> RouteJoiner::on_task(const Samples& path, double t) const {
  instant::ProjectionOptions po;
  po.tolerance = 1e-3;
  TaskVector x;
  p_.task.evaluate(t, x);
  auto p = instant::project_onto_task_point(p_.chain, p_.task.space(), x, interpolate(path, t), po);
  if (!p.ok()) return std::nullopt;
  return p.q;
}

std::optional<Samples> RouteJoiner::close(const Samples& path, const std::vector<RoadmapEdge>& route, double fraction) {
  instant::BidirectionalOptions bo;
  bo.criterion = p_.criterion;
  instant::BidirectionalPlanner planner(p_.chain, p_.task, bo);
  const int K = p_.subtasks();
  for (const int end : {1, 0}) {
    const auto& s = p_.subtask(end == 1 ? K - 1 : 0);
    const double t_join = end == 1 ? 1.0 - fraction * (s.t1 - s.t0) : fraction * (s.t1 - s.t0);
    Samples out;
    {
      const auto projected = on_task(path, t_join);
      if (!projected) continue;
      const JointVector& q = *projected;
      if (end == 1) {
        const auto r = planner.connect(t_join, q, 1.0, lift_near(path.front().q, q, p_.angles()));
        if (!r.met) continue;
        for (const auto& smp : path)
          if (smp.t < t_join - 1e-12) out.push_back(smp);
        out.push_back({t_join, q, {}, 0.0, 0.0, 0});
        append(out, r.samples);
      } else {
        const auto r = planner.connect(0.0, lift_near(path.back().q, q, p_.angles()), t_join, q);
        if (!r.met) continue;
        out = r.samples;
        Samples rest{{t_join, q, {}, 0.0, 0.0, 0}};
        for (const auto& smp : path)
          if (smp.t > t_join + 1e-12) rest.push_back(smp);
        lift_path_near(rest, out.back().q, p_.angles());
        append(out, rest);
      }
    }
    const auto closed_route = p_.route_of(out);
    if (closed_route && *closed_route == route) return out;
  }
  return close_by_sweep(path, route);
}

// Both joins above meet the path's other end at t = 0 = 1, a coregular time, where a short join
// next to the pinch of the bifurcation branch can miss the branch or lose a crossing. Here the
// last sub-task is swept again in its class (sweep_subtask, as Step 2 seeds it), from where the
// path enters it to the start configuration lifted near the path's end.
std::optional<Samples> RouteJoiner::close_by_sweep(const Samples& path, const std::vector<RoadmapEdge>& route) {
  const int K = p_.subtasks();
  const auto& s = p_.subtask(K - 1);
  if (!s.counts_crossings() || path.size() < 2) return std::nullopt;
  const auto q0 = on_task(path, s.t0);
  if (!q0) return std::nullopt;
  Samples out;
  for (const auto& smp : path)
    if (smp.t < s.t0 - 1e-12) out.push_back(smp);
  out.push_back({s.t0, *q0, {}, 0.0, 0.0, 0});
  const auto seg = sweep_subtask(p_, K - 1, *q0, lift_near(path.front().q, path.back().q, p_.angles()),
                                 data(K - 1, route.back()).key.crossings);
  if (!seg) return std::nullopt;
  append(out, *seg);
  const auto closed_route = p_.route_of(out);
  if (closed_route && *closed_route == route) return out;
  return std::nullopt;
}

const SubtaskClassData& RouteJoiner::data(int k, const RoadmapEdge& e) const {
  for (const auto& c : classes_[static_cast<size_t>(k)])
    if (c.edge == e) return c;
  static const SubtaskClassData unseeded{};  // Step 2 found no seed in this class: nothing to join
  return unseeded;
}

std::optional<Samples> RouteJoiner::join_range(const std::vector<RoadmapEdge>& edges, int k0, double fraction) {
  const int K = k0 + static_cast<int>(edges.size());
  instant::BidirectionalOptions bo;
  bo.criterion = p_.criterion;
  instant::BidirectionalPlanner planner(p_.chain, p_.task, bo);
  Samples path;
  double t_from = p_.subtask(k0).t0;
  for (int k = k0; k < K; ++k) {
    const auto& d = data(k, edges[static_cast<size_t>(k - k0)]);
    if (d.optima.empty()) return std::nullopt;
    Samples piece = d.optima.front().path;
    const auto& s = p_.subtask(k);
    const double t_to =
        k + 1 < K ? s.t1 - fraction * std::min(s.t1 - s.t0, p_.subtask(k + 1).t1 - p_.subtask(k + 1).t0) : s.t1;
    if (!path.empty()) {  // the join from the previous piece across the coregular time s.t0
      lift_path_near(piece, path.back().q, p_.angles());
      const auto q_from = on_task(piece, t_from);
      if (!q_from) return std::nullopt;
      const auto r = planner.connect(path.back().t, path.back().q, t_from, *q_from);
      if (!r.met) return std::nullopt;
      append(path, r.samples);
    }
    Samples kept;
    if (path.empty()) kept.push_back(piece.front());
    else kept.push_back({t_from, path.back().q, {}, 0.0, 0.0, 0});
    for (const auto& smp : piece)
      if (smp.t > t_from + 1e-12 && smp.t < t_to - 1e-12) kept.push_back(smp);
    instant::PathSample last = piece.back();
    if (k + 1 < K) {
      const auto q_to = on_task(piece, t_to);
      if (!q_to) return std::nullopt;
      last = {t_to, *q_to, {}, 0.0, 0.0, 0};
    }
    kept.push_back(last);
    append(path, kept);
    if (k + 1 < K) t_from = s.t1 + fraction * std::min(s.t1 - s.t0, p_.subtask(k + 1).t1 - p_.subtask(k + 1).t0);
  }
  for (int k = k0; k < K; ++k) {
    const auto e = p_.edge_of(k, p_.classify(k, path));
    if (!e || *e != edges[static_cast<size_t>(k - k0)]) return std::nullopt;
  }
  return path;
}

std::optional<Samples> RouteJoiner::seed_chain(const std::vector<RoadmapEdge>& edges, int k0, bool cyclic) const {
  const int n = static_cast<int>(edges.size());
  if (cyclic && (k0 != 0 || n != p_.subtasks())) throw InvalidInput("bb: internal: a cyclic seed chain runs over the whole task");
  std::vector<const SubtaskClassData*> d(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    d[static_cast<size_t>(j)] = &data(k0 + j, edges[static_cast<size_t>(j)]);
    if (d[static_cast<size_t>(j)]->seeds.empty()) return std::nullopt;
  }
  constexpr double kSameSample = 1e-9;  // the same sample configuration, to rounding
  auto meets = [&](const Samples& a, const Samples& b) {
    return std::abs(a.back().t - b.front().t) < 1e-12 &&
           (lift_near(b.front().q, a.back().q, p_.angles()) - a.back().q).norm() < kSameSample;
  };
  // a cycle returns to its first seed's start, at t = 1 = 0 (meets() compares times: shifted by 1)
  auto closes = [&](const Samples& last, const Samples& first) {
    Samples start{first.front()};
    start.front().t = 1.0;
    return meets(last, start);
  };
  const auto& firsts = d[0]->seeds;
  // one backward pass; a cycle's end depends on its first seed, so a cycle takes one pass per first seed
  const size_t passes = cyclic ? firsts.size() : 1;
  for (size_t i0 = 0; i0 < passes; ++i0) {
    // next[j][i]: a seed of piece j + 1 that continues seed i of piece j into a chain to the end
    std::vector<std::vector<int>> next(static_cast<size_t>(n));
    std::vector<std::vector<char>> ok(static_cast<size_t>(n));
    for (int j = n - 1; j >= 0; --j) {
      const auto& seeds = d[static_cast<size_t>(j)]->seeds;
      next[static_cast<size_t>(j)].assign(seeds.size(), -1);
      ok[static_cast<size_t>(j)].assign(seeds.size(), 0);
      for (size_t i = 0; i < seeds.size(); ++i) {
        if (cyclic && j == 0 && i != i0) continue;
        if (j == n - 1) {
          ok[static_cast<size_t>(j)][i] = !cyclic || closes(seeds[i], firsts[i0]);
          continue;
        }
        const auto& after = d[static_cast<size_t>(j + 1)]->seeds;
        for (size_t m = 0; m < after.size(); ++m)
          if (ok[static_cast<size_t>(j + 1)][m] && meets(seeds[i], after[m])) {
            next[static_cast<size_t>(j)][i] = static_cast<int>(m);
            ok[static_cast<size_t>(j)][i] = 1;
            break;
          }
      }
    }
    const auto first = std::find(ok[0].begin(), ok[0].end(), 1);
    if (first == ok[0].end()) continue;
    size_t i = static_cast<size_t>(first - ok[0].begin());
    Samples path = firsts[i];
    for (int j = 1; j < n; ++j) {
      i = static_cast<size_t>(next[static_cast<size_t>(j - 1)][i]);
      Samples piece = d[static_cast<size_t>(j)]->seeds[i];
      lift_path_near(piece, path.back().q, p_.angles());
      append(path, piece);
    }
    if (cyclic) {  // the last sample exactly the first one's whole turns away
      const JointVector q1 = lift_near(path.front().q, path.back().q, p_.angles());
      path.back().q = q1;
    }
    // each seed lies in its class; checked on the chain, whose joins could still cross a branch
    for (int j = 0; j < n; ++j)
      if (!(p_.classify(k0 + j, path) == d[static_cast<size_t>(j)]->key)) return std::nullopt;
    if (cyclic) {
      const auto r = p_.route_of(path);
      if (!r || *r != edges) return std::nullopt;
    }
    return path;
  }
  return std::nullopt;
}

std::optional<Samples> RouteJoiner::sweep_range(const std::vector<RoadmapEdge>& edges, int k0, bool to_seed_ends) {
  const int K = k0 + static_cast<int>(edges.size());
  Samples path;
  for (int k = k0; k < K; ++k) {
    const auto& d = data(k, edges[static_cast<size_t>(k - k0)]);
    if (to_seed_ends ? d.seeds.empty() : d.optima.empty()) return std::nullopt;
    const Samples& target = to_seed_ends ? d.seeds.front() : d.optima.front().path;
    if (path.empty()) {
      path = target;
      continue;
    }
    const auto& s = p_.subtask(k);
    std::optional<Samples> seg;
    if (s.counts_crossings())  // coregular at both ends, or at its start with a fixed end
      seg = sweep_subtask(p_, k, path.back().q, target.back().q, d.key.crossings);
    else if (s.end_condition < 0)
      seg = free_path(p_, s.t0, path.back().q, s.t1);
    if (!seg || !(p_.classify(k, *seg) == d.key)) return std::nullopt;
    append(path, *seg);
  }
  return path;
}

RouteJoiner::TravelTable& RouteJoiner::travel_table(int k, const RoadmapEdge& e, int samples) {
  const auto key = std::make_tuple(k, e, samples);
  if (const auto it = travel_.find(key); it != travel_.end()) return it->second;
  // the class from the roadmap (a class Step 2 never seeded has no data of its own)
  const auto& g = p_.roadmap.graph->graph();
  const int from = g[boost::source(e, g)].branch, to = g[boost::target(e, g)].branch;
  const auto& s = p_.subtask(k);
  constexpr double kOffset = 0.05;  // off the pinch of an open node path, as Step 2's samples
  TravelTable t;
  auto candidates = [&](int layer, int branch, int end) {
    if (const JointVector* q = p_.fixed_end(k, end)) return std::vector<JointVector>{*q};
    if (end == 0 ? s.start_condition < 0 : s.end_condition < 0) return std::vector<JointVector>{};  // a free task end
    return node_samples(p_.roadmap.node_paths[static_cast<size_t>(layer)][static_cast<size_t>(branch)], samples, kOffset);
  };
  t.from = candidates(k, from, 0);
  t.to = candidates(k + 1, to, 1);
  t.arcs = s.counts_crossings() && !t.from.empty() && !t.to.empty()
               ? sweep_arcs(p_, k, t.from, t.to, g[e].crossings)
               : std::vector<std::vector<double>>(t.from.size(), std::vector<double>(t.to.size(), std::numeric_limits<double>::infinity()));
  return travel_.emplace(key, std::move(t)).first->second;
}

// The free paths of a class from each candidate at one end over the whole sub-task (end 1: back
// from the `to` candidates, 0: on from the `from` ones), kept where they stay in the class, with
// their cost (3.2); computed when a range first ends in the class (a free end of the range).
const std::vector<std::optional<RouteJoiner::FreePiece>>& RouteJoiner::free_pieces(int k, const RoadmapEdge& e, TravelTable& t, int end) {
  auto& slot = end == 1 ? t.free_from_end : t.free_from_start;
  if (slot) return *slot;
  slot.emplace();
  const auto& s = p_.subtask(k);
  if (p_.fixed_end(k, 1 - end)) return *slot;  // the other end is fixed: no free piece
  for (const auto& q : end == 1 ? t.to : t.from) {
    auto path = end == 1 ? free_path(p_, s.t1, q, s.t0) : free_path(p_, s.t0, q, s.t1);
    if (path && p_.edge_of(k, p_.classify(k, *path)) == e) {
      const double cost = rikc_path_cost(p_.chain, p_.criterion, *path, s.t0, s.t1);
      slot->push_back(FreePiece{std::move(*path), cost});
    } else {
      slot->push_back(std::nullopt);
    }
  }
  return *slot;
}

std::optional<Samples> RouteJoiner::least_travel_range(const std::vector<RoadmapEdge>& edges, int k0, int samples) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr int kAttempts = 16;  // a piece whose sweep fails is barred and the choice made again (random12_s20261215_0: 4 fail, the 5th joins)
  const int n = static_cast<int>(edges.size());
  if (n < 1 || samples < 1 || k0 < 0 || k0 + n > p_.subtasks()) return std::nullopt;
  const auto& g = p_.roadmap.graph->graph();
  std::vector<TravelTable*> tables;
  for (int i = 0; i < n; ++i) tables.push_back(&travel_table(k0 + i, edges[static_cast<size_t>(i)], samples));
  // junction i (0..n) has the candidates tables[i]->from (= tables[i - 1]->to inside the range);
  // index count(i): a free end (at i = 0 or n only), the piece's free path
  auto count = [&](int i) { return static_cast<int>(i < n ? tables[static_cast<size_t>(i)]->from.size() : tables.back()->to.size()); };
  // the free pieces at the range's ends: piece 0 back from each of its `to` candidates, piece n - 1 on from its `from` ones
  const auto& free_first = free_pieces(k0, edges.front(), *tables.front(), 1);
  const auto& free_last = free_pieces(k0 + n - 1, edges.back(), *tables.back(), 0);
  std::set<std::tuple<int, int, int>> barred;  // (piece, a, b) whose sweep failed
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    // the cost of piece i between candidate a and b: (3.2) of a free piece; of a sweep, the
    // self-motion part, (arc)^2 / (2 dt) for the arc travelled at a uniform speed
    auto piece_cost = [&](int i, int a, int b) {
      const auto& t = *tables[static_cast<size_t>(i)];
      const bool free_a = a == count(i), free_b = b == count(i + 1);
      if (free_a && free_b) return kInf;  // both ends free: no range of one sub-task is asked for
      if (barred.count({i, a, b})) return kInf;
      // (a fixed other end has no free pieces: the lists are empty)
      if (free_a) return i == 0 && static_cast<size_t>(b) < free_first.size() && free_first[static_cast<size_t>(b)] ? free_first[static_cast<size_t>(b)]->cost : kInf;
      if (free_b) return i == n - 1 && static_cast<size_t>(a) < free_last.size() && free_last[static_cast<size_t>(a)] ? free_last[static_cast<size_t>(a)]->cost : kInf;
      const double arc = t.arcs[static_cast<size_t>(a)][static_cast<size_t>(b)];
      const auto& s = p_.subtask(k0 + i);
      return arc * arc / (2.0 * (s.t1 - s.t0));
    };
    std::vector<std::vector<double>> value(static_cast<size_t>(n + 1));
    std::vector<std::vector<int>> parent(static_cast<size_t>(n + 1));
    value[0].assign(static_cast<size_t>(count(0) + 1), 0.0);  // any start, or the free path of piece 0
    parent[0].assign(value[0].size(), -1);
    for (int i = 0; i < n; ++i) {
      const int na = count(i) + (i == 0 ? 1 : 0), nb = count(i + 1) + (i == n - 1 ? 1 : 0);
      auto& v = value[static_cast<size_t>(i + 1)];
      auto& par = parent[static_cast<size_t>(i + 1)];
      v.assign(static_cast<size_t>(nb), kInf);
      par.assign(v.size(), -1);
      for (int b = 0; b < nb; ++b)
        for (int a = 0; a < na; ++a) {
          const double va = value[static_cast<size_t>(i)][static_cast<size_t>(a)];
          const double c = va + piece_cost(i, a, b);
          if (c < v[static_cast<size_t>(b)]) v[static_cast<size_t>(b)] = c, par[static_cast<size_t>(b)] = a;
        }
    }
    const auto& final = value.back();
    const auto best = std::min_element(final.begin(), final.end());
    if (best == final.end() || !std::isfinite(*best)) return std::nullopt;
    std::vector<int> choice(static_cast<size_t>(n + 1));
    choice.back() = static_cast<int>(best - final.begin());
    for (int i = n; i > 0; --i)
      choice[static_cast<size_t>(i - 1)] = parent[static_cast<size_t>(i)][static_cast<size_t>(choice[static_cast<size_t>(i)])];
    // the pieces between the chosen ends, each lifted onto the end of the path before it
    Samples path;
    bool failed = false;
    for (int i = 0; i < n && !failed; ++i) {
      const auto& t = *tables[static_cast<size_t>(i)];
      const auto& e = edges[static_cast<size_t>(i)];
      const int a = choice[static_cast<size_t>(i)], b = choice[static_cast<size_t>(i + 1)];
      std::optional<Samples> seg;
      if (a == count(i)) seg = free_first[static_cast<size_t>(b)]->path;
      else if (b == count(i + 1)) seg = free_last[static_cast<size_t>(a)]->path;
      else {
        seg = sweep_subtask(p_, k0 + i, t.from[static_cast<size_t>(a)], t.to[static_cast<size_t>(b)], g[e].crossings);
        if (seg && p_.edge_of(k0 + i, p_.classify(k0 + i, *seg)) != e) seg.reset();
      }
      if (seg && !path.empty()) {
        lift_path_near(*seg, path.back().q, p_.angles());
        if ((seg->front().q - path.back().q).norm() > 1e-6) seg.reset();
      }
      if (!seg) {
        barred.insert({i, a, b});
        failed = true;
        continue;
      }
      append(path, *seg);
    }
    if (!failed) return path;
  }
  return std::nullopt;
}

BuiltPath RouteJoiner::build(const std::vector<RoadmapEdge>& route, int parity, int variant) {
  const int K = p_.subtasks();
  std::vector<const SubtaskClassData*> c(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) c[static_cast<size_t>(k)] = &data(k, route[static_cast<size_t>(k)]);
  auto used = [&](int k) { return k % 2 == parity && !c[static_cast<size_t>(k)]->optima.empty(); };
  std::vector<size_t> choice(static_cast<size_t>(K), 0);
  if (variant > 0) {
    int seen = 0;
    for (int k = 0; k < K; ++k)
      if (used(k) && c[static_cast<size_t>(k)]->optima.size() > 1 && ++seen == variant) choice[static_cast<size_t>(k)] = 1;
    if (seen < variant) {
      return {JoinStatus::kNoSuchVariant, std::nullopt};
    }
  }
  Samples path;
  for (int k = 0; k < K; ++k) {
    const auto& d = *c[static_cast<size_t>(k)];
    if (used(k)) {
      Samples seg = d.optima[choice[static_cast<size_t>(k)]].path;
      if (!path.empty()) {
        lift_path_near(seg, path.back().q, p_.angles());
        if ((seg.front().q - path.back().q).norm() > 1e-6) return {};
      }
      append(path, seg);
      continue;
    }
    const auto& s = p_.subtask(k);
    const bool next_used = k + 1 < K && used(k + 1);
    const JointVector* next_start = next_used ? &c[static_cast<size_t>(k + 1)]->optima[choice[static_cast<size_t>(k + 1)]].path.front().q : nullptr;
    std::optional<Samples> seg;
    const JointVector* fixed_start = p_.fixed_end(k, 0);
    const JointVector* fixed_end = p_.fixed_end(k, 1);
    if (path.empty()) {
      if (next_start && fixed_start) {  // (Sec. 3.5.3) joined to the fixed start
        seg = sweep_subtask(p_, k, *fixed_start, *next_start, d.key.crossings);
      } else if (next_start) {
        seg = free_path(p_, s.t1, *next_start, s.t0);
      } else if (!d.seeds.empty()) {
        seg = d.seeds.front();
      }
      if (seg && !(p_.classify(k, *seg) == d.key)) seg.reset();
    } else if (k == K - 1 && fixed_end) {  // (Sec. 3.5.3) joined to the fixed end
      seg = sweep_subtask(p_, k, path.back().q, *fixed_end, d.key.crossings);
      if (seg && !(p_.classify(k, *seg) == d.key)) seg.reset();
    } else if (k == K - 1) {
      seg = free_path(p_, s.t0, path.back().q, s.t1);
      if (seg && !(p_.classify(k, *seg) == d.key)) seg.reset();
    } else {
      if (!next_start && d.seeds.empty()) return {};
      const JointVector target = next_start ? *next_start : d.seeds.front().back().q;
      seg = sweep_subtask(p_, k, path.back().q, target, d.key.crossings);  // an inner sub-task: coregular at both ends
      if (seg && !(p_.classify(k, *seg) == d.key)) seg.reset();
    }
    if (!seg) return {};
    append(path, *seg);
  }
  return {JoinStatus::kJoined, std::move(path)};
}

}  // namespace bb::global
