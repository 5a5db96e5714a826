#!/usr/bin/env bash
# Command-line tests of bbplan: the Ch. 2 experiments run and write complete outputs; bad input
# fails with exit code 2 and one line naming the offending key or value.
# usage: cli_test.sh BBPLAN SOURCE_DIR
set -u
bbplan=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*"; }

# A JSON reader that needs nothing beyond Python's standard library.
json_get() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {'d': d}))" "$1" "$2"; }

# 1. every experiment runs; summary.json has the documented keys; the path has no NaN
for cfg in "$src"/experiments/ch2_*.yaml; do
  name=$(basename "$cfg" .yaml)
  if "$bbplan" instantaneous "$cfg" --out "$work/$name" 2>"$work/$name.err"; then ok; else bad "$name exited $?: $(cat "$work/$name.err")"; continue; fi
  for key in status t_end max_task_error cost events; do
    [ "$(json_get "$work/$name/summary.json" "'$key' in d")" = True ] && ok || bad "$name: summary.json lacks $key"
  done
  grep -qiE 'nan|inf' "$work/$name/path.csv" && bad "$name: path.csv has a non-finite value" || ok
  [ "$(head -1 "$work/$name/path.csv" | cut -d, -f1)" = t ] && ok || bad "$name: path.csv header"
  ls -a "$work/$name" | grep -q '\.tmp' && bad "$name: a temporary file was left" || ok
done
[ "$(json_get "$work/ch2_5r_general_joint/summary.json" "d['status']")" = terminated ] && ok || bad "5R joint run should terminate"
[ "$(json_get "$work/ch2_5r_general_joint/summary.json" "[e['coordinate'] for e in d['events']]")" = "['qc3', 'qc3']" ] && ok || bad "5R joint events"
[ "$(json_get "$work/ch2_5r_general_actuator/summary.json" "d['status']")" = completed ] && ok || bad "5R actuator run should complete"

# 2. eval prints the maps
"$bbplan" eval "$src/experiments/ch2_3r_vsa_push.yaml" --q 1.8,-2.6,0.75,0.19,0.07,5.9 --t 0.5 >"$work/eval.json" 2>&1 && ok || bad "eval exited non-zero: $(cat "$work/eval.json")"
[ "$(json_get "$work/eval.json" "sorted(d.keys())")" = "['J', 'J_phi', 'W', 'f', 'h', 't', 'x', 'xdot']" ] && ok || bad "eval keys: $(cat "$work/eval.json" | head -3)"
[ "$(json_get "$work/eval.json" "(len(d['J']), len(d['J'][0]))")" = "(5, 6)" ] && ok || bad "eval J shape"

