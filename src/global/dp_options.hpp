#pragma once
// The options of the dynamic-programming baseline (the `dp` section of a config), also the grid of
// the bb-algorithm's DP priming (SolveOptions::prime_with_dp).

namespace bb::global {

struct DpOptions {
  int times = 201;
  double spacing = 0.02;         ///< W-arc length between samples of a self-motion manifold
  double max_joint_step = 0.5;   ///< rad per time step
  int search_seeds = 128;        ///< manifold search per time
  void validate() const;
};

}  // namespace bb::global
