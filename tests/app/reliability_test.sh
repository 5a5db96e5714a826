#!/usr/bin/env bash
# Reliability guarantees of bbplan (docs/reliability.md), each checked on the command line:
#  - budgets: every long command given --time-budget 1 ends within the documented margin (the budget
#    plus 1 s) with a labelled result;
#  - certificates: a solve stopped before any class was deformed claims no certificate;
#  - singular and infeasible input: named, exit 2, one line;
#  - run folders: one run's files replace another's whole; a kill -9 at any moment leaves either the
#    earlier complete run or the new one, never a mix; what a killed run left is removed by the next.
# usage: reliability_test.sh BBPLAN SOURCE_DIR
set -u
bbplan=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*"; }
json_get() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2], {'d': d}))" "$1" "$2"; }
now() { date +%s.%N; }
elapsed_below() { python3 -c "import sys; sys.exit(0 if float(sys.argv[2]) - float(sys.argv[1]) < float(sys.argv[3]) else 1)" "$@"; }

ch3="$src/experiments/ch3_task1.yaml"
general="$src/experiments/ch3_general.yaml"

# A complete run folder: summary.json lists every other file, nothing else is there, no hidden
# staging folder is left beside it.
complete_run() {  # dir
  local dir=$1
  [ -f "$dir/summary.json" ] || return 1
  python3 - "$dir" <<'EOF' || return 1
import json, os, sys
d = sys.argv[1]
s = json.load(open(os.path.join(d, "summary.json")))
listed = set(s["files"]) | {"summary.json"}
present = set(os.listdir(d))
sys.exit(0 if listed == present else 1)
EOF
}

# 1. budgets: --time-budget B (1 s unless BUDGET says otherwise) ends within B + 1 s, with a
# labelled summary
budget_case() {  # name, expected status regex (of summary['stop'] or ['status']), command...
  local name=$1 expect=$2 budget=${BUDGET:-1}
  shift 2
  local t0 t1
  t0=$(now)
  "$@" --time-budget "$budget" --out "$work/budget_$name" >/dev/null 2>"$work/budget_$name.err"
  local rc=$?
  t1=$(now)
  if elapsed_below "$t0" "$t1" "$(python3 -c "print($budget + 1.0)")"; then ok; else
    bad "$name with --time-budget $budget took $(python3 -c "print(round($t1 - $t0, 2))") s"
  fi
  if [ $rc -eq 0 ] || [ $rc -eq 3 ]; then ok; else bad "$name with a budget exited $rc: $(tail -1 "$work/budget_$name.err")"; fi
  if complete_run "$work/budget_$name" && grep -qE "$expect" "$work/budget_$name/summary.json"; then ok; else
    bad "$name with a budget: summary.json missing or not labelled ($expect)"
  fi
}
budget_case solve '"stop_reason": "time budget"' "$bbplan" solve "$general" --quiet
budget_case solve_fixed '"stop_reason": "time budget"' "$bbplan" solve "$src/experiments/ch3_four_crossings_fixed.yaml" --quiet
budget_case multistart '"stop_reason": "time budget"' "$bbplan" multistart "$general" --seeds 1000 --quiet
# (DP takes about 0.9 s on ch3_general since session 21: a budget of 1 s would not stop it)
BUDGET=0.2 budget_case dp '"terminated": true|"status": "terminated"' "$bbplan" dp "$general" --quiet
"$bbplan" instantaneous "$general" --out "$work/general_path" 2>/dev/null
# a deformation of 161 nodes takes about 0.17 s (0.6 s before sessions 8-19): a budget of 0.05 s
# stops it inside (Ipopt's intermediate callback, or the tracing between its rounds)
t0=$(now)
"$bbplan" deform "$general" --initial "$work/general_path/path.csv" --time-budget 0.05 --out "$work/budget_deform" 2>/dev/null
rc=$?
t1=$(now)
elapsed_below "$t0" "$t1" 1.2 && ok || bad "deform with --time-budget 0.05 took $(python3 -c "print(round($t1 - $t0, 2))") s"
if [ $rc -eq 3 ] || { [ $rc -eq 0 ] && [ "$(json_get "$work/budget_deform/summary.json" "d['status']")" = terminated ]; }; then ok; else
  bad "deform stopped by its budget: exit $rc, status not 'terminated'"
fi

# the roadmap (0.1 s on the Ch. 3 arm) stopped at once: exit 3 and a summary saying so
"$bbplan" roadmap "$general" --time-budget 0.001 --out "$work/budget_roadmap" 2>/dev/null
rc=$?
if [ $rc -eq 3 ] && complete_run "$work/budget_roadmap" && [ "$(json_get "$work/budget_roadmap/summary.json" "d['status']")" = terminated ]; then ok; else
  bad "roadmap stopped by its budget: exit $rc"
fi

# 2. a solve stopped before any class was deformed certifies nothing (issue 12: it claimed a
#    certificate "without the classes every deformation left" with 0 classes deformed)
[ "$(json_get "$work/budget_solve/summary.json" "(d['certified'], d['certified_without_left'], d['deformed_classes'])")" = "(False, False, 0)" ] && ok ||
  bad "a 1 s solve claims a certificate: $(json_get "$work/budget_solve/summary.json" "(d['certified'], d['certified_without_left'], d['deformed_classes'])")"
grep -q "certified" "$work/budget_solve.err" && bad "a 1 s solve prints a certificate: $(tail -1 "$work/budget_solve.err")" || ok