# 3. the Ch. 3 and Ch. 4 tools
ch3="$src/experiments/ch3_task1.yaml"
"$bbplan" selfmotion "$ch3" --t 0 --q 0.9,-1.2,-1.5 --out "$work/sm" 2>/dev/null && ok || bad "selfmotion exited non-zero"
[ "$(json_get "$work/sm/summary.json" "(d['closed'], d['stops']['forward']['reason'], d['max_task_error'] < 1e-8, d['length'] > 0)")" = "(True, 'closed', True, True)" ] && ok || bad "selfmotion summary: $(head -c 300 "$work/sm/summary.json")"
[ "$(head -1 "$work/sm/selfmotion.csv")" = "psi,q1,q2,q3" ] && ok || bad "selfmotion.csv header"
"$bbplan" connect "$ch3" --from 0:0.9,-1.2,-1.5 --to 1:0.93,-1.12,-2.92 --via 0.5:1,-1,-1.5 --out "$work/cn" 2>/dev/null && ok || bad "connect exited non-zero"
[ "$(json_get "$work/cn/summary.json" "(d['met'], d['gap'] < 1e-6, d['max_task_error'] < 1e-8, d['cost'] > 0)")" = "(True, True, True, True)" ] && ok || bad "connect summary: $(head -c 300 "$work/cn/summary.json")"
"$bbplan" surface "$src/experiments/ch3_task2.yaml" --times 5 --samples 8 --out "$work/sf" 2>/dev/null && ok || bad "surface exited non-zero"
[ "$(json_get "$work/sf/summary.json" "[p['paths'] for p in d['per_time']]")" = "[1, 2, 2, 1, 1]" ] && ok || bad "surface counts: $(json_get "$work/sf/summary.json" "[p['paths'] for p in d['per_time']]")"
"$bbplan" boundary "$src/experiments/ch4_crank_gamma2.yaml" --out "$work/bd" 2>/dev/null && ok || bad "boundary exited non-zero"
# Sec. 4.2-4.3 and Table 4.1: the crank's coregular values, end paths and sampled classes
"$bbplan" manifolds "$src/experiments/ch4_crank_gamma2.yaml" --times 21 --psi 64 --out "$work/mf" 2>/dev/null && ok || bad "manifolds exited non-zero"
[ "$(json_get "$work/mf/summary.json" "(d['coregular_count'], len(d['start_paths']), d['sampled_classes']['routes_elbow_up'], d['sampled_classes']['cyclic_routes_elbow_up'], d['sampled_classes']['converged'])")" = "(8, 4, 9.0, 5.0, True)" ] && ok || bad "manifolds summary: $(json_get "$work/mf/summary.json" "d['sampled_classes']")"
[ "$(head -1 "$work/mf/surface.csv")" = "t,elbow,psi,manifold,qc1,qc2,qc3" ] && ok || bad "manifolds surface.csv header"
[ "$(json_get "$work/mf/summary.json" "(d['roadmap']['routes_elbow_up'], d['roadmap']['cyclic_routes_elbow_up'], d['roadmap']['agrees_with_sampled_classes'], len(d['roadmap']['inconsistencies']))")" = "(9.0, 5.0, True, 0)" ] && ok || bad "manifolds roadmap: $(json_get "$work/mf/summary.json" "d['roadmap']['inconsistencies']")"
grep -q "^digraph rikc_roadmap" "$work/mf/roadmap.dot" && ok || bad "manifolds roadmap.dot"
# the Ch. 4 solve on the crank (Sec. 4.6): certified at 7.9077 (converged in the nodes; the thesis's
# 7.90 is its own discretisation, docs/reproduction.md), the same on both elbows
"$bbplan" solve "$src/experiments/ch4_crank_gamma2.yaml" --out "$work/s4" --quiet 2>/dev/null && ok || bad "solve of the crank exited non-zero"
[ "$(json_get "$work/s4/summary.json" "(d['certified'], abs(d['best_cost'] - 7.9077) < 2e-3, round(d['best_by_elbow']['up']['cost'], 5) == round(d['best_by_elbow']['down']['cost'], 5), d['routes_total'], d['bound_violations'])")" = "(True, True, True, 10, 0)" ] && ok || bad "solve of the crank: $(json_get "$work/s4/summary.json" "(d['certified'], d['best_cost'], d['routes_total'])")"
[ "$(head -1 "$work/s4/best_path.csv" | cut -d, -f1-2)" = "t,qp1" ] && ok || bad "solve of the crank: best_path.csv header $(head -1 "$work/s4/best_path.csv")"
# the multi-start baseline on the crank (periodic ends: seeds closed by the bi-directional planner)
"$bbplan" multistart "$src/experiments/ch4_crank_gamma2.yaml" --seeds 4 --out "$work/m4" --quiet 2>/dev/null && ok || bad "multistart of the crank exited non-zero"
[ "$(json_get "$work/m4/summary.json" "(d['seeds'], d['completed'], abs(d['best_cost'] - 7.9077) < 2e-3, d['best_route'].endswith('turns 0 0 0'))")" = "(4, 4, True, True)" ] && ok || bad "multistart of the crank: $(json_get "$work/m4/summary.json" "(d['seeds'], d['completed'], d['best_cost'], d['best_route'])")"
# the DP baseline on the crank (periodic ends: the cheapest cycle on the grid, then deformed)
"$bbplan" dp "$src/experiments/ch4_crank_gamma2.yaml" --out "$work/dp4" --quiet 2>/dev/null && ok || bad "dp of the crank exited non-zero"
[ "$(json_get "$work/dp4/summary.json" "(d['deformed'], abs(d['best_cost'] - 7.9077) < 2e-3, d['grid_cost'] >= d['best_cost'], d['route'].endswith('turns 0 0 0'))")" = "(True, True, True, True)" ] && ok || bad "dp of the crank: $(json_get "$work/dp4/summary.json" "(d['deformed'], d['best_cost'], d['grid_cost'], d['route'])")"
# a solve its time budget stops before any route converged: exit 3, a complete summary with the
# infinite gap and best cost written as null, no best_path.csv
rc=0; "$bbplan" solve "$src/experiments/ch4_crank_gamma10.yaml" --out "$work/s10" --time-budget 2 --quiet 2>/dev/null || rc=$?
[ "$rc" = 3 ] && ok || bad "solve stopped by its budget: exit $rc, expected 3"
[ "$(json_get "$work/s10/summary.json" "(d['terminated'], d['gap'], d['best_cost'], d['certified'])")" = "(True, None, None, False)" ] && ok || bad "solve stopped by its budget: $(head -c 300 "$work/s10/summary.json")"
[ ! -e "$work/s10/best_path.csv" ] && ok || bad "solve stopped by its budget wrote best_path.csv"
[ "$(json_get "$work/bd/summary.json" "len(d['boundary_edges']) > 0 and all(e['end'] in ('task_end', 'premature_two_saturated', 'premature_tangency', 'joint_limit_bifurcation') for e in d['boundary_edges'])")" = True ] && ok || bad "boundary summary"
"$bbplan" instantaneous "$ch3" --out "$work/di" 2>/dev/null && "$bbplan" deform "$ch3" --initial "$work/di/path.csv" --out "$work/df" 2>/dev/null && ok || bad "deform exited non-zero"
[ "$(json_get "$work/df/summary.json" "(d['converged'], d['cost'] <= d['cost_initial'], d['max_task_error'] < 1e-4, d['task_error'] <= 1e-9, d['nodes'] >= 21, all(k in d for k in ('iterations', 'at_bound', 'seconds')))")" = "(True, True, True, True, True, True)" ] && ok || bad "deform summary: $(head -c 400 "$work/df/summary.json")"
expect_cli_error() {  # description, regex, command...
  local desc=$1 regex=$2
  shift 2
  "$@" >/dev/null 2>"$work/e.err"
  local rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$work/e.err")" -eq 1 ] && grep -qE "$regex" "$work/e.err"; then ok; else bad "$desc: exit $rc, '$(cat "$work/e.err")'"; fi
}
expect_cli_error "selfmotion with a short --q" '^bbplan: error: --q: expected 3' "$bbplan" selfmotion "$ch3" --t 0 --q 1,2 --out "$work/x1"
expect_cli_error "selfmotion at t > 1" '^bbplan: error: --t: expected a time in \[0, 1\]' "$bbplan" selfmotion "$ch3" --t 1.5 --q 1,2,3 --out "$work/x2"
expect_cli_error "manifolds of a rigid arm" "^bbplan: error: manifolds: needs a particle_planar task with compliance" "$bbplan" manifolds "$ch3" --out "$work/x2m"
expect_cli_error "manifolds with one time" "^bbplan: error: --times: expected 2 to 100000, got 1" "$bbplan" manifolds "$src/experiments/ch4_crank_gamma2.yaml" --times 1 --out "$work/x3m"
expect_cli_error "connect without a time" "^bbplan: error: --from: expected t:q1,q2" "$bbplan" connect "$ch3" --from 0.9,-1.2,-1.5 --to 1:1,1,1 --out "$work/x3"
expect_cli_error "connect backward" "^bbplan: error: --to: its time must come after" "$bbplan" connect "$ch3" --from 1:0.9,-1.2,-1.5 --to 0:1,1,1 --out "$work/x4"
printf 't,q1,q2\n0,1,2\n' >"$work/short.csv"
expect_cli_error "deform with a path lacking a coordinate" "^bbplan: error: .*short.csv: no column 'q3'" "$bbplan" deform "$ch3" --initial "$work/short.csv" --out "$work/x6"
expect_cli_error "surface with one time" "^bbplan: error: --times: expected at least 2" "$bbplan" surface "$ch3" --times 1 --out "$work/x5"
expect_cli_error "solve with negative threads" "^bbplan: error: --threads: expected 0 \\(every core\\) or more threads" "$bbplan" solve "$ch3" --threads -1 --out "$work/x5t"
# issue 12: sizes, empty and trailing items, non-finite numbers, --out checked before computing,
# a stdout that cannot be written, and an expression of 100,000 signs (once a stack overflow)
expect_cli_error "surface with 1e9 times" "^bbplan: error: --times: expected at most 100000" "$bbplan" surface "$ch3" --times 1000000000 --out "$work/x7"
expect_cli_error "a trailing comma in --q" "^bbplan: error: --q: an empty coordinate in '1,2,3,'" "$bbplan" eval "$ch3" --q 1,2,3,
expect_cli_error "nan in --q" "^bbplan: error: --q: 'nan' is not a finite number" "$bbplan" eval "$ch3" --q nan,1,1
expect_cli_error "an empty --out" "^bbplan: error: --out: expected a folder, got an empty name" "$bbplan" instantaneous "$ch3" --out ""
touch "$work/a_file"
expect_cli_error "--out naming a file" "^bbplan: error: --out: '.*a_file' exists and is not a folder" "$bbplan" solve "$ch3" --out "$work/a_file"
expect_cli_error "--out under a file" "^bbplan: error: --out: cannot create the folder '.*a_file/sub'" "$bbplan" instantaneous "$ch3" --out "$work/a_file/sub"
# a config byte sequence that is not UTF-8 (found by fuzz/config; summary.json is UTF-8): exit 1 before
expect_cli_error "a name that is not UTF-8" "^bbplan: error: name: the text is not valid UTF-8" "$bbplan" instantaneous "$src/fuzz/regressions/config/invalid-utf8-name.yaml" --out "$work/x9"
if [ -w /dev/full ]; then
  "$bbplan" eval "$ch3" --q 0.9,-1.2,-1.5 >/dev/full 2>"$work/e.err"
  rc=$?
  if [ $rc -eq 2 ] && grep -q "^bbplan: error: stdout: the output could not be written" "$work/e.err"; then ok; else bad "eval > /dev/full: exit $rc"; fi
