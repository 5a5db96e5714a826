# The 1000-seed multi-start on the first task of each K of experiments/sweeps/scaling.yaml (the same
# task family and seed, so the same tasks), for the time-against-K plot's 1000-seed curve and the
# success probability up to N = 1000 (issue 14; docs/benchmarks.md). K = 16 and 24 left out: about
# 15 minutes each on this machine.
#   build/app/bbplan sweep experiments/sweeps/scaling_multistart1000.yaml --out out/sweeps/scaling_multistart1000
#   paper-figs/sweep_report out/sweeps/scaling_multistart1000
name: scaling_multistart1000
tasks: {family: ch3_crossings, crossings: [4, 8, 12], count: 1, seed: 1}
methods:
  - {multistart: {seeds: 1000, time_budget: 1200}}
  - {dp: {time_budget: 120}}
