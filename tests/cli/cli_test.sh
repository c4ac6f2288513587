#!/usr/bin/env bash
# The `olp` command as a user runs it. Usage: cli_test.sh OLP CASE
set -u
case_name=$2
source "$(dirname "$0")/common.sh"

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
# belt_cell CELL: CELL with a belt that runs on output 1, a feeder of block_a every 4 s onto it
# and a photo-eye across it on input 1.
belt_cell() {
  cat "$1"
  cat <<'OLP'
DEVICES
1 conveyor belt 500 120 60 100 run out 1
2 feeder supply block_a every 4
3 photoeye eye 130 230 80 130 370 80 in 1
DEVICE POSITIONS
1 -100 300 0 0 0 0
2 -330 300 60 0 0 0
OLP
}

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
  info_pick_place)
    # The whole output: every object's mass and friction as physics takes them (a fixed one
    # has no mass; 30 mm blocks at 0.7 g/cm3 weigh 18.9 g; the table's friction is the
    # default), every vetting setting.
    run info "$cell"
    [ "$rc" -eq 0 ] || fail "exit $rc: $err"
    [ "$out" = "cell: $cell
robots: 1
  1 RVM1 (5 joints)  base x 0.0 y 0.0 z 0.0  rz 90.0 ry 0.0 rx 0.0
objects: 4
  1 table        fixed box 600 500 20         x 0.0 y 150.0 z -20.0  rz 0.0 ry 0.0 rx 0.0  mass - friction 0.6
  2 block_a      free  box 30 30 30           x -160.0 y 220.0 z 0.0  rz 0.0 ry 0.0 rx 0.0  mass 0.0189 kg friction 0.5
  3 block_b      free  box 30 30 30           x -60.0 y 290.0 z 0.0  rz 0.0 ry 0.0 rx 0.0  mass 0.0189 kg friction 0.5
  4 block_c      free  box 30 30 30           x -180.0 y 320.0 z 0.0  rz 0.0 ry 0.0 rx 0.0  mass 0.0189 kg friction 0.5
floor: -20
cameras: 2  lights: 2  materials: 2
checks: clearance 5 mm, tolerance 0.1 mm, grasp_tolerance 1 mm, settle 2 mm 5 deg, tip 15 deg, physics on" ] \
      || fail "info: $out"
    # A mass given, tip and allow set: in the text's last lines and in the whole JSON (its
    # numbers to 9 digits).
    sed -e 's/^2 free friction 0.5$/2 free mass 0.05 friction 0.5/' \
        -e 's/^clearance 5$/clearance 5\ntip 20\nallow block_* table/' "$cell" >"$tmp/c.olp"
    run info "$tmp/c.olp"
    [ "$rc" -eq 0 ] || fail "exit $rc: $err"
    [ "$(tail -n 2 <<<"$out")" = "checks: clearance 5 mm, tolerance 0.1 mm, grasp_tolerance 1 mm, settle 2 mm 5 deg, tip 20 deg, physics on
  allow block_* table" ] || fail "info, tip and allow: $out"
    grep -q '^  2 block_a .*  mass 0.05 kg friction 0.5$' <<<"$out" || fail "info, a given mass: $out"
    run info "$tmp/c.olp" --json
    [ "$rc" -eq 0 ] || fail "--json: exit $rc: $err"
    printf '%s' "$out" >"$tmp/info.json"
    python3 - "$tmp/c.olp" "$tmp/info.json" <<'PY' || fail "info --json: $out"
import json, sys
def rounded(v):
    if isinstance(v, float): return round(v, 9) + 0.0
    if isinstance(v, list): return [rounded(x) for x in v]
    if isinstance(v, dict): return {k: rounded(x) for k, x in v.items()}
    return v
def pose(x, y, z, rz=0.0, rx=0.0): return {"x": x, "y": y, "z": z, "rz": rz, "ry": 0.0, "rx": rx}
def obj(i, name, shape, p, fixed, mass, friction):
    return {"index": i, "name": name, "shape": shape, "pose": p, "fixed": fixed, "mass": mass,
            "friction": friction}
want = {
    "cell": sys.argv[1],
    "robots": [{"index": 1, "model": "RVM1", "joints": 5, "base": pose(0.0, 0.0, 0.0, 90.0),
                "tool": pose(0.0, 0.0, 179.0, 0.0, 180.0)}],
    "objects": [obj(1, "table", "box 600 500 20", pose(0.0, 150.0, -20.0), True, None, 0.6),
                obj(2, "block_a", "box 30 30 30", pose(-160.0, 220.0, 0.0), False, 0.05, 0.5),
                obj(3, "block_b", "box 30 30 30", pose(-60.0, 290.0, 0.0), False, 0.0189, 0.5),
                obj(4, "block_c", "box 30 30 30", pose(-180.0, 320.0, 0.0), False, 0.0189, 0.5)],
    "floor": -20.0, "cameras": 2, "lights": 2,
    "checks": {"clearance": 5.0, "tolerance": 0.1, "grasp_tolerance": 1.0, "settle": [2.0, 5.0],
               "tip": 20.0, "physics": True, "allow": [["block_*", "table"]]},
    "devices": [], "wiring": {"inputs": {}, "outputs": {}},
}
got = rounded(json.load(open(sys.argv[2])))
assert got == want, json.dumps(got, sort_keys=True)
PY
    ;;
  info_devices)
    # The cell of docs/devices.md: each device with its pose and what it does, the wiring by
    # bit, in the text and in the JSON.
    cat "$cell" - >"$tmp/d.olp" <<'OLP'
OBJECT GEOMETRY
5 box 40 40 30
OBJECT NAMES
5 box_1
DEVICES
1 conveyor belt 500 120 60 100 run out 1
2 feeder supply box_1 every 4 count 18
3 photoeye eye 130 230 80 130 370 80 in 1
DEVICE POSITIONS
1 -100 300 0 0 0 0
2 -330 300 60 0 0 0
OLP
    # The pick-place cell has its own OBJECT GEOMETRY and OBJECT NAMES: merge the two.
    python3 - "$tmp/d.olp" <<'PY'
import sys
text = open(sys.argv[1]).read()
extra = text[text.rindex("OBJECT GEOMETRY\n5 box"):]
text = text[: -len(extra)]
geometry, rest = extra.split("OBJECT NAMES\n")
names, devices = rest.split("DEVICES\n")
text = text.replace("OBJECT GEOMETRY\n", geometry, 1).replace("OBJECT NAMES\n", "OBJECT NAMES\n" + names, 1)
open(sys.argv[1], "w").write(text + "DEVICES\n" + devices)
PY
    run info "$tmp/d.olp"
    [ "$rc" -eq 0 ] || fail "exit $rc: $err"
    grep -qx '  5 box_1        free  box 40 40 30 .*' <<<"$out" || fail "info, the feeder's object: $out"
    [ "$(grep -A4 '^devices:' <<<"$out")" = "devices: 3
  1 conveyor  belt         x -100.0 y 300.0 z 0.0  rz 0.0 ry 0.0 rx 0.0  belt 500 x 120 x 60 mm at 100 mm/s along x, runs while output bit 1 is on
  2 feeder    supply       x -330.0 y 300.0 z 60.0  rz 0.0 ry 0.0 rx 0.0  copies box_1 (named box_1#1, box_1#2, ...) every 4 s, at most 18
  3 photoeye  eye          x 0.0 y 0.0 z 0.0  rz 0.0 ry 0.0 rx 0.0  beam (130 230 80) to (130 370 80), sets input bit 1
wiring: inputs 1 eye; outputs 1 belt" ] || fail "info, devices: $out"
    run info "$tmp/d.olp" --json
    [ "$rc" -eq 0 ] || fail "--json: exit $rc: $err"
    printf '%s' "$out" >"$tmp/info.json"
    python3 - "$tmp/info.json" <<'PY' || fail "info --json, devices: $out"
import json, sys
got = json.load(open(sys.argv[1]))
def pose(x, y, z): return {"x": x, "y": y, "z": z, "rz": 0.0, "ry": 0.0, "rx": 0.0}
want = [
    {"index": 1, "name": "belt", "type": "conveyor", "fields": "500 120 60 100 run out 1",
     "description": "belt 500 x 120 x 60 mm at 100 mm/s along x, runs while output bit 1 is on",
     "pose": pose(-100.0, 300.0, 0.0), "in": None, "out": 1},
    {"index": 2, "name": "supply", "type": "feeder", "fields": "box_1 every 4 count 18",
     "description": "copies box_1 (named box_1#1, box_1#2, ...) every 4 s, at most 18",
     "pose": pose(-330.0, 300.0, 60.0), "in": None, "out": None},
    {"index": 3, "name": "eye", "type": "photoeye", "fields": "130 230 80 130 370 80 in 1",
     "description": "beam (130 230 80) to (130 370 80), sets input bit 1",
     "pose": pose(0.0, 0.0, 0.0), "in": 1, "out": None},
]
assert got["devices"] == want, json.dumps(got["devices"], indent=1)
assert got["wiring"] == {"inputs": {"1": ["eye"]}, "outputs": {"1": ["belt"]}}, got["wiring"]
PY
    # A bad device is an input error at its line.
    { cat "$cell"; printf 'DEVICES\n1 conveyor belt 500 120 60 0\n'; } >"$tmp/bad.olp"
    run info "$tmp/bad.olp"
    [ "$rc" -eq 2 ] || fail "bad device: exit $rc, expected 2"
    line=$(wc -l <"$tmp/bad.olp")
    [ "$err" = "olp: $tmp/bad.olp:$line: DEVICES: SPEED: expected a value in 0.001..2000 mm/s, got 0" ] \
      || fail "bad device: $err"
    ;;
  path_devices)
    # A program on a cell with devices runs on their clock: it starts the belt, waits on the
    # eye every 0.3 s, and moves on at 4.5 s, the first look after the fed block's front meets
    # the beam (4.45 s: 445 mm at 100 mm/s).
    belt_cell "$cell" >"$tmp/d.olp"
    printf '%s\n' "PD 1, 0.0, 300.0, 150.0, -90.0, 0.0" "PD 2, 100.0, 300.0, 150.0, -90.0, 0.0" \
      "10 MO 1" "20 OB +1" "30 TI 3" "40 TB -1, 30" "50 OB -1" "60 MO 2" "70 ED" >"$tmp/w.mvm"
    run path "$tmp/d.olp" "$tmp/w.mvm"
    [ "$rc" -eq 0 ] || fail "exit $rc: $err"
    grep -q '^program: .*w.mvm (17 points, 16 segments)$' <<<"$out" || fail "points: $out"
    grep -Eq '^ +16  16 -> 17 +4\.500 ' <<<"$out" || fail "the move after the wait: $out"
    ;;
  vet_devices)
    # The report's tally of the parts: the program takes the first block off the belt where
    # the eye stopped it and puts it on the table; the belt ran 4.5 s, so the feeder made two.
    belt_cell "$cell" >"$tmp/d.olp"
    printf '%s\n' "PD 1, 0.0, 300.0, 150.0, -90.0, 0.0" "PD 3, 120.0, 300.0, 75.0, -90.0, 0.0" \
      "PD 4, 150.0, 250.0, 15.0, -90.0, 0.0" "10 MO 1, O" "20 OB +1" "30 TI 3" "40 TB -1, 30" \
      "50 OB -1" "60 MO 3, O" "70 GC" "80 MO 1, C" "90 MO 4, C" "100 GO" "110 MO 1, O" "120 ED" \
      >"$tmp/p.mvm"
    run vet "$tmp/d.olp" "$tmp/p.mvm" --no-physics --json "$tmp/r.json" --html "$tmp/r.html"
    [ "$rc" -le 1 ] || fail "exit $rc: $err"
    cycle=$(sed -n 's/^cycle time: \([0-9.]*\) s.*/\1/p' <<<"$out")
    want=$(python3 -c "import sys; t = float(sys.argv[1]); print(f'parts: 2 in, 1 placed, 0 dropped; {t:.3f} s a part, {3600 / t:.1f} parts an hour')" "$cycle")
    grep -qxF "$want" <<<"$out" || fail "text: want '$want' in: $out"
    python3 - "$tmp/r.json" <<'PY' || fail "json"
import json, sys
r = json.load(open(sys.argv[1]))
d, t = r["devices"], r["cycle_time"]
assert (d["parts_in"], d["placed"], d["dropped"]) == (2, 1, 0), d
assert abs(d["cycle_time_per_part"] - t) < 1e-6 and abs(d["parts_per_hour"] - 3600 / t) < 1e-3, d
PY
    grep -qF "<p id=\"parts\">$want</p>" "$tmp/r.html" || fail "html: no '$want'"
    # A cell without devices has no tally.
    run vet "$cell" "$prog" --no-physics --json "$tmp/plain.json"
    python3 -c "import json, sys; assert 'devices' not in json.load(open(sys.argv[1]))" "$tmp/plain.json" \
      || fail "a tally for a cell without devices"
    grep -q '^parts: ' <<<"$out" && fail "a parts line for a cell without devices"
    ;;
  path_csv)
    run path "$cell" "$prog" --csv "$tmp/frames.csv" --fps 10
    [ "$rc" -eq 0 ] || fail "exit $rc: $err"
    grep -q '^cycle time: ' <<<"$out" || fail "no cycle time in: $out"
    [ "$(head -1 "$tmp/frames.csv")" = "t,j1,j2,j3,j4,j5,j6,grip" ] || fail "csv header"
    # One row per frame at 10 per second from 0 to the cycle time, plus the last moment.
    python3 - "$tmp/frames.csv" "$out" <<'PY' || fail "csv rows"
