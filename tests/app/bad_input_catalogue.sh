#!/usr/bin/env bash
# A catalogue of bad input for every bbplan command: config files with bad values, wrong types,
# unknown or missing keys and broken YAML; bad command-line values; bad --out folders; bad
# --initial paths for deform. Every case must
#   (1) exit with code 2,
#   (2) write exactly one line to stderr, starting 'bbplan: error: ',
#   (3) name the offending key, option or value in that line (each case gives the substring, or
#       several separated by ';', all of which must appear),
#   (4) write no file: the --out folder, if the command created it, is empty, and nothing else
#       appeared (no hidden '.*.bbplan-stage-*' folder beside it, nothing in the working folder).
# usage: bad_input_catalogue.sh BBPLAN SOURCE_DIR   (BBPLAN_CATALOGUE_VERBOSE=1: each passing line too)
set -u
export LC_ALL=C
bbplan=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
exp="$src/experiments"
ch3="$exp/ch3_task1.yaml"       # Ch. 3 arm, rigid 3R: q1,q2,q3
vsa="$exp/ch2_3r_vsa_push.yaml" # 3R-VSA with gravity: qp1..qp3, qc1..qc3
q3=0.9,-1.2,-1.5
q6=1.85,-2.6,0.75,0.187,0.0676,5.86
case_timeout=${BBPLAN_CASE_TIMEOUT:-10}   # seconds; a case still running then is a failure
started=$EPOCHREALTIME
cases=0
passed=0
failed=0
fail() { failed=$((failed + 1)); echo "FAIL: $1: $2"; }

# ---------------------------------------------------------------------------------------------
# A good initial path for deform (the deform cases must fail on the case's fault alone).
good_path="$work/good_path.csv"
for _ in $(seq 30); do  # exit 126/127: the binary is being relinked by a build; wait for it
  "$bbplan" instantaneous "$ch3" --out "$work/good" >/dev/null 2>"$work/good.err"
  rc=$?
  [ $rc -eq 126 ] || [ $rc -eq 127 ] || break
  sleep 1
done
if [ $rc -ne 0 ]; then
  echo "FAIL: setup: bbplan instantaneous $ch3 failed: $(cat "$work/good.err")"
  echo "bad_input_catalogue: 0 cases, 0 passed, 1 failed"
  exit 1
fi
cp "$work/good/path.csv" "$good_path"

# edit_config BASE DEST EDIT...: DEST is BASE with the edits, in order:
#   sec=YAML        the top-level key sec set to the YAML text (added if missing)
#   sec.key=YAML    the key under sec set to the YAML text (added, with sec, if missing)
#   -sec / -sec.key the key deleted
#   +TEXT           TEXT appended as lines at the end of the file
# The shipped configs are block mappings at the top two levels; deeper keys are set as a whole
# second-level value in flow style. (awk: a Python start-up per case would cost more than the case.)
edit_config() {
  local base=$1 dest=$2
  shift 2
  awk '
    function ind(s, t) { t = s; sub(/^ */, "", t); return length(s) - length(t) }
    function filler(s) { return s ~ /^[ \t]*$/ || s ~ /^[ \t]*#/ }
    function block_end(i, d, j) {  # one past the last line of the key at line i (indent d)
      for (j = i + 1; j <= n && (filler(L[j]) || ind(L[j]) > d); j++) {}
      while (j > i + 1 && L[j - 1] ~ /^[ \t]*$/) j--
      return j
    }
    function find(key, lo, hi, d, i, pre) {
      pre = sprintf("%" d "s", "") key ":"
      for (i = lo; i < hi; i++) if (ind(L[i]) == d && substr(L[i], 1, length(pre)) == pre) return i
      return 0
    }
    function del(a, b, i, k) { k = b - a; for (i = a; i + k <= n; i++) L[i] = L[i + k]; n -= k }
    function ins(p, text, i) { for (i = n; i >= p; i--) L[i + 1] = L[i]; L[p] = text; n++ }
    BEGIN {
      n = 0
      while ((getline line < ARGV[1]) > 0) L[++n] = line
      while (n > 0 && L[n] ~ /^[ \t]*$/) n--
      for (e = 2; e < ARGC; e++) {
        ed = ARGV[e]
        if (substr(ed, 1, 1) == "+") { m = split(substr(ed, 2), extra, "\n"); for (i = 1; i <= m; i++) L[++n] = extra[i]; continue }
        remove = substr(ed, 1, 1) == "-"
        if (remove) { path = substr(ed, 2); value = "" }
        else if (index(ed, "=") == 0) { print "edit_config: expected key=value, -key or +text: " ed > "/dev/stderr"; exit 1 }
        else { path = substr(ed, 1, index(ed, "=") - 1); value = substr(ed, index(ed, "=") + 1) }
        depth = split(path, part, ".")
        if (depth > 2) { print "edit_config: set the second-level key as a whole: " ed > "/dev/stderr"; exit 1 }
        s = find(part[1], 1, n + 1, 0)
        if (depth == 1) {
          if (s) del(s, block_end(s, 0))
          if (!remove) ins(s ? s : n + 1, part[1] ": " value)
          continue
        }
        if (!s) { if (!remove) { L[++n] = part[1] ":"; L[++n] = "  " part[2] ": " value }; continue }
        k = find(part[2], s + 1, block_end(s, 0), 2)
        if (k) del(k, block_end(k, 2))
        if (!remove) ins(k ? k : block_end(s, 0), "  " part[2] ": " value)
      }
      for (i = 1; i <= n; i++) print L[i]
      exit 0
    }' "$base" "$@" >"$dest"
}

# The usual arguments of each command after its config: cheap runs of ch3_task1 (or the VSA arm).
# usual_args COMMAND BASE: sets the array usual to the usual arguments of COMMAND after its config:
# cheap runs of ch3_task1 (or, with BASE the VSA arm, its configuration for --q).
usual_args() {
  local q=$q3
  [ "$2" = "$vsa" ] && q=$q6
  case $1 in
    eval) usual=(--q "$q" --t 0.5) ;;
    selfmotion) usual=(--t 0 --q "$q" --out @OUT) ;;
    connect) usual=(--from "0:$q" --to "1:0.93,-1.12,-2.92" --out @OUT) ;;
    surface) usual=(--times 2 --samples 4 --out @OUT) ;;
    deform) usual=(--initial "$good_path" --out @OUT) ;;
    multistart) usual=(--seeds 2 --quiet --out @OUT) ;;
    solve | dp) usual=(--quiet --out @OUT) ;;
    *) usual=(--out @OUT) ;;
  esac
}

