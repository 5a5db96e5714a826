# The Ch. 4 solve on crank variants nobody drew (issue 13): the sweep family ch4_crank (seed 3),
# gamma log-uniform in [1, 2.5], where the bb-algorithm on the 3R-VSA's roadmap certifies today
# (docs/reproduction.md, the Ch. 4 solve), each solved with the log- and the linear-compliance
# spline of the deformation (deform.compliance_spline) and a budget of 150 s; the instantaneous path
# for comparison.
#   build/app/bbplan sweep experiments/sweeps/ch4_cranks.yaml --out out/sweeps/ch4_cranks
#   paper-figs/sweep_report out/sweeps/ch4_cranks
name: ch4_cranks
tasks: {family: ch4_crank, count: 8, seed: 3, aspect_ratio: [1, 2.5]}
methods:
  - {solve: {time_budget: 150, threads: 1}}
  - {solve: {time_budget: 150, threads: 1, deform.compliance_spline: linear}}
  - instantaneous