import sys
rows = open(sys.argv[1]).read().splitlines()[1:]
cycle = float([l for l in sys.argv[2].splitlines() if l.startswith("cycle time")][0].split()[2])
ts = [float(r.split(",")[0]) for r in rows]
assert ts[0] == 0 and abs(ts[-1] - cycle) < 1e-3, (ts[0], ts[-1], cycle)
assert all(abs(b - a - 0.1) < 1e-3 for a, b in zip(ts, ts[1:-1])), "step"
assert all(len(r.split(",")) == 8 for r in rows)
PY
    run path "$cell" "$prog" --fps 0
    [ "$rc" -eq 2 ] || fail "--fps 0: exit $rc, expected 2"
    ;;
  export_dialects)
    run export "$cell" "$prog" --dialect rvm1-basic -o "$tmp/p.bas"
    [ "$rc" -eq 0 ] || fail "exit $rc: $err"
    [ "$(head -1 "$tmp/p.bas")" = 'OPEN "COM1:9600,E,7,2,CS5000,DS5000" FOR RANDOM AS #1' ] || fail "first line"
    [ "$(tail -1 "$tmp/p.bas")" = 'END' ] || fail "last line"
    [ "$(grep -c '^PRINT #1, "PD ' "$tmp/p.bas")" -eq 26 ] || fail "one PD per point"
    run export "$cell" "$prog" --dialect movemaster
    [ "$rc" -eq 0 ] || fail "movemaster: exit $rc: $err"
    [[ $out == "TL 107.0"$'\r'* ]] || fail "movemaster does not start with TL 107.0 CR LF"
    run export "$cell" "$prog" --dialect val2
    [ "$rc" -eq 2 ] || fail "unknown dialect: exit $rc, expected 2"
    # A program that crushes its block fails vetting: nothing is written unless --force.
    cp "$cell" "$tmp/c.olp"
    awk '$1 == 4 && NF == 12 { $12 = "20.0" } { print }' "$prog" > "$tmp/c.pts"
    run export "$tmp/c.olp" "$tmp/c.pts" --dialect movemaster -o "$tmp/c.txt"
    [ "$rc" -eq 1 ] || fail "failing program: exit $rc, expected 1"
    [ ! -e "$tmp/c.txt" ] || fail "a failing program was written"
    grep -q 'grasp_crush' <<<"$err" || fail "no reason: $err"
    run export "$tmp/c.olp" "$tmp/c.pts" --dialect movemaster -o "$tmp/c.txt" --force
    [ "$rc" -eq 0 ] || fail "--force: exit $rc"
    [ -s "$tmp/c.txt" ] || fail "--force wrote nothing"
    ;;
  export_pd_ambiguous)
    # The hand tilted back over the waist axis (point 2) and the tool on it (point 3): the
    # controller would read their PD values as other configurations. Refused unless --force.
    pd=$root/scenes/faults/pd-ambiguous
    run export "$pd/pd-ambiguous.olp" "$pd/pd-ambiguous.pts" --dialect movemaster -o "$tmp/pd.txt"
    [ "$rc" -eq 1 ] || fail "exit $rc, expected 1: $err"
    [ ! -e "$tmp/pd.txt" ] || fail "a program the controller would misread was written"
    grep -q '^olp: FAIL pd_ambiguous: point 2: the tool point lies 155.1 mm behind the waist axis; the controller turns the waist toward it' <<<"$err" \
      || fail "no message for point 2: $err"
    grep -q '^olp: FAIL pd_ambiguous: point 3: the tool point lies 0.6 mm from the waist axis' <<<"$err" \
      || fail "no message for point 3: $err"
    grep -q 'pd_ambiguous: point [14]' <<<"$err" && fail "a point read as it is was flagged: $err"
    grep -q '^olp: vetting says fail: nothing written (--force writes anyway)' <<<"$err" || fail "no refusal: $err"
    run export "$pd/pd-ambiguous.olp" "$pd/pd-ambiguous.pts" --dialect movemaster -o "$tmp/pd.txt" --force
    [ "$rc" -eq 0 ] || fail "--force: exit $rc: $err"
    [ "$(grep -c '^PD ' "$tmp/pd.txt")" -eq 4 ] || fail "--force: not one PD per point: $(cat "$tmp/pd.txt")"
    ;;
  movemaster_programs)
    # The exported code, read back, vets as the .pts it came from (docs/movemaster.md).
    for d in movemaster rvm1-basic; do
      ext=mvm; [ $d = rvm1-basic ] && ext=bas
      run export "$cell" "$prog" --dialect $d -o "$tmp/p.$ext"
      [ "$rc" -eq 0 ] || fail "export $d: exit $rc: $err"
      run vet "$cell" "$tmp/p.$ext"
      [ "$rc" -eq 0 ] || fail "vet $d read back: exit $rc: $out $err"
      grep -q '^verdict: pass' <<<"$out" || fail "$d read back: $out"
      run path "$cell" "$tmp/p.$ext"
      [ "$rc" -eq 0 ] || fail "path $d read back: exit $rc: $err"
      grep -q '(26 points, 25 segments)' <<<"$out" || fail "$d read back path: $out"
    done
    # A controller error names its line in the text report and the JSON report.
    mm=$root/scenes/movemaster/undefined-position
    run vet "$mm/undefined-position.olp" "$mm/undefined-position.mvm" --json "$tmp/u.json"
    [ "$rc" -eq 1 ] || fail "undefined position: exit $rc, expected 1: $err"
    grep -qF "FAIL controller_error: $mm/undefined-position.mvm:18: MO 5, C: the controller stops: position 5 is not defined" <<<"$out" \
      || fail "no line in the text report: $out"
    python3 -c 'import json,sys; f=json.load(open(sys.argv[1]))["findings"][-1]; assert (f["kind"], f["line"], f["command"]) == ("controller_error", 18, "MO 5, C"), f' "$tmp/u.json" \
      || fail "no line in the JSON report"
    # A loop that never ends stops at --max-steps.
    mm=$root/scenes/movemaster/waits-forever
    run vet "$mm/waits-forever.olp" "$mm/waits-forever.mvm" --max-steps 10
    [ "$rc" -eq 1 ] || fail "runaway: exit $rc, expected 1: $err"
    grep -qF "FAIL runaway: $mm/waits-forever.mvm:11: EQ 1, 60: the run does not end: more than 10 commands run: the loop of lines 10..12 (stored lines 30..50) does not end" <<<"$out" \
      || fail "runaway: $out"
    # A syntax error is exit 2 with the file and line, before anything runs.
    printf "MO 1\nMO 700\n" > "$tmp/bad.mvm"
    run vet "$cell" "$tmp/bad.mvm"
    [ "$rc" -eq 2 ] || fail "bad program: exit $rc, expected 2"
    [ "$err" = "olp: $tmp/bad.mvm:2: MO operand a: expected a whole number in 1..629, got '700'" ] || fail "message: $err"
    # The studio reads a Movemaster program as vet does: a syntax error before anything serves.
    run studio "$cell" "$tmp/bad.mvm" --no-open
    [ "$rc" -eq 2 ] || fail "studio on a bad program: exit $rc, expected 2"
    [ "$err" = "olp: $tmp/bad.mvm:2: MO operand a: expected a whole number in 1..629, got '700'" ] || fail "studio: $err"
    # A cell with devices does not take a Movemaster program in the studio yet, and says so.
    dv=$root/scenes/devices/palletising
    run studio "$dv/palletising.olp" "$dv/palletising.mvm" --no-open
    [ "$rc" -eq 2 ] || fail "studio with devices: exit $rc, expected 2"
    [ "$err" = "olp: $dv/palletising.mvm: the studio does not run a Movemaster program in a cell with devices yet (olp path, vet and export do)" ] || fail "studio with devices: $err"
    # MC runs: through an undefined position the controller stops at the MC.
    printf "PD 1, 0.0, 300.0, 150.0, -90.0, 0.0\nMC 1, 2\n" > "$tmp/mc.mvm"
    run vet "$cell" "$tmp/mc.mvm"
    [ "$rc" -eq 1 ] || fail "MC through an undefined position: exit $rc, expected 1: $err"
    grep -qF "FAIL controller_error: $tmp/mc.mvm:2: MC 1, 2: the controller stops: position 2 is not defined" <<<"$out" \
      || fail "MC: $out"
    ;;
  movemaster_io)
    # Input bits from --inputs, each outcome of an open test with --branches all, and a path
    # that says where its run stopped (docs/movemaster.md).
    mm=$root/scenes/movemaster/tb-branch
    run vet "$mm/tb-branch.olp" "$mm/tb-branch.mvm"
    [ "$rc" -eq 0 ] || fail "bit 0 open (0): exit $rc, expected 0: $out $err"
    printf '; the reject signal\n0 0=1\n' > "$tmp/in.txt"
    run vet "$mm/tb-branch.olp" "$mm/tb-branch.mvm" --inputs "$tmp/in.txt"
    [ "$rc" -eq 1 ] || fail "bit 0 on: exit $rc, expected 1: $out $err"
    grep -qF "FAIL collision: $mm/tb-branch.mvm:32: MO 7, C: rvm1.finger_right collides with block_c" <<<"$out" \
      || fail "bit 0 on: $out"
    printf '0 0=1\n1 9=1\n' > "$tmp/bad.txt"
    run vet "$mm/tb-branch.olp" "$mm/tb-branch.mvm" --inputs "$tmp/bad.txt"
    [ "$rc" -eq 2 ] || fail "bad inputs: exit $rc, expected 2"
    [ "$err" = "olp: $tmp/bad.txt:2: expected BIT=0 or BIT=1 with BIT in 0..7, got '9=1'" ] || fail "bad inputs: $err"
    run vet "$cell" "$prog" --inputs "$tmp/in.txt"
    [ "$rc" -eq 2 ] || fail "inputs for a .pts: exit $rc, expected 2"
    [ "$err" = "olp: --inputs $tmp/in.txt: input bits are for a Movemaster program (.mvm, .bas), and $prog is a points file" ] || fail "inputs for a .pts: $err"
    run vet "$mm/tb-branch.olp" "$mm/tb-branch.mvm" --branches all --json "$tmp/b.json"
    [ "$rc" -eq 1 ] || fail "branches: exit $rc, expected 1: $out $err"
    grep -qxF "run 2 of 2: outcomes:" <<<"$out" || fail "branches: $out"
    grep -qxF "  $mm/tb-branch.mvm:21: TB +0, 200: input bit 0 on" <<<"$out" || fail "branches: $out"
    grep -qxF "runs: 2 (1 pass, 0 warn, 1 fail)" <<<"$out" || fail "branches: $out"
    [ "$(tail -n 1 <<<"$out")" = "program verdict: fail" ] || fail "branches: $out"
    python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