# Each case runs in a fresh folder dir (new_case), bbplan's working folder; the case's files (its
# config, its initial path) are made there before the run. Bash builtins only where possible:
# a process costs more than the checks.
shopt -s nullglob dotglob globstar
new_case() {
  cases=$((cases + 1))
  dir="$work/case$cases"
  mkdir "$dir"
}

# run_case DESC EXPECT [ARG...]: runs bbplan ARG... in dir, with @DIR in the arguments replaced by
# dir and @OUT by dir/out; the shell code in $PREP (@DIR replaced) runs first in dir. Then checks
# (1)-(4).
run_case() {
  local desc=$1 expect=$2
  shift 2
  local args=() a
  for a in "$@"; do a=${a//@OUT/$dir/out}; args+=("${a//@DIR/$dir}"); done
  if [ -n "${PREP:-}" ]; then (cd "$dir" && eval "${PREP//@DIR/$dir}") || { fail "$desc" "the case's preparation failed"; return; }; fi
  local -A before=()
  for a in "$dir"/**; do before[$a]=1; done
  local rc tries=0
  cd "$dir" || exit 1
  while :; do
    timeout -k 2 "$case_timeout" "$bbplan" "${args[@]}" >"$work/stdout" 2>"$work/stderr" </dev/null
    rc=$?
    # 126/127: the binary could not be started (being relinked by a build): wait for it, then retry
    { [ $rc -eq 126 ] || [ $rc -eq 127 ]; } && [ $tries -lt 30 ] || break
    tries=$((tries + 1))
    sleep 1
  done
  cd "$work" || exit 1
  local err="" newlines line
  IFS= read -r -d '' err <"$work/stderr"
  newlines=${err//[!$'\n']/}
  line=${err%%$'\n'*}
  local why=""
  if [ $rc -eq 124 ] || [ $rc -eq 137 ]; then
    why="timed out after ${case_timeout} s (exit $rc), expected exit 2"
  elif [ $rc -ne 2 ]; then
    why="exit $rc, expected 2"
  elif [ ${#newlines} -ne 1 ] || [ "${err: -1}" != $'\n' ]; then
    why="stderr has ${#newlines} lines, expected exactly one"
  elif [ "${line#bbplan: error: }" = "$line" ]; then
    why="stderr does not start with 'bbplan: error: '"
  else
    local want
    IFS=';' read -ra want <<<"$expect"
    for a in "${want[@]}"; do
      [ "${line#*"$a"}" = "$line" ] && { why="stderr does not name '$a'"; break; }
    done
  fi
  if [ -z "$why" ]; then
    local new=""
    for a in "$dir"/**; do
      [ -n "${before[$a]:-}" ] || [ "$a" = "$dir/out" ] || new+=" ${a#"$dir"/}"
    done
    local inside=("$dir"/out/*)
    if [ -n "$new" ]; then
      why="left files behind:$new"
    elif [ -z "${before[$dir/out]:-}" ] && [ ${#inside[@]} -gt 0 ]; then
      why="wrote into --out:${inside[*]#"$dir"/out/}"
    fi
  fi
  if [ -n "$why" ]; then
    local shown="bbplan ${args[*]}"
    shown=${shown//$work/\$WORK}
    shown=${shown//$src/\$SRC}
    err=${err:0:600}
    fail "$desc" "$why; command: $shown; stderr: ${err//$'\n'/|}"
  else
    passed=$((passed + 1))
    [ -n "${BBPLAN_CATALOGUE_VERBOSE:-}" ] && echo "ok: $desc: $line"
  fi
}

# case_cli DESC EXPECT COMMAND ARG...: a bad command line (@CH3, @VSA: the configs, @PATH: a good
# --initial path).
case_cli() {
  local desc=$1 expect=$2
  shift 2
  local args=() a
  for a in "$@"; do a=${a//@CH3/$ch3}; a=${a//@VSA/$vsa}; args+=("${a//@PATH/$good_path}"); done
  new_case
  run_case "$desc" "$expect" "${args[@]}"
}

# case_config DESC EXPECT BASE EDIT... -- COMMAND [ARG...]: BASE (a file of experiments/) with the
# edits of edit_config (bad.yaml), run by COMMAND with its usual arguments, or ARG... if given.
case_config() {
  local desc=$1 expect=$2 base="$exp/$3"
  shift 3
  local edits=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do edits+=("$1"); shift; done
  shift
  local cmd=$1
  shift
  new_case
  edit_config "$base" "$dir/bad.yaml" "${edits[@]}" || { fail "$desc" "edit_config failed"; return; }
  usual_args "$cmd" "$base"
  [ $# -eq 0 ] && set -- "${usual[@]}"
  run_case "$desc" "$expect" "$cmd" "$dir/bad.yaml" "$@"
}

# case_yaml DESC EXPECT TEXT COMMAND: a config of the literal TEXT (bad.yaml), usual arguments.
case_yaml() {
  local desc=$1 expect=$2 text=$3 cmd=$4
  new_case
  printf '%s' "$text" >"$dir/bad.yaml"
  usual_args "$cmd" "$ch3"
  run_case "$desc" "$expect" "$cmd" "$dir/bad.yaml" "${usual[@]}"
}

# case_csv DESC EXPECT AWK [BASE]: deform with an --initial path (initial.csv) made from the good
# path (t,q1,q2,q3,phi1,phi2,phi3,f_x,f_y,cond,cost_rate; 204 rows) by the awk program AWK, fields
# split at commas; row 50 is a row in the middle.
case_csv() {
  local desc=$1 expect=$2 prog=$3 base="$exp/${4:-ch3_task1.yaml}"
  new_case
  awk -F, -v OFS=, "$prog" "$good_path" >"$dir/initial.csv" || { fail "$desc" "awk failed"; return; }
  run_case "$desc" "$expect" deform "$base" --initial "$dir/initial.csv" --out @OUT
}

long_name=$(printf 'n%.0s' $(seq 300))                       # one name of 300 characters
long_path=$(for _ in $(seq 25); do printf '%s/' "$(printf 'p%.0s' $(seq 200))"; done)out   # 5,000 characters

# =============================================================================================
# 1. config values: numbers out of range, NaN, inf, huge; wrong types; unknown and missing keys
# ---------------------------------------------------------------------------------------------
# planner (instantaneous, and the commands that read it)
case_config "zero planner.max_step"              planner.max_step            ch3_task1.yaml planner.max_step=0 -- instantaneous
case_config "negative planner.max_step"          planner.max_step            ch3_task1.yaml planner.max_step=-0.005 -- instantaneous
case_config "NaN planner.initial_step"           planner.initial_step        ch3_task1.yaml planner.initial_step=.nan -- instantaneous
case_config "inf planner.task_tolerance"         planner.task_tolerance      ch3_task1.yaml planner.task_tolerance=.inf -- instantaneous
case_config "negative planner.min_step"          planner.min_step            ch3_task1.yaml planner.min_step=-1e-12 -- instantaneous
case_config "zero planner.relative_tolerance"    planner.relative_tolerance  ch3_task1.yaml planner.relative_tolerance=0 -- instantaneous
case_config "NaN planner.absolute_tolerance"     planner.absolute_tolerance  ch3_task1.yaml planner.absolute_tolerance=.nan -- selfmotion
case_config "negative planner.newton_tolerance"  planner.newton_tolerance    ch3_task1.yaml planner.newton_tolerance=-1 -- connect
case_config "negative planner.max_newton_iterations" planner.max_newton_iterations ch3_task1.yaml planner.max_newton_iterations=-3 -- instantaneous
case_config "fractional planner.max_newton_iterations" planner.max_newton_iterations ch3_task1.yaml planner.max_newton_iterations=2.5 -- instantaneous
case_config "zero planner.event_tolerance"       planner.event_tolerance     ch3_task1.yaml planner.event_tolerance=0 -- boundary
case_config "planner.max_condition below 1"      planner.max_condition       ch3_task1.yaml planner.max_condition=0.5 -- instantaneous
case_config "negative planner.rank_tolerance"    planner.rank_tolerance      ch3_task1.yaml planner.rank_tolerance=-1e-10 -- surface
case_config "huge planner.max_steps"             planner.max_steps           ch3_task1.yaml planner.max_steps=1e300 -- instantaneous
case_config "planner.t_start above 1"            planner.t_start             ch3_task1.yaml planner.t_start=2 -- instantaneous
case_config "-inf planner.t_stop"                planner.t_stop              ch3_task1.yaml planner.t_stop=-.inf -- instantaneous
case_config "unknown planner.criterion"          planner.criterion           ch3_task1.yaml planner.criterion=fastest -- instantaneous
case_config "mapping for planner.criterion"      planner.criterion           ch3_task1.yaml "planner.criterion={actuator: 1}" -- eval
case_config "list for planner.max_step"          planner.max_step            ch3_task1.yaml "planner.max_step=[0.005]" -- instantaneous
case_config "text for planner.max_step"          planner.max_step            ch3_task1.yaml planner.max_step=small -- instantaneous
case_config "presaturated unknown coordinate"    planner.presaturated        ch3_task1.yaml "planner.presaturated=[{coordinate: q9, limit: lower}]" -- instantaneous
case_config "presaturated unknown limit"         planner.presaturated        ch3_task1.yaml "planner.presaturated=[{coordinate: q1, limit: middle}]" -- instantaneous
case_config "unknown key planner.max_stepp"      planner.max_stepp           ch3_task1.yaml planner.max_stepp=0.01 -- eval
case_config "planner a list"                     planner                     ch3_task1.yaml "planner=[actuator]" -- instantaneous
# robot
case_config "negative link length"               robot.links                 ch3_task1.yaml "robot.links=[0.4, -1/3, 4/15]" -- eval
case_config "zero link length"                   robot.links                 ch3_task1.yaml "robot.links=[0.4, 0, 4/15]" -- instantaneous
case_config "one link"                           robot.links                 ch3_task1.yaml "robot.links=[1]" -robot.transmission_ratios -- eval
case_config "nine links"                         robot.links                 ch3_task1.yaml "robot.links=[0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.2]" -robot.transmission_ratios -- eval
case_config "text in robot.links"                robot.links                 ch3_task1.yaml "robot.links=[0.4, abc, 4/15]" -- connect
case_config "mapping for robot.links"            robot.links                 ch3_task1.yaml "robot.links={a: 1}" -- selfmotion
case_config "inf link length"                    robot.links                 ch3_task1.yaml "robot.links=[0.4, .inf, 4/15]" -- eval
case_config "missing robot.links"                robot.links                 ch3_task1.yaml -robot.links -- instantaneous
case_config "zero transmission ratio"            robot.transmission_ratios   ch3_task1.yaml "robot.transmission_ratios=[1, 0, 4/15]" -- instantaneous
case_config "two transmission ratios for 3 joints" robot.transmission_ratios ch3_task1.yaml "robot.transmission_ratios=[1, 0.6]" -- surface
case_config "joint limit lower above upper"      robot.joint_limits          ch3_task1.yaml "robot.joint_limits=[[1, -1], null, null]" -- boundary
case_config "two joint limits for 3 joints"      robot.joint_limits_deg      ch3_task1.yaml "robot.joint_limits_deg=[[-90, 90], null]" -- instantaneous
case_config "NaN joint limit"                    robot.joint_limits          ch3_task1.yaml "robot.joint_limits=[[.nan, 1], null, null]" -- roadmap
case_config "both joint_limits and joint_limits_deg" "robot;joint_limits_deg"     ch3_task1.yaml "robot.joint_limits=[null, null, null]" "robot.joint_limits_deg=[null, null, null]" -- instantaneous
case_config "negative vsa c0"                    robot.vsa.c0                ch2_3r_vsa_push.yaml "robot.vsa={c0: -0.001, xi: 5.86, compliance_limits: [0.001, 10]}" -- instantaneous
case_config "reversed compliance limits"         robot.vsa.compliance_limits ch2_3r_vsa_push.yaml "robot.vsa={c0: 0.001, xi: 5.86, compliance_limits: [10, 0.001]}" -- instantaneous
case_config "NaN vsa xi"                         robot.vsa.xi                ch2_3r_vsa_push.yaml "robot.vsa={c0: 0.001, xi: .nan}" -- eval
case_config "two gravity weights for 3 links"    robot.gravity.weights       ch2_3r_vsa_push.yaml "robot.gravity={weights: [0.5, 0.5]}" -- instantaneous
case_config "text for gravity weights"           robot.gravity.weights       ch2_3r_vsa_push.yaml "robot.gravity={weights: heavy}" -- instantaneous
case_config "gravity on a rigid arm"             robot.gravity               ch3_task1.yaml "robot.gravity={weights: proportional}" -- instantaneous
case_config "unknown key robot.lnks"             robot.lnks                  ch3_task1.yaml "robot.lnks=[1, 2, 3]" -- eval
# task
case_config "unknown task.space"                 task.space                  ch3_task1.yaml task.space=cartesian_3d -- instantaneous
case_config "unknown task.motion.type"           task.motion.type            ch3_task1.yaml "task.motion={type: warp, start: [0.6, 0.2], end: [0.3, 0.25]}" -- instantaneous
case_config "NaN in task.motion.start"           task.motion.start           ch3_task1.yaml "task.motion={type: linear, start: [0.6, .nan], end: [0.3, 0.25]}" -- instantaneous
case_config "three numbers in task.motion.end"   task.motion.end             ch3_task1.yaml "task.motion={type: linear, start: [0.6, 0.2], end: [0.3, 0.25, 0]}" -- roadmap
case_config "missing task.motion.end"            task.motion.end             ch3_task1.yaml "task.motion={type: linear, start: [0.6, 0.2]}" -- instantaneous
case_config "negative circle radius"             task.motion.radius          ch3_task1.yaml "task.motion={type: circle, center: [0.5, 0], radius: -0.2}" -- instantaneous
case_config "inf circle turns"                   task.motion.turns           ch3_task1.yaml "task.motion={type: circle, center: [0.5, 0], radius: 0.2, turns: .inf}" -- instantaneous
case_config "one spline waypoint"                task.motion.waypoints       ch3_task1.yaml "task.motion={type: spline, waypoints: [[0.6, 0.2]]}" -- instantaneous
case_config "unknown spline end_conditions"      task.motion.end_conditions  ch3_task1.yaml "task.motion={type: spline, waypoints: [[0.6, 0.2], [0.5, 0.2], [0.3, 0.25]], end_conditions: clamped}" -- instantaneous
case_config "periodic spline not closed"         'task.motion.waypoints[2]' ch3_task1.yaml "task.motion={type: spline, waypoints: [[0.6, 0.2], [0.5, 0.2], [0.3, 0.25]], end_conditions: periodic}" -- instantaneous
case_config "periodic spline of 2 waypoints"     task.motion.waypoints       ch3_task1.yaml "task.motion={type: spline, waypoints: [[0.6, 0.2], [0.6, 0.2]], end_conditions: periodic}" -- instantaneous
case_config "periodic profile not closed"        task.compliance.aspect_ratio.spline ch3_task1.yaml "task.compliance={type: eigen, lambda2: 0.1, aspect_ratio: {spline: [2, 3, 4], end_conditions: periodic}, angle: 0}" -- instantaneous
case_config "compliance on a rigid arm"          "task;compliance"            ch3_task1.yaml "task.compliance={type: linear, start: [0.1, 0.1], end: [0.1, 0.1]}" -- instantaneous
case_config "missing compliance of a VSA chain"  task.compliance             ch2_3r_vsa_push.yaml -task.compliance -- instantaneous
case_config "NaN lambda2"                        task.compliance.lambda2     ch2_3r_vsa_push.yaml "task.compliance={type: eigen, lambda2: .nan, aspect_ratio: 2}" -- instantaneous
case_config "both lambda1 and aspect_ratio"      task.compliance             ch2_3r_vsa_push.yaml "task.compliance={type: eigen, lambda1: 0.2, lambda2: 0.1, aspect_ratio: 2}" -- instantaneous
case_config "unknown profile kind"               task.compliance.aspect_ratio ch2_3r_vsa_push.yaml "task.compliance={type: eigen, lambda2: 0.1, aspect_ratio: {cubic: [1, 2]}}" -- instantaneous
case_config "compliance matrix of 3 rows"        task.compliance.start       ch2_3r_vsa_push.yaml "task.compliance={type: linear, start: [[1, 0], [0, 1], [0, 0]], end: [0.1, 0.1]}" -- eval
case_config "missing task.space"                 task.space                  ch3_task1.yaml -task.space -- instantaneous
# start
case_config "two start angles for 3 joints"      start.angles                ch3_task1.yaml "start.angles=[0.9, -1.2]" -- instantaneous
case_config "inf start angle"                    start.angles                ch3_task1.yaml "start.angles=[0.9, .inf, -1.5]" -- instantaneous
case_config "text start angle"                   start.angles                ch3_task1.yaml "start.angles=[0.9, left, -1.5]" -- multistart
case_config "negative projection_tolerance"      start.projection_tolerance  ch3_task1.yaml start.projection_tolerance=-1 -- instantaneous
case_config "NaN projection_tolerance"           start.projection_tolerance  ch3_task1.yaml start.projection_tolerance=.nan -- roadmap
case_config "both angles and angles_deg"         "start;angles_deg"               ch3_task1.yaml "start.angles_deg=[50, -70, -85]" -- instantaneous
case_config "missing start angles"               "start;angles"               ch3_task1.yaml -start.angles -- instantaneous
case_config "two compliances for 3 VSAs"         start.compliances           ch2_3r_vsa_push.yaml "start.compliances=[0.187, 0.0676]" -- instantaneous
case_config "negative compliance"                start.compliances           ch2_3r_vsa_push.yaml "start.compliances=[0.187, -0.0676, 5.86]" -- eval
case_config "start a text"                       start                       ch3_task1.yaml "start=upright" -- instantaneous
# end (fixed ends)
case_config "two end angles for 3 joints"        end.angles                  ch3_task1_fixed.yaml "end.angles=[0.9, -1.2]" -- roadmap
case_config "end without angles"                 "end;angles"                 ch3_task1_fixed.yaml "end={projection_tolerance: 10}" -- roadmap
# deform
case_config "negative deform.tolerance"          deform.tolerance            ch3_task1.yaml deform.tolerance=-1 -- deform
case_config "zero deform.nodes"                  deform.nodes                ch3_task1.yaml deform.nodes=0 -- deform
case_config "list for deform.nodes"              deform.nodes                ch3_task1.yaml "deform.nodes=[21]" -- deform
case_config "NaN deform.arc_half_width"          deform.arc_half_width       ch3_task1.yaml deform.arc_half_width=.nan -- deform
case_config "negative deform.recentre_within"  deform.recentre_within      ch3_task1.yaml deform.recentre_within=-1 -- deform
case_config "inf deform.task_error_threshold"    deform.task_error_threshold ch3_task1.yaml deform.task_error_threshold=.inf -- deform
case_config "huge deform.max_iterations"         deform.max_iterations       ch3_task1.yaml deform.max_iterations=1e300 -- deform
case_config "negative deform.max_refinements"    deform.max_refinements      ch3_task1.yaml deform.max_refinements=-1 -- deform
case_config "fractional deform.max_recentrings"  deform.max_recentrings      ch3_task1.yaml deform.max_recentrings=1.5 -- deform
case_config "unknown deform.optimizer"           deform.optimizer            ch3_task1.yaml deform.optimizer=gradient_descent -- deform
case_config "unknown deform.boundary"            deform.boundary             ch3_task1.yaml deform.boundary=sideways -- deform
case_config "mapping for deform.boundary"        deform.boundary             ch3_task1.yaml "deform.boundary={fixed: true}" -- deform
case_config "text for deform.exact_hessian"      deform.exact_hessian        ch3_task1.yaml deform.exact_hessian=maybe -- deform
case_config "deform.required_times outside [0,1]" deform.required_times      ch3_task1.yaml "deform.required_times=[2]" -- deform
case_config "unknown key deform.tolerence"       deform.tolerence            ch3_task1.yaml deform.tolerence=1e-9 -- deform
# bb (roadmap and solve)
case_config "zero bb.roadmap_seeds"              bb.roadmap_seeds            ch3_task1.yaml bb.roadmap_seeds=0 -- roadmap
case_config "zero bb.samples_per_node"           bb.samples_per_node         ch3_task1.yaml bb.samples_per_node=0 -- solve
case_config "bb.bound_offset above 1"            bb.bound_offset             ch3_task1.yaml bb.bound_offset=1.5 -- solve
case_config "negative bb.seeds_per_class"        bb.seeds_per_class          ch3_task1.yaml bb.seeds_per_class=-1 -- solve
case_config "NaN bb.subtask_nodes"               bb.subtask_nodes            ch3_task1.yaml bb.subtask_nodes=.nan -- solve
case_config "zero bb.complete_nodes_per_subtask" bb.complete_nodes_per_subtask ch3_task1.yaml bb.complete_nodes_per_subtask=0 -- solve
case_config "zero bb.initial_paths_per_class"    bb.initial_paths_per_class  ch3_task1.yaml bb.initial_paths_per_class=0 -- solve
case_config "negative bb.retry_initial_paths"    bb.retry_initial_paths      ch3_task1.yaml bb.retry_initial_paths=-1 -- solve
case_config "negative bb.prime_upper_bound"      bb.prime_upper_bound        ch3_task1.yaml bb.prime_upper_bound=-4 -- solve
case_config "list for bb.prime_with_dp"          bb.prime_with_dp            ch3_task1.yaml "bb.prime_with_dp=[true]" -- solve
case_config "text for bb.cull"                   bb.cull                     ch3_task1.yaml bb.cull=perhaps -- solve
case_config "negative bb.time_budget"            bb.time_budget              ch3_task1.yaml bb.time_budget=-5 -- solve
case_config "negative bb.max_deformed_classes"   bb.max_deformed_classes     ch3_task1.yaml bb.max_deformed_classes=-1 -- solve
case_config "negative bb.progress_interval"      bb.progress_interval        ch3_task1.yaml bb.progress_interval=-2 -- solve
case_config "negative bb.threads"                bb.threads                  ch3_task1.yaml bb.threads=-2 -- solve
case_config "bb a list"                          bb                          ch3_task1.yaml "bb=[1, 2]" -- solve
# multistart and dp
case_config "zero multistart.seeds"              multistart.seeds            ch3_task1.yaml multistart.seeds=0 -- multistart --quiet --out @OUT
case_config "negative multistart.optimum_tolerance" multistart.optimum_tolerance ch3_task1.yaml multistart.optimum_tolerance=-0.001 -- multistart
case_config "NaN multistart.time_budget"         multistart.time_budget      ch3_task1.yaml multistart.time_budget=.nan -- multistart
case_config "unknown key multistart.seed"        multistart.seed             ch3_task1.yaml multistart.seed=4 -- multistart
case_config "one dp time"                        dp.times                    ch3_task1.yaml dp.times=1 -- dp
case_config "text for dp.times"                  dp.times                    ch3_task1.yaml dp.times=many -- dp
case_config "zero dp.spacing"                    dp.spacing                  ch3_task1.yaml dp.spacing=0 -- dp
case_config "negative dp.max_joint_step"         dp.max_joint_step           ch3_task1.yaml dp.max_joint_step=-0.5 -- dp
case_config "zero bb.route_bound_window"          bb.route_bound_window       ch4_crank_gamma2.yaml "+bb: {route_bound_window: 0}" -- solve
case_config "Ch. 4 dp, fixed ends without an end" "end: required"            ch4_crank_gamma2.yaml deform.boundary=fixed -- dp
case_config "Ch. 4 dp, periodic open task"        "periodic ends need"        ch4_crank_gamma2.yaml "task.motion={type: linear, start: [0.4, 0], end: [0.6, 0]}" -- dp
case_config "huge dp.search_seeds"               dp.search_seeds             ch3_task1.yaml dp.search_seeds=1e12 -- dp
# top level
case_config "unknown top-level key"              plannr                      ch3_task1.yaml "plannr={criterion: joint}" -- roadmap
case_config "missing robot"                      robot                       ch3_task1.yaml -robot -- instantaneous
case_config "missing task"                       task                        ch3_task1.yaml -task -- eval
case_config "missing start"                      start                       ch3_task1.yaml -start -- instantaneous
case_config "list for name"                      name                        ch3_task1.yaml "name=[a, b]" -- eval
case_config "mapping for description"            description                 ch3_task1.yaml "description={text: x}" -- eval
case_config "duplicate key planner.criterion"    planner.criterion                 ch3_task1.yaml "+  criterion: joint" -- instantaneous

# =============================================================================================
# 2. files that are not configs: malformed YAML, empty, a folder, missing, complex keys
# ---------------------------------------------------------------------------------------------
case_yaml "unclosed flow sequence"   bad.yaml $'robot: {links: [0.4, 1/3\n' instantaneous
case_yaml "bad indentation"          bad.yaml $'robot:\n  links: [0.4, 1/3, 4/15]\n transmission_ratios: [1, 1, 1]\n' roadmap
case_yaml "tab indentation"          bad.yaml $'robot:\n\tlinks: [0.4, 1/3, 4/15]\n' selfmotion
case_yaml "empty file"               bad.yaml '' instantaneous
case_yaml "only a comment"           bad.yaml $'# nothing\n' eval
case_yaml "a list at top level"      bad.yaml $'- robot\n- task\n' instantaneous
case_yaml "a number at top level"    bad.yaml $'42\n' deform
case_yaml "complex key at top level" bad.yaml $'? [a, b]\n: 1\n' instantaneous
case_yaml "complex key in planner"   planner "$(cat "$ch3")"$'\n  ? [a, b]\n  : 1\n' instantaneous
case_yaml "mapping key in robot"     robot "$(sed 's/^robot:$/robot:\n  {x: 1}: 2/' "$ch3")" eval
# Not in the catalogue: a double quote left open at the end of the file. yaml-cpp 0.7 reads the rest
# of the file as the quoted text (PyYAML rejects it), so the error names the first missing key
# instead of the quote (docs/reliability.md, known gaps).
PREP='mkdir cfgdir' case_cli "config is a folder" cfgdir instantaneous @DIR/cfgdir --out @OUT
PREP='mkdir cfgdir' case_cli "config is a folder (solve)" cfgdir solve @DIR/cfgdir --quiet --out @OUT
case_cli "missing config file"       nowhere.yaml  boundary @DIR/nowhere.yaml --out @OUT
PREP='printf "\\x00\\x01\\xff\\xfe" >binary.yaml' case_cli "binary config file" binary.yaml eval @DIR/binary.yaml --q $q3

# =============================================================================================
# 3. command-line values
# ---------------------------------------------------------------------------------------------
case_cli "letters in --q"                --q  eval @CH3 --q 0.9,abc,-1.5
case_cli "inf in --q"                    --q  eval @CH3 --q inf,1,1
case_cli "-inf in --q"                   --q  selfmotion @CH3 --t 0 --q 0.9,-inf,-1.5 --out @OUT
case_cli "overflowing number in --q"     --q  eval @CH3 --q 1e400,1,1
case_cli "four coordinates in --q"       --q  eval @CH3 --q 0.9,-1.2,-1.5,0
case_cli "three coordinates for a VSA arm" --q eval @VSA --q $q3
case_cli "empty middle coordinate"       --q  eval @CH3 --q 0.9,,-1.5
case_cli "leading comma in --q"          --q  selfmotion @CH3 --t 0 --q ,0.9,-1.2,-1.5 --out @OUT
case_cli "trailing text in --q"          --q  eval @CH3 --q 0.9,-1.2,-1.5x
case_cli "--q without a value"           --q  eval @CH3 --q
case_cli "NaN --t of eval"               --t  eval @CH3 --q $q3 --t nan
case_cli "--t of eval above 1"           --t  eval @CH3 --q $q3 --t 2
case_cli "letters for --t"               --t  eval @CH3 --q $q3 --t half
case_cli "inf --t of selfmotion"         --t  selfmotion @CH3 --t inf --q $q3 --out @OUT
case_cli "negative --max-arc-length"     --max-arc-length selfmotion @CH3 --t 0 --q $q3 --max-arc-length -1 --out @OUT
case_cli "NaN --max-arc-length"          --max-arc-length selfmotion @CH3 --t 0 --q $q3 --max-arc-length nan --out @OUT
case_cli "zero --max-arc-length"         --max-arc-length selfmotion @CH3 --t 0 --q $q3 --max-arc-length 0 --out @OUT
case_cli "--from with two coordinates"   --from connect @CH3 --from 0:0.9,-1.2 --to 1:0.93,-1.12,-2.92 --out @OUT
case_cli "--from with a letter time"     --from connect @CH3 --from x:0.9,-1.2,-1.5 --to 1:0.93,-1.12,-2.92 --out @OUT
case_cli "--from with a NaN time"        "--from:;nan" connect @CH3 --from nan:0.9,-1.2,-1.5 --to 1:0.93,-1.12,-2.92 --out @OUT
case_cli "--to with a trailing comma"    --to connect @CH3 --from 0:$q3 --to 1:0.93,-1.12,-2.92, --out @OUT
case_cli "--via outside [0, 1]"          --via connect @CH3 --from 0:$q3 --to 1:0.93,-1.12,-2.92 --via 2:1,-1,-1.5 --out @OUT
case_cli "--via without a time"          --via connect @CH3 --from 0:$q3 --to 1:0.93,-1.12,-2.92 --via 1,-1,-1.5 --out @OUT
case_cli "--via at the --from time"      --via connect @CH3 --from 0.5:$q3 --to 1:0.93,-1.12,-2.92 --via 0.2:1,-1,-1.5 --out @OUT
case_cli "--to without a value"          --to connect @CH3 --from 0:$q3 --to
case_cli "negative --times"              --times   surface @CH3 --times -3 --out @OUT
case_cli "fractional --times"            --times   surface @CH3 --times 2.5 --out @OUT
case_cli "zero --samples"                --samples surface @CH3 --times 2 --samples 0 --out @OUT
case_cli "letters for --samples"         --samples surface @CH3 --times 2 --samples many --out @OUT
case_cli "negative --seeds of surface"   --seeds   surface @CH3 --times 2 --seeds -1 --out @OUT
case_cli "negative --t of boundary"      --t       boundary @CH3 --t -0.1 --out @OUT
case_cli "NaN --t of boundary"           --t       boundary @CH3 --t nan --out @OUT
case_cli "zero --seeds of boundary"      --seeds   boundary @CH3 --seeds 0 --out @OUT
case_cli "negative --time-budget"        --time-budget solve @CH3 --time-budget -1 --quiet --out @OUT
case_cli "NaN --time-budget"             --time-budget solve @CH3 --time-budget nan --quiet --out @OUT
case_cli "letters for --threads"         --threads solve @CH3 --threads two --quiet --out @OUT
case_cli "zero --seeds of multistart"    --seeds   multistart @CH3 --seeds 0 --quiet --out @OUT
case_cli "negative --seeds of multistart" --seeds  multistart @CH3 --seeds -5 --quiet --out @OUT
case_cli "letters for --time-budget"     --time-budget multistart @CH3 --seeds 2 --time-budget soon --quiet --out @OUT
case_cli "-inf --time-budget of dp"      --time-budget dp @CH3 --time-budget -inf --quiet --out @OUT
case_cli "unknown flag of roadmap"       --seeds   roadmap @CH3 --seeds 3 --out @OUT
case_cli "unknown flag of deform"        --nodes   deform @CH3 --initial @PATH --nodes 5 --out @OUT
case_cli "an extra positional"           extra.yaml roadmap @CH3 extra.yaml --out @OUT
case_cli "--out without a value"         --out     roadmap @CH3 --out
case_cli "missing --out"                 --out     instantaneous @CH3
case_cli "missing --initial"             --initial deform @CH3 --out @OUT
case_cli "no command"                    command
case_cli "unknown command"               frobnicate frobnicate @CH3

# =============================================================================================
# 4. bad --out folders (every case must refuse before computing and leave nothing)
# ---------------------------------------------------------------------------------------------
PREP='touch a_file' case_cli "--out is a file"             a_file    solve @CH3 --quiet --out @DIR/a_file
PREP='touch a_file' case_cli "--out under a file"          a_file/sub instantaneous @CH3 --out @DIR/a_file/sub
PREP='touch a_file' case_cli "--out deep under a file"     a_file/x/y dp @CH3 --quiet --out @DIR/a_file/x/y
case_cli "--out in /proc"                                  /proc/x   selfmotion @CH3 --t 0 --q $q3 --out /proc/x
case_cli "--out in /proc (multistart)"                     /proc/x   multistart @CH3 --seeds 2 --quiet --out /proc/x
case_cli "--out is /dev/null"                              /dev/null deform @CH3 --initial @PATH --out /dev/null
case_cli "--out with a 300-character name"                 --out     connect @CH3 --from 0:$q3 --to 1:0.93,-1.12,-2.92 --out "@DIR/$long_name"
case_cli "--out of 5,000 characters"                       --out     roadmap @CH3 --out "@DIR/$long_path"
case_cli "--out an empty string"                           --out     surface @CH3 --times 2 --out ""
PREP='mkdir out && echo mine >out/notes.txt' case_cli "--out holds a foreign file" notes.txt roadmap @CH3 --out @OUT
PREP='mkdir -p out/sub' case_cli "--out holds a folder"    sub       boundary @CH3 --out @OUT
PREP='mkdir out && touch out/.keep' case_cli "--out holds a hidden file" .keep instantaneous @CH3 --out @OUT
PREP='mkdir out && echo "{}" >out/summary.json && echo x >out/path.csv' case_cli "--out holds a summary not of bbplan" --out instantaneous @CH3 --out @OUT

# =============================================================================================
# 5. bad --initial paths of deform
# ---------------------------------------------------------------------------------------------
case_csv "initial path without q2"           q2          '{ $3 = "" } { sub(/,,/, ","); print }'
case_csv "initial path without t"            initial.csv '{ sub(/^[^,]*,/, ""); print }'
case_csv "a 2-joint path for a 3-joint arm"  q3          '{ print $1, $2, $3 }'
case_csv "a 4-joint path for a 3-joint arm"  q4          'NR == 1 { $4 = $4 ",q4" } NR > 1 { $4 = $4 ",0" } 1'
case_csv "a 3R path for a 3R-VSA arm"        qp1         1 ch2_3r_vsa_push.yaml
case_csv "text in a number"                  abc         'NR == 50 { $3 = "abc" } 1'
case_csv "trailing text after a number"      xyz         'NR == 50 { $1 = $1 "xyz" } 1'
case_csv "NaN in the path"                   nan         'NR == 50 { $3 = "nan" } 1'
case_csv "inf in the path"                   inf         'NR == 50 { $2 = "inf" } 1'
case_csv "an empty cell"                     initial.csv 'NR == 50 { $4 = "" } 1'
case_csv "empty initial path"                initial.csv 'NR < 1'
case_csv "header only"                       initial.csv 'NR == 1'
case_csv "one row"                           initial.csv 'NR <= 2'
case_csv "a row with a missing cell"         initial.csv 'NR == 50 { sub(/,[^,]*$/, "") } 1'
case_csv "a row with an extra cell"          initial.csv 'NR == 50 { $0 = $0 ",4" } 1'
case_csv "times not increasing"              initial.csv 'NR == 50 { held = $0; next } NR == 51 { print; print held; next } 1'
case_csv "times beyond [0, 1]"               initial.csv 'END { $1 = 1.5; print } 1'
case_cli "initial path is missing"           nopath.csv deform @CH3 --initial @DIR/nopath.csv --out @OUT
PREP='mkdir pathdir' case_cli "initial path is a folder" pathdir deform @CH3 --initial @DIR/pathdir --out @OUT

echo "bad_input_catalogue: ran in $(awk -v a="$started" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }') s"
echo "bad_input_catalogue: $cases cases, $passed passed, $failed failed"
[ "$failed" -eq 0 ]
