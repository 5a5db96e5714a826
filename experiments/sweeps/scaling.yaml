# How the bb-algorithm's time grows with the number of coregular crossings K, against the
# multi-start and DP baselines (issue 14; docs/benchmarks.md). Three random tasks per K of the
# Ch. 3 arm (task family ch3_crossings, seed 1, free ends). Each run has a budget of 120 s: a solve
# that ends by it is a `timeout` row with its best cost and gap so far.
#   build/app/bbplan sweep experiments/sweeps/scaling.yaml --out out/sweeps/scaling
#   paper-figs/sweep_report out/sweeps/scaling
name: scaling
tasks: {family: ch3_crossings, crossings: [4, 8, 12, 16, 24], count: 3, seed: 1}
methods:
  - {solve: {time_budget: 120, threads: 1}}
  - {multistart: {seeds: 100, time_budget: 120}}
  - {dp: {time_budget: 120}}