fi
# command-line errors: one line, exit 2, the unknown command named (CLI11 exited 104-114 in two lines)
expect_cli_error "an unknown command" "^bbplan: error: unknown command 'frobnicate'" "$bbplan" frobnicate "$ch3"
expect_cli_error "a missing config" "^bbplan: error: config is required" "$bbplan" solve --quiet
expect_cli_error "letters for a number" "^bbplan: error: Could not convert: --times = abc" "$bbplan" surface "$ch3" --times abc --out "$work/x9"
# joint limits that cut the solution space away: said, with the limits and the seeds key
cat >"$work/limited.yaml" <<'YAML'
robot: {links: [0.4, 1/3, 4/15], joint_limits_deg: [[-0.5, 0.5], [-0.5, 0.5], [-0.5, 0.5]]}
task: {space: particle_planar, motion: {type: linear, start: [0.6, 0.1], end: [0.5, 0.2]}}
start: {angles: [0, 0, 0], projection_tolerance: 10}
YAML
expect_cli_error "limits that cut every manifold away" "^bbplan: error: roadmap: found 0 self-motion manifolds at t = 0.000000, W-sheet 4 has 1: the task is infeasible there, no configuration realising it lies within the joint limits \\(q[123] in \\[-0.008727, 0.008727\\] excludes 100% of 256" "$bbplan" roadmap "$work/limited.yaml" --out "$work/x8"
"$bbplan" eval "$ch3" --q "$(printf '%*s' 100000 '' | tr ' ' -)0.9,-1.2,-1.5" >"$work/signs.out" 2>&1
rc=$?
if [ $rc -eq 0 ]; then ok; else bad "100,000 minus signs: exit $rc"; fi