# 3. a task that starts at full reach: the instantaneous planner names the singular start; the
#    solve obeys its budget (once 9.8 s for 5) and ends without an internal error
sed -e 's/start: \[0.6, 0.2\]/start: [1.0, 0.0]/' -e 's/angles: \[0.9, -1.2, -1.5\]/angles: [0, 0, 0]/' "$ch3" >"$work/singular.yaml"
"$bbplan" instantaneous "$work/singular.yaml" --out "$work/singular_inst" 2>"$work/e.err"
rc=$?
if [ $rc -eq 2 ] && [ "$(wc -l <"$work/e.err")" -eq 1 ] && grep -q "^bbplan: error: start: the start is singular at t = 0" "$work/e.err"; then ok; else
  bad "a singular start: exit $rc, '$(cat "$work/e.err")'"
fi
t0=$(now)
"$bbplan" solve "$work/singular.yaml" --time-budget 3 --quiet --out "$work/singular_solve" 2>"$work/e.err"
rc=$?
t1=$(now)
elapsed_below "$t0" "$t1" 4.0 && ok || bad "the singular task's solve with --time-budget 3 took $(python3 -c "print(round($t1 - $t0, 2))") s"
[ $rc -eq 0 ] || [ $rc -eq 3 ] && ok || bad "the singular task's solve exited $rc: $(tail -1 "$work/e.err")"

# 4. joint limits: an infeasible task point is called infeasible with the limit that cuts it away;
#    limits that cut the manifolds open are named as such (both were "raise the seeds")
limited() {  # limits yaml, out file
  sed -e '/^start:/,$d' -e "s|^  links:.*|&\n  joint_limits: $1|" "$ch3" >"$2"
}
limited "[[-0.01, 0.01], [-0.01, 0.01], [-0.01, 0.01]]" "$work/infeasible.yaml"
"$bbplan" solve "$work/infeasible.yaml" --quiet --out "$work/infeasible" 2>"$work/e.err"
rc=$?
if [ $rc -eq 2 ] && [ "$(wc -l <"$work/e.err")" -eq 1 ] && grep -qE "at t = 0\.0+, .*the task is infeasible there.*\((q1|q2|q3) in \[-0\.01" "$work/e.err"; then ok; else
  bad "an infeasible task: exit $rc, '$(cat "$work/e.err")'"
fi
limited "[null, [-2.5, 2.5], [-2.0, 2.0]]" "$work/cut_open.yaml"
"$bbplan" roadmap "$work/cut_open.yaml" --out "$work/cut_open" 2>"$work/e.err"
rc=$?
if [ $rc -eq 2 ] && grep -q "the joint limits cut its self-motion manifolds open" "$work/e.err"; then ok; else bad "limits cutting the manifolds open: exit $rc, '$(cat "$work/e.err")'"; fi
[ -z "$(ls -A "$work/infeasible" 2>/dev/null)" ] && ok || bad "a failed run left files in --out"

# 5. run folders: a second run into the same folder replaces the first whole (issue 12: the first
#    run's optimum_5..8.csv stayed beside a summary listing 4); a foreign file is never touched
run="$work/run"
"$bbplan" solve "$src/experiments/ch3_task2.yaml" --quiet --out "$run" 2>/dev/null
first=$(json_get "$run/summary.json" "len(d['files'])")
"$bbplan" solve "$ch3" --quiet --out "$run" 2>/dev/null
second=$(json_get "$run/summary.json" "len(d['files'])")
if complete_run "$run" && [ "$first" -gt "$second" ]; then ok; else bad "a second run into the same folder: $first then $second files, $(ls "$run" | tr '\n' ' ')"; fi
touch "$run/notes.txt"
"$bbplan" solve "$ch3" --quiet --out "$run" 2>"$work/e.err"
rc=$?
if [ $rc -eq 2 ] && grep -q "holds 'notes.txt', which is not a file of an earlier bbplan run" "$work/e.err" && [ -f "$run/notes.txt" ]; then ok; else
  bad "a folder with a foreign file: exit $rc, '$(cat "$work/e.err")'"
fi
rm "$run/notes.txt"

# 6. kill -9 at moments drawn with a fixed seed: the folder holds the earlier complete run or a
#    complete new one; the next run removes what the killed one left beside it
kill_case() {  # name, command... (run into $work/kill_$name, first completed once)
  local name=$1
  shift
  local dir="$work/kill_$name"
  "$@" --out "$dir" >/dev/null 2>&1
  local before
  before=$(md5sum "$dir/summary.json" | cut -d' ' -f1)
  for delay in $(python3 -c "import random; r = random.Random(12); print(' '.join(f'{r.uniform(0.05, 2.5):.2f}' for _ in range(4)))"); do
    "$@" --out "$dir" >/dev/null 2>&1 &
    local pid=$!
    sleep "$delay"
    kill -9 $pid 2>/dev/null
    wait $pid 2>/dev/null
    if complete_run "$dir"; then ok; else bad "$name killed after $delay s: '$dir' is not one complete run: $(ls -A "$dir" | tr '\n' ' ')"; fi
  done
  mkdir -p "$work/.kill_$name.bbplan-stage-999999999/x"  # as a run killed while writing leaves it (no such process)
  "$@" --out "$dir" >/dev/null 2>&1
  complete_run "$dir" && ok || bad "$name: the run after the kills is not complete"
  [ -z "$(ls -A "$work" | grep "^\.kill_$name\.bbplan-stage-")" ] && ok || bad "$name: staging folders of killed runs were left: $(ls -A "$work" | grep bbplan-stage | tr '\n' ' ')"
  [ -n "$before" ] && ok || bad "$name: no first run"
}
kill_case solve "$bbplan" solve "$ch3" --quiet
kill_case multistart "$bbplan" multistart "$ch3" --seeds 8 --quiet
kill_case dp "$bbplan" dp "$ch3" --quiet

echo "reliability_test: $passed passed, $failed failed"
[ $failed -eq 0 ]
