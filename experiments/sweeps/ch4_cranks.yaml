# The Ch. 4 solve on crank variants nobody drew (issue 13): the sweep family ch4_crank (seed 3),
# gamma log-uniform in [1, 20], each solved by the bb-algorithm on the 3R-VSA's roadmap with the
# deformation's automatic form (the default) and with the sparse form alone (deform.form: sparse,
# the form before session 14), budgets of 300 s; the multi-start baseline with 20 seeds, the DP
# baseline and the instantaneous path for comparison.
#   build/app/bbplan sweep experiments/sweeps/ch4_cranks.yaml --out out/sweeps/ch4_cranks --jobs 2
#   paper-figs/sweep_report out/sweeps/ch4_cranks
name: ch4_cranks
tasks: {family: ch4_crank, count: 4, seed: 3, aspect_ratio: [1, 20]}
methods:
  - {solve: {time_budget: 300, threads: 1}}
  - {solve: {time_budget: 300, threads: 1, deform.form: sparse}}
  - {multistart: {seeds: 20, time_budget: 300}}
  - dp
  - instantaneous