assert j["format"] == "olp-vet-branches" and j["verdict"] == "fail" and j["not_run"] == 0, j["verdict"]
assert [r["verdict"] for r in j["runs"]] == ["pass", "fail"], [r["verdict"] for r in j["runs"]]
assert j["runs"][1]["outcomes"] == [sys.argv[2] + ":21: TB +0, 200: input bit 0 on"], j["runs"][1]["outcomes"]
assert j["runs"][1]["report"]["verdict"] == "fail"' "$tmp/b.json" "$mm/tb-branch.mvm" || fail "branches json"
    run vet "$mm/tb-branch.olp" "$mm/tb-branch.mvm" --branches all --max-branches 1
    [ "$rc" -eq 0 ] || fail "one branch: exit $rc, expected 0: $out $err"
    grep -qxF "WARN 1 outcome of open input tests not run: past --max-branches 1" <<<"$out" || fail "one branch: $out"
    [ "$(tail -n 1 <<<"$out")" = "program verdict: warn" ] || fail "one branch: $out"
    run vet "$mm/tb-branch.olp" "$mm/tb-branch.mvm" --branches all --max-branches 1 --strict
    [ "$rc" -eq 1 ] || fail "one branch, strict: exit $rc, expected 1"
    run vet "$cell" "$prog" --branches all
    [ "$rc" -eq 2 ] || fail "branches of a .pts: exit $rc, expected 2"
    [ "$err" = "olp: --branches: $prog is a points file, which has no input tests (a Movemaster program has: .mvm, .bas)" ] || fail "branches of a .pts: $err"
    run vet "$mm/tb-branch.olp" "$mm/tb-branch.mvm" --branches some
    [ "$rc" -eq 2 ] || fail "--branches some: exit $rc, expected 2"
    # olp export warns where the exported code, as the robot runs it, comes closer than the
    # program; pick-place's does not. (missed-grasp's .pts claims a grasp the closing hand does
    # not make, so its code carries nothing and the hand passes closer to the block.)
    run export "$cell" "$prog" --dialect movemaster -o "$tmp/pp.mvm"
    [ "$rc" -eq 0 ] && [ -z "$err" ] || fail "pick-place export: exit $rc: $err"
    mg=$root/scenes/faults/missed-grasp
    run export "$mg/missed-grasp.olp" "$mg/missed-grasp.pts" --dialect movemaster --force -o "$tmp/mg.mvm"
    [ "$rc" -eq 0 ] || fail "missed-grasp export: exit $rc: $err"
    grep -qxF "olp: warning: the exported code as the robot runs it (PD values rounded to 0.1) comes closer than the program, by more than the tolerance 0.1 mm: segment 3 (points 3 -> 4): rvm1.finger_left / block, 20.00 mm -> 5.00 mm" <<<"$err" \
      || fail "missed-grasp export: $err"
    # olp path of a run that stopped says where.
    mm=$root/scenes/movemaster/undefined-position
    run path "$mm/undefined-position.olp" "$mm/undefined-position.mvm"
    [ "$rc" -eq 0 ] || fail "path of a stopped run: exit $rc: $err"
    [ "$(tail -n 1 <<<"$out")" = "stopped: $mm/undefined-position.mvm:18: MO 5, C: the controller stops: position 5 is not defined" ] \
      || fail "path of a stopped run: $out"
    run path "$mm/undefined-position.olp" "$mm/undefined-position.mvm" --json
    python3 -c 'import json,sys; s=json.loads(sys.argv[1])["stop"]; assert s == {"kind": "controller_error", "line": 18, "command": "MO 5, C", "message": "position 5 is not defined"}, s' "$out" \
      || fail "path --json of a stopped run: $out"
    mm=$root/scenes/movemaster/waits-forever
    run path "$mm/waits-forever.olp" "$mm/waits-forever.mvm" --max-steps 10
    [ "$(tail -n 1 <<<"$out")" = "stopped: $mm/waits-forever.mvm:11: EQ 1, 60: the run does not end: more than 10 commands run: the loop of lines 10..12 (stored lines 30..50) does not end" ] \
      || fail "path of a runaway: $out"
    ;;
  vet_exit_codes)
    run vet "$cell" "$prog" --json "$tmp/r.json"
    [ "$rc" -eq 0 ] || fail "pick-place: exit $rc: $out $err"
    grep -q '^verdict: pass' <<<"$out" || fail "verdict: $out"
    python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["format"]=="olp-vet-report" and j["verdict"]=="pass" and len(j["grasps"])==3, j' "$tmp/r.json" \
      || fail "json report"
    printf 'ROBOT MODELS\n1 RVM1\nOBJECT POSITIONS\n1 0 0 0 0 0\n' > "$tmp/bad.olp"
    run vet "$tmp/bad.olp" "$prog"
    [ "$rc" -eq 2 ] || fail "bad cell: exit $rc, expected 2"
    [[ $err == "olp: $tmp/bad.olp:4: "* ]] || fail "message: $err"
    ;;
  studio_serves_and_stops)
    run studio "$tmp/none.olp" --no-open
    [ "$rc" -eq 2 ] || fail "missing cell: exit $rc, expected 2"
    printf 'JOINT ANGLES\n1 1 0 9 1 0 0 0 0 0 0 60 extra\n' > "$tmp/bad.pts"
    run studio "$cell" "$tmp/bad.pts" --no-open
    [ "$rc" -eq 2 ] || fail "broken program: exit $rc, expected 2"
    run studio "$cell" --no-open --token 'a b'
    [ "$rc" -eq 2 ] || fail "bad token: exit $rc, expected 2"
    "$olp" studio "$cell" "$prog" --no-open --token t0k >"$tmp/out" 2>&1 &
    pid=$!
    for _ in $(seq 50); do grep -q 'Ctrl-C' "$tmp/out" && break; sleep 0.1; done
    url=$(grep -o 'http://127.0.0.1:[0-9]*' "$tmp/out") || fail "no URL: $(cat "$tmp/out")"
    grep -q "$url/?token=t0k" "$tmp/out" || fail "URL without the token: $(cat "$tmp/out")"
    python3 - "$url" <<'PY' || fail "requests"
