# How many multi-start seeds reach the global optimum (issue 14): the 12-crossing task of Ch. 3
# (ch3_general, certified optimum 17.0833) and a generated 12-crossing task with a dwell, where the
# arm must change its elbow while the task stands still. The report's success curve draws N seeds
# without replacement from the 1000 run here.
#   build/app/bbplan sweep experiments/sweeps/multistart_success.yaml --out out/sweeps/multistart_success
#   paper-figs/sweep_report out/sweeps/multistart_success
name: multistart_success
base: ../ch3_general.yaml
tasks: {family: ch3_crossings, crossings: [12], count: 1, seed: 7, dwell: true}
methods:
  - {solve: {time_budget: 300, threads: 1}}
  - {multistart: {seeds: 1000, time_budget: 1800}}
  - dp