# 4. bad input: exit 2, one line on stderr, matching the offending key or value
base="$src/experiments/ch2_3r_vsa_push.yaml"
expect_error() {  # description, config text, command..., regex last
  local desc=$1 text=$2 regex=$3
  printf '%s\n' "$text" >"$work/bad.yaml"
  "$bbplan" instantaneous "$work/bad.yaml" --out "$work/bad" 2>"$work/bad.err" >/dev/null
  local rc=$?
  local lines
  lines=$(wc -l <"$work/bad.err")
  if [ $rc -ne 2 ]; then bad "$desc: exit $rc, expected 2 ($(cat "$work/bad.err"))"; return; fi
  if [ "$lines" -ne 1 ]; then bad "$desc: expected one line, got $lines: $(cat "$work/bad.err")"; return; fi
  if ! grep -qE "$regex" "$work/bad.err"; then bad "$desc: '$(cat "$work/bad.err")' does not match '$regex'"; return; fi
  [ -e "$work/bad/summary.json" ] && { bad "$desc: wrote a summary"; return; }
  ok
}
cfg=$(cat "$base")
expect_error "non-positive-definite task compliance" "${cfg/lambda2: 0.1/lambda2: -0.1}" '^bbplan: error: task.compliance: not positive definite at t = 0'
expect_error "unreachable task point" "${cfg/end: \[0.7, 0.15\]/end: [1.2, 0.15]}" '^bbplan: error: task.motion: the point \(0.98.*, 0.15\) at t = 0.7.* is out of reach \(distance 1.0.* > reach 1\)'
expect_error "start far off the task" "${cfg/angles_deg: \[106, -149, 42.9\]/angles_deg: [136, -149, 42.9]}" '^bbplan: error: start: the configuration is .* from the task at t = 0'
expect_error "compliance outside its limits" "${cfg/compliances: \[0.187, 0.0676, 5.86\]/compliances: [0.187, 0.0676, 12]}" '^bbplan: error: start.compliances\[2\]: 12 is outside the compliance limits'
expect_error "unknown key" "${cfg/criterion: actuator/critrion: actuator}" '^bbplan: error: planner.critrion: unknown key'
expect_error "wrong type" "${cfg/links: \[0.46, 0.43, 0.11\]/links: long}" '^bbplan: error: robot.links: expected a list of numbers'
expect_error "missing file" "" '^bbplan: error: .*expected a YAML mapping'
"$bbplan" instantaneous "$work/does-not-exist.yaml" --out "$work/x" 2>"$work/x.err"; [ $? -eq 2 ] && grep -q "cannot open" "$work/x.err" && ok || bad "missing config file"
"$bbplan" eval "$base" --q 1,2 2>"$work/e.err" >/dev/null; [ $? -eq 2 ] && grep -q -- "--q: expected 6" "$work/e.err" && ok || bad "eval with a short --q: $(cat "$work/e.err")"