import sys, urllib.request, urllib.error
url = sys.argv[1]
def status(path, token=None, data=None):
    req = urllib.request.Request(url + path, data=data)
    if token: req.add_header("X-Olp-Token", token)
    try:
        return urllib.request.urlopen(req, timeout=5).status
    except urllib.error.HTTPError as e:
        return e.code
assert status("/api/state") == 403
assert status("/api/state", "t0k") == 200
assert status("/api/jog", "t0k", b'{"axis":"z","delta":-5}') == 200
PY
    kill -INT "$pid"
    wait "$pid"
    rc=$?
    [ "$rc" -eq 0 ] || fail "Ctrl-C: exit $rc, expected 0"
    grep -q 'olp studio: stopped' "$tmp/out" || fail "no stop message: $(cat "$tmp/out")"
    ;;
  vet_html_stdout)
    # --html - writes the page to standard output (and no text report), no file named '-'.
    (cd "$tmp" && "$olp" vet "$cell" "$prog" --no-physics --html - > page.html 2> err.txt)
    rc=$?
    [ "$rc" -eq 0 ] || fail "exit $rc: $(cat "$tmp/err.txt")"
    [ ! -e "$tmp/-" ] || fail "wrote a file named -"
    head -c 15 "$tmp/page.html" | grep -q '<!DOCTYPE html>' || fail "not a page: $(head -c 80 "$tmp/page.html")"
    grep -q '^verdict:' "$tmp/page.html" && fail "the text report is mixed into the page"
    tail -c 10 "$tmp/page.html" | grep -q '</html>' || fail "page not whole"
    run vet "$cell" "$prog" --json - --html -
    [ "$rc" -eq 2 ] || fail "--json - --html -: exit $rc, expected 2"
    ;;
  *)
    fail "unknown case '$case_name'"
    ;;
esac
exit 0
