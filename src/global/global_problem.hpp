#pragma once
// The pieces every step of the bb-algorithm and its baselines share: the arm, the task, the arm's
// bifurcation model, the bb-roadmap (Step 1) and the classification of sub-task joint paths into
// roadmap edges.
#include <array>
#include <compare>
#include <cstdint>
#include <map>
#include <optional>
#include <tuple>
#include <vector>

#include "global/joint_path.hpp"
#include "deform/reduced_deformation.hpp"
#include "roadmap/roadmap_builder.hpp"

namespace bb::global {

using RoadmapEdge = roadmap::RoadmapGraph::edge_descriptor;

class GlobalProblem {
 public:
  /// Keeps references to all four; they must outlive the problem.
  GlobalProblem(const rikc::PlanarChain& chain, const rikc::TaskManipulationPath& task,
                const roadmap::BifurcationModel& model, const roadmap::Roadmap& roadmap, rikc::Criterion criterion);

  const rikc::PlanarChain& chain;
  const rikc::TaskManipulationPath& task;
  const roadmap::BifurcationModel& model;
  const roadmap::Roadmap& roadmap;
  const rikc::Criterion criterion;

  [[nodiscard]] int subtasks() const { return static_cast<int>(roadmap.subtasks.size()); }
  [[nodiscard]] const roadmap::Subtask& subtask(int k) const { return roadmap.subtasks[static_cast<size_t>(k)]; }
  [[nodiscard]] int angles() const { return chain.kinematic_joints(); }

  /// The deformation boundary of a path over sub-tasks k0..k1 with free ends where the task has none:
  /// an end of the range on a fixed task end stays (kFixedStart, kFixedEnd, kFixed), else it moves.
  [[nodiscard]] deform::PathBoundary boundary_of(int k0, int k1) const;
  /// The fixed configuration at the start (end = 0) or end (1) of sub-task k, or nullptr.
  [[nodiscard]] const JointVector* fixed_end(int k, int end) const;

  /// The class of a path over sub-task k (samples in task time), see roadmap::classify_subtask_path.
  [[nodiscard]] roadmap::SubtaskClass classify(int k, const Samples& samples);
  /// The roadmap edge of a class, if it is one.
  [[nodiscard]] std::optional<RoadmapEdge> edge_of(int k, const roadmap::SubtaskClass& c) const;
  /// The route of a complete path: one edge per sub-task, or nullopt if a segment is no edge.
  [[nodiscard]] std::optional<std::vector<RoadmapEdge>> route_of(const Samples& path);
  /// A path's piece over [t0, t1] as an initial path (joint_path.hpp's piece_of) with its ends on
  /// the task: an end interpolated between samples is projected onto x(t0), x(t1); nullopt when a
  /// projection fails (Step 5's bound repair deforms a witness's pieces).
  [[nodiscard]] std::optional<Samples> piece_on_task(const Samples& path, double t0, double t1) const;
  /// "S 1a 2a[+1,0] 3b ... T": the nodes of a route with the crossings of each edge.
  [[nodiscard]] std::string route_text(const std::vector<RoadmapEdge>& route) const;

  /// The self-motion path at task time t through connection path `landmark` of `sheet`
  /// (model.connection_configuration), traced by `tracer` the first time it is asked for and kept:
  /// the sweeps of Step 2 and of Step 5's window seeds and least-travel chains trace the same
  /// circles at the same times again and again. Throws as tracer.trace does (and keeps nothing then).
  /// Not thread-safe (the tracer is not).
  const selfmotion::SelfMotionPath& connection_self_motion(int sheet, int landmark, double t);
  [[nodiscard]] long connection_self_motions_traced() const { return static_cast<long>(connection_paths_.size()); }

  /// A sweep planned over sub-task k (subtask_classes.hpp's sweep_subtask) kept by its arguments
  /// (their bit patterns), so that a sweep asked for again is not planned again (Step 5's window
  /// seeds, least-travel chains and joins ask for the same ones; on ch3_general half of them are
  /// repeats). Up to kKeptSweepSamples samples in all (about 300 bytes each); beyond them every
  /// sweep is planned. Off where nothing asks twice (keep_sweeps = false: Steps 2-3). Not thread-safe.
  struct SweepKey {
    int k = 0;
    std::array<int, 2> crossings{};
    std::vector<std::uint64_t> bits;  // end_fraction, qa, qb
    auto operator<=>(const SweepKey&) const = default;
  };
  static constexpr size_t kKeptSweepSamples = 400000;
  bool keep_sweeps = true;
  [[nodiscard]] const Samples* kept_sweep(const SweepKey& key) const;
  void keep_sweep(SweepKey key, const Samples& path);
  [[nodiscard]] long sweeps_kept() const { return static_cast<long>(sweeps_.size()); }

  selfmotion::SelfMotionTracer tracer;  ///< for orientations and self-motion paths (not thread-safe)
  /// The solve's termination condition: every deformation and connection of its steps polls it, so
  /// a budget ends the solve inside the step it is in (their results then count as not converged).
  TerminationCondition stop;

 private:
  std::map<std::tuple<int, int, double>, selfmotion::SelfMotionPath> connection_paths_;
  std::map<SweepKey, Samples> sweeps_;
  size_t sweep_samples_ = 0;
};

}  // namespace bb::global