# 5. global planning (Ch. 3): roadmap, solve, and the two baselines
gen="$src/experiments/ch3_general.yaml"
t2="$src/experiments/ch3_task2.yaml"
"$bbplan" roadmap "$gen" --out "$work/rm" 2>/dev/null && ok || bad "roadmap run"
[ "$(json_get "$work/rm/summary.json" "(d['homotopy_classes'], d['homotopy_classes_traversal'], len(d['coregular_times']), d['nodes'], d['edges'])")" = "(4556250, 4556250, 12, 26, 90)" ] && ok || bad "roadmap counts: $(head -c 300 "$work/rm/summary.json")"
[ "$(json_get "$work/rm/summary.json" "' '.join(d['subtasks'])")" = "S1 C2 C1 C2 C1 C2 C1 C2 C1 C2 C1 C2 T1" ] && ok || bad "roadmap sub-tasks"
grep -q "^digraph" "$work/rm/roadmap.dot" && head -1 "$work/rm/node_paths.csv" | grep -q "^layer,branch,t,psi,q1,q2,q3" && ok || bad "roadmap.dot / node_paths.csv"
# fixed and periodic ends: the roadmaps of their experiments
"$bbplan" roadmap "$src/experiments/ch3_task1_fixed.yaml" --out "$work/rmf" 2>/dev/null && ok || bad "roadmap with fixed ends"
[ "$(json_get "$work/rmf/summary.json" "(d['boundary'], ' '.join(d['subtasks']), d['homotopy_classes'], d['homotopy_classes_traversal'])")" = "('fixed', 'S1(q0) T2(qf)', 9, 9)" ] && ok || bad "fixed-end roadmap: $(head -c 300 "$work/rmf/summary.json")"
"$bbplan" roadmap "$src/experiments/ch3_periodic_circle.yaml" --out "$work/rmp" 2>/dev/null && ok || bad "roadmap with periodic ends"
[ "$(json_get "$work/rmp/summary.json" "(d['boundary'], d['closed'], ' '.join(d['subtasks']), d['homotopy_classes'], d['homotopy_classes_traversal'], 0 < d['time_shift'] < 1)")" = "('periodic', True, 'C2 C1', 18, 18, True)" ] && ok || bad "periodic roadmap: $(head -c 300 "$work/rmp/summary.json")"
"$bbplan" solve "$t2" --out "$work/solve" --quiet 2>/dev/null && ok || bad "solve run"
[ "$(json_get "$work/solve/summary.json" "all(k in d for k in ['best_cost', 'homotopy_classes', 'promising_classes', 'deformed_classes', 'lower_bound', 'local_optima', 'seconds', 'gap', 'certified'])")" = True ] && ok || bad "solve summary keys"
[ "$(json_get "$work/solve/summary.json" "(d['homotopy_classes'], d['certified'], d['best_cost'] == min(o['cost'] for o in d['local_optima']), 'total' in d['seconds'])")" = "(6, True, True, True)" ] && ok || bad "solve summary: $(head -c 400 "$work/solve/summary.json")"
head -1 "$work/solve/best_path.csv" | grep -q "^t," && ok || bad "solve best_path.csv"
"$bbplan" multistart "$t2" --seeds 4 --out "$work/ms" --quiet 2>/dev/null && ok || bad "multistart run"
[ "$(json_get "$work/ms/summary.json" "(d['seeds'], len(d['costs']) <= 4, d['best_cost'] >= $(json_get "$work/solve/summary.json" "d['best_cost']") * (1 - 1e-6), len(d['distinct_optima']) >= 1)")" = "(4, True, True, True)" ] && ok || bad "multistart summary: $(head -c 300 "$work/ms/summary.json")"
printf '%s\ndp: {times: 21, spacing: 0.08}\n' "$(cat "$t2")" >"$work/dp.yaml"
"$bbplan" dp "$work/dp.yaml" --out "$work/dp" 2>/dev/null && ok || bad "dp run"
[ "$(json_get "$work/dp/summary.json" "(d['times'], d['best_cost'] > 0, d['grid_cost'] > 0, 'deformed' in d['costs'])")" = "(21, True, True, True)" ] && ok || bad "dp summary: $(head -c 300 "$work/dp/summary.json")"
sed 's/boundary: periodic/boundary: fixed/' "$src/experiments/ch4_crank_gamma2.yaml" >"$work/crank_fixed.yaml"
expect_cli_error "a Ch. 4 solve with fixed ends and no end" '^bbplan: error: end: required by deform.boundary fixed' "$bbplan" solve "$work/crank_fixed.yaml" --out "$work/x7f"
# both baselines with both ends fixed at the crank's start: 7.9394, the route solve's optimum with these ends
printf '%s\nend:\n  angles_deg: [42.26, -70.17, -72.79]\n  compliances: [0.0572, 0.146, 7.36]\n' "$(cat "$work/crank_fixed.yaml")" >"$work/crank_fixed_both.yaml"
"$bbplan" multistart "$work/crank_fixed_both.yaml" --seeds 4 --out "$work/m4f" --quiet 2>/dev/null && "$bbplan" dp "$work/crank_fixed_both.yaml" --out "$work/dp4f" --quiet 2>/dev/null && ok || bad "the baselines with fixed crank ends exited non-zero"
[ "$(json_get "$work/m4f/summary.json" "abs(d['best_cost'] - 7.9394) < 2e-3")" = True ] && [ "$(json_get "$work/dp4f/summary.json" "abs(d['best_cost'] - 7.9394) < 2e-3")" = True ] && ok || bad "the baselines with fixed crank ends: $(json_get "$work/m4f/summary.json" "d['best_cost']") $(json_get "$work/dp4f/summary.json" "d['best_cost']")"
expect_cli_error "solve without a bifurcation model" '^bbplan: error: roadmap: no bifurcation model for a 5-joint chain' "$bbplan" solve "$src/experiments/ch2_5r_particle_actuator.yaml" --out "$work/x7"
printf '%s\nbb: {samples_per_nodes: 3}\n' "$(cat "$src/experiments/ch3_task3.yaml")" >"$work/badbb.yaml"
expect_cli_error "unknown bb key" '^bbplan: error: bb.samples_per_nodes: unknown key' "$bbplan" solve "$work/badbb.yaml" --out "$work/x8"
printf '%s\ndeform: {boundary: fixed}\n' "$(cat "$t2")" >"$work/fixed.yaml"
expect_cli_error "solve with fixed ends and no end" '^bbplan: error: end: required by deform.boundary fixed' "$bbplan" solve "$work/fixed.yaml" --out "$work/x9"
expect_cli_error "multistart with fixed ends" '^bbplan: error: deform.boundary: the multi-start baseline supports free task ends' "$bbplan" multistart "$src/experiments/ch3_task1_fixed.yaml" --seeds 2 --out "$work/x9"
printf '%s\ndeform: {boundary: periodic}\n' "$(cat "$t2")" >"$work/periodic.yaml"
expect_cli_error "solve with periodic ends on an open task" '^bbplan: error: deform.boundary: periodic ends need a cyclic task' "$bbplan" solve "$work/periodic.yaml" --out "$work/x9"
[ -e "$work/x9/summary.json" ] && bad "a refused solve wrote a summary" || ok
printf '%s\nbb: {bound_window: 0}\n' "$(cat "$src/experiments/ch3_task3.yaml")" >"$work/badwindow.yaml"
expect_cli_error "bb.bound_window out of range" '^bbplan: error: bb.bound_window: expected 1' "$bbplan" solve "$work/badwindow.yaml" --out "$work/x10"
[ "$(json_get "$work/solve/summary.json" "(d['window_bounds']['window'], d['promising_after_window_bounds'] <= d['promising_classes'], d['unsearched'] == [])")" = "(3, True, True)" ] && ok || bad "solve summary: window bounds"

echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
