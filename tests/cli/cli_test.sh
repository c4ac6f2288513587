#!/usr/bin/env bash
# The `olp` command as a user runs it. Usage: cli_test.sh OLP CASE
set -u
olp=$1
case_name=$2

fail() { echo "FAIL: $*" >&2; exit 1; }

# Runs olp, keeping stdout, stderr and the exit status in $out, $err, $rc.
run() {
  local e
  e=$(mktemp)
  out=$("$olp" "$@" 2>"$e")
  rc=$?
  err=$(cat "$e")
  rm -f "$e"
}

# JSON of `olp ik --json` on stdin -> the first in-range solution's joints, comma-separated.
first_in_range_joints() {
  if command -v jq >/dev/null 2>&1; then
    jq -r '[.solutions[] | select(.in_range)][0].joints // empty | map(tostring) | join(",")'
  else
    python3 -c '
import json, sys
s = [x for x in json.load(sys.stdin)["solutions"] if x["in_range"]]
print(",".join(repr(v) for v in s[0]["joints"]) if s else "")'
  fi
}

# `olp fk` text output on stdin -> the controller position line's numbers.
controller_line() { sed -n 's/^controller position (X, Y, Z, P, R): //p'; }

case $case_name in
  fk_straight_out)
    run fk --robot rvm1 --joints 0,0,0,90,0
    [ "$rc" -eq 0 ] || fail "exit $rc: $err"
    grep -q '0\.0, 589\.0, 300\.0, 0\.0, 0\.0' <<<"$out" || fail "no straight-out position in: $out"
    run fk --robot RVM1 --joints 0,0,0,90,0 --json
    [ "$rc" -eq 0 ] || fail "fk --json exit $rc: $err"
    ;;
  ik_round_trip)
    for pose in "0,589,300,0,0" "0,250,-39,-90,0" "250,100,-39,-90,0" "245.2,424.7,326.8,-10,-15" \
                "-372.4,215,72.4,-70,100" "247.1,-142.6,286.7,-70,-170" "-82.5,467.7,-23.1,-40,-45"; do
      run ik --robot rvm1 --pose "$pose" --json
      [ "$rc" -eq 0 ] || fail "ik $pose: exit $rc: $err"
      joints=$(first_in_range_joints <<<"$out")
      [ -n "$joints" ] || fail "ik $pose: no in-range solution in: $out"
      run fk --robot rvm1 --joints "$joints"
      [ "$rc" -eq 0 ] || fail "fk $joints: exit $rc: $err"
      expected=$(python3 -c 'import sys; print(", ".join("%.1f" % float(v) for v in sys.argv[1].split(",")))' "$pose")
      got=$(controller_line <<<"$out")
      [ "$got" = "$expected" ] || fail "ik $pose -> fk $joints gives '$got', expected '$expected'"
    done
    ;;
  ik_unreachable_exits_1)
    run ik --robot rvm1 --pose 0,900,300,0,0
    [ "$rc" -eq 1 ] || fail "exit $rc, expected 1"
    grep -q 'unreachable' <<<"$out" || fail "no reason given: $out"
    run ik --robot rvm1 --pose 0,900,300,0,0 --json
    [ "$rc" -eq 1 ] || fail "--json: exit $rc, expected 1"
    ;;
  bad_joint_count_exits_2)
    run fk --robot rvm1 --joints 0,0,0
    [ "$rc" -eq 2 ] || fail "exit $rc, expected 2"
    [[ $err == "olp: "* ]] || fail "message does not start with 'olp: ': $err"
    [ "$err" = "olp: --joints: expected 5 values, got 3" ] || fail "message: $err"
    run fk --robot rvm1 --joints 0,0,x,90,0
    [ "$rc" -eq 2 ] || fail "not a number: exit $rc, expected 2"
    [[ $err == "olp: "* ]] || fail "message does not start with 'olp: ': $err"
    ;;
  unknown_model_exits_2)
    run fk --robot nosuchrobot --joints 0,0,0,90,0
    [ "$rc" -eq 2 ] || fail "exit $rc, expected 2"
    [[ $err == "olp: unknown robot model 'nosuchrobot'"* ]] || fail "message: $err"
    run ik --robot nosuchrobot --pose 0,589,300,0,0
    [ "$rc" -eq 2 ] || fail "ik: exit $rc, expected 2"
    ;;
  version)
    run --version
    [ "$rc" -eq 0 ] || fail "exit $rc"
    [ "$out" = "olp 0.1.0" ] || fail "printed '$out'"
    ;;
  help)
    for cmd in fk ik; do
      run "$cmd" --help
      [ "$rc" -eq 0 ] || fail "$cmd --help: exit $rc"
      grep -q -- '--robot' <<<"$out" || fail "$cmd --help does not show --robot: $out"
    done
    run
    [ "$rc" -eq 2 ] || fail "no subcommand: exit $rc, expected 2"
    ;;
  *)
    fail "unknown case '$case_name'"
    ;;
esac
exit 0
