#!/usr/bin/env bash
# Bad input and hostile use of the `olp` command, one case a row: outputs into devices, pipes,
# links and full disks, files that are folders, numbers far out of range, unknown words.
# Each case checks the exit status and the message by its text. Usage: hostile_test.sh OLP CASE
set -u
case_name=$2
source "$(dirname "$0")/common.sh"

expect() {  # expect RC MESSAGE: the exit status and the whole of standard error
  [ "$rc" -eq "$1" ] || fail "exit $rc, expected $1: $err"
  [ "$err" = "$2" ] || fail "message: '$err', expected '$2'"
}

# A copy of the pick-place cell with `sed` expressions applied; prints its path.
cell_with() {
  local c=$tmp/cell.olp
  sed "$@" "$cell" >"$c"
  echo "$c"
}
line_of() { grep -n -- "$1" "$2" | head -n 1 | cut -d: -f1; }  # first line holding TEXT in FILE
mode_of() { stat -c %a "$1"; }

case $case_name in
  output_keeps_mode)
    printf 'old\n' >"$tmp/r.json"
    chmod 600 "$tmp/r.json"
    run vet "$cell" "$prog" --no-physics --json "$tmp/r.json"
    [ "$rc" -eq 0 ] || fail "exit $rc: $err"
    [ "$(mode_of "$tmp/r.json")" = 600 ] || fail "mode became $(mode_of "$tmp/r.json")"
    grep -q '"verdict"' "$tmp/r.json" || fail "not the report: $(head -c 200 "$tmp/r.json")"
    ;;
  output_through_symlink)
    mkdir "$tmp/real"
    ln -s real/prog.bas "$tmp/link.bas"
    run export "$cell" "$prog" --dialect rvm1-basic --no-physics -o "$tmp/link.bas"
    [ "$rc" -eq 0 ] || fail "exit $rc: $err"
    [ -L "$tmp/link.bas" ] || fail "the link was replaced by a file"
    grep -q 'PD' "$tmp/real/prog.bas" || fail "the link's target holds no program"
    ;;
  output_into_device)
    # As root a broken writer would replace /dev/null itself: use a null device of our own.
    dev=/dev/null
    if [ "$(id -u)" -eq 0 ] && mknod "$tmp/null" c 1 3 2>/dev/null; then dev=$tmp/null; fi
    run vet "$cell" "$prog" --no-physics --json "$dev" --html "$dev"
    [ "$rc" -eq 0 ] || fail "exit $rc: $err"
    [ -c "$dev" ] || fail "$dev is no longer a device"
    ls -a "$(dirname "$dev")" | grep -q '^\.null\.tmp' && fail "a temporary file was left beside $dev"
    ;;
  output_into_pipe)
    mkfifo "$tmp/fifo"
    cat "$tmp/fifo" >"$tmp/from-pipe" &
    reader=$!
    run path "$cell" "$prog" --csv "$tmp/fifo"
    wait "$reader"
    [ "$rc" -eq 0 ] || fail "exit $rc: $err"
    [ -p "$tmp/fifo" ] || fail "the pipe was replaced by a file"
    [ "$(head -n 1 "$tmp/from-pipe")" = "t,j1,j2,j3,j4,j5,j6,grip" ] || fail "pipe got: $(head -n 2 "$tmp/from-pipe")"
    ;;
  output_to_dev_stdout)
    "$olp" export "$cell" "$prog" --dialect movemaster --no-physics -o /dev/stdout 2>"$tmp/err" | cat >"$tmp/out"
    grep -q '^PD 1,' "$tmp/out" || fail "nothing came through /dev/stdout: $(cat "$tmp/err")"
    "$olp" export "$cell" "$prog" --dialect movemaster --no-physics -o /dev/stdout >"$tmp/file" 2>"$tmp/err" \
      || fail "into a file through /dev/stdout: $(cat "$tmp/err")"
    grep -q '^PD 1,' "$tmp/file" || fail "nothing in the file behind /dev/stdout"
    ;;
  output_missing_folder)
    run export "$cell" "$prog" --dialect movemaster --no-physics -o "$tmp/no/such/p.txt"
    expect 2 "olp: $tmp/no/such/p.txt: cannot write the file (No such file or directory)"
    ;;
  stdout_full)
    for args in "export $cell $prog --dialect rvm1-basic --no-physics" "info $cell" \
                "path $cell $prog --csv -" "fk --robot rvm1 --joints 0,0,0,90,0"; do
      # shellcheck disable=SC2086
      "$olp" $args >/dev/full 2>"$tmp/err"; rc=$?
      [ "$rc" -eq 2 ] || fail "$args > /dev/full: exit $rc, expected 2"
      grep -q '^olp: error while writing standard output' "$tmp/err" \
        || fail "$args > /dev/full: $(cat "$tmp/err")"
    done
    ;;
  html_to_stdout)
    cd "$tmp" || exit 1
    run vet "$cell" "$prog" --no-physics --html -
    [ "$rc" -eq 0 ] || fail "exit $rc: $err"
    [ ! -e "$tmp/-" ] || fail "wrote a file named '-'"
    [[ $out == "<!DOCTYPE html>"* ]] || fail "standard output: $(head -c 100 <<<"$out")"
    grep -q '^verdict:' <<<"$out" && fail "the text report was mixed into the page"
    ;;
  outputs_all_or_none)
    # Every command with several outputs, each way round: the one that cannot be written keeps
    # the others from being written.
    run vet "$cell" "$prog" --no-physics --json "$tmp/ok.json" --html "$tmp/missing/r.html"
    expect 2 "olp: $tmp/missing/r.html: cannot write the file (No such file or directory)"
    [ ! -e "$tmp/ok.json" ] || fail "vet: ok.json was written though r.html could not be"
    run vet "$cell" "$prog" --no-physics --html "$tmp/ok.html" --json "$tmp/missing/r.json"
    expect 2 "olp: $tmp/missing/r.json: cannot write the file (No such file or directory)"
    [ ! -e "$tmp/ok.html" ] || fail "vet: ok.html was written though r.json could not be"
    run path "$cell" "$prog" --csv "$tmp/ok.csv" --html "$tmp/missing/x.html"
    expect 2 "olp: $tmp/missing/x.html: cannot write the file (No such file or directory)"
    [ ! -e "$tmp/ok.csv" ] || fail "path: ok.csv was written though x.html could not be"
    run path "$cell" "$prog" --html "$tmp/ok.html" --csv "$tmp/missing/x.csv"
    expect 2 "olp: $tmp/missing/x.csv: cannot write the file (No such file or directory)"
    [ ! -e "$tmp/ok.html" ] || fail "path: ok.html was written though x.csv could not be"
    # Nothing on standard output either when a file cannot be written.
    run path "$cell" "$prog" --csv - --html "$tmp/missing/x.html"
    expect 2 "olp: $tmp/missing/x.html: cannot write the file (No such file or directory)"
    [ -z "$out" ] || fail "path: the CSV went to standard output though x.html could not be written"
    run path "$cell" "$prog" --csv - --html -
    expect 2 "olp: --csv - and --html - cannot both write to standard output"
    # export has one output: a program it refuses leaves the file there as it was.
    printf 'old\n' >"$tmp/p.txt"
    awk '$1 == 4 && NF == 12 { $12 = "20.0" } { print }' "$prog" >"$tmp/crush.pts"
    run export "$cell" "$tmp/crush.pts" --dialect movemaster --no-physics -o "$tmp/p.txt"
    [ "$rc" -eq 1 ] || fail "export: a failing program: exit $rc, expected 1: $err"
    [ "$(cat "$tmp/p.txt")" = old ] || fail "export: the refused program replaced p.txt"
    ;;
  clearance_not_finite)
    for v in inf nan 1e308 -1 1e6 51; do
      run vet "$cell" "$prog" --clearance "$v"
      [ "$rc" -eq 2 ] || fail "--clearance $v: exit $rc: $err"
      [[ $err == "olp: --clearance: expected a value in 0..50 mm, got "* ]] \
        || fail "--clearance $v: $err"
    done
    ;;
  unknown_subcommand)
    run vte "$cell" "$prog"
    expect 2 "olp: unknown subcommand 'vte' (the nearest is vet; subcommands: fk, ik, info, path, export, vet, regress, studio, send, controller)
Run 'olp --help' for usage."
    ;;
  folder_as_cell)
    run info "$scene"
    expect 2 "olp: $scene: is a folder, not a file"
    run vet "$scene" "$prog"
    expect 2 "olp: $scene: is a folder, not a file"
    run vet "$cell" "$scene"
    expect 2 "olp: $scene: is a folder, not a file"
    ;;
  relative_robot_path)
    # A model file beside the cell, named relative to it, from another working folder; the
    # model is named TINY, one upper-case word like a section header.
    mkdir -p "$tmp/cell/models" "$tmp/elsewhere"
    # (Without its VISUAL section, whose assets are named from robots/rvm1/.)
    sed -e 's/^RVM1$/TINY/' -e '/^VISUAL$/,$d' "$root/robots/rvm1/rvm1.robot" >"$tmp/cell/models/tiny.robot"
    sed 's/^1 RVM1$/1 models\/tiny.robot/' "$cell" >"$tmp/cell/c.olp"
    cd "$tmp/elsewhere" || exit 1
    run info "$tmp/cell/c.olp"
    [ "$rc" -eq 0 ] || fail "exit $rc: $err"
    grep -q 'TINY' <<<"$out" || fail "the model's name is not TINY: $out"
    ;;
  subnormal_numbers)
    c=$(cell_with -e 's/^-20$/1e-310/' -e 's/^clearance 5$/clearance 1e-320/')
    run info "$c"
    [ "$rc" -eq 0 ] || fail "info: exit $rc: $err"
    grep -q '1e-310' <<<"$out" || fail "info does not show the floor at 1e-310: $out"
    run vet "$c" "$prog" --no-physics
    [ "$rc" -le 1 ] || fail "vet: exit $rc: $err"
    ;;
  far_coordinates)
    c=$(cell_with 's/^2 -160.0 220.0 0.0 /2 1e160 220.0 0.0 /')
    run vet "$c" "$prog"
    expect 2 "olp: $c:$(line_of '^2 1e160' "$c"): OBJECT POSITIONS: x: expected a value within -1e6..1e6, got 1e160"
    c=$(cell_with 's/^3 box 30 30 30$/3 box 1e308 30 30/')
    run info "$c"
    expect 2 "olp: $c:$(line_of '^3 box 1e308' "$c"): OBJECT GEOMETRY: LX: expected a value in 0..2000 mm, got 1e308"
    c=$(cell_with 's/^-20$/-2e200/')
    run info "$c"
    expect 2 "olp: $c:$(line_of '^-2e200' "$c"): FLOOR: Z: expected a value within -1e6..1e6, got -2e200"
    ;;
  ik_fk_huge)
    run ik --robot rvm1 --pose 250,0,-39,1e308,0
    expect 2 "olp: --pose: expected values within -1e6..1e6, got 1e+308"
    run fk --robot rvm1 --joints 0,0,0,1e308,0
    expect 2 "olp: --joints: expected values within -1e6..1e6, got 1e+308"
    ;;
  path_huge_joints)
    for v in 1e308 1e15; do
      awk -v v="$v" '/^OBJECT STATUS/{ s = 1 } !s && /^ *3 /{ $6 = v } { print }' "$prog" >"$tmp/p.pts"
      run path "$cell" "$tmp/p.pts"
      expect 2 "olp: $tmp/p.pts:$(grep -n "^3 .* $v " "$tmp/p.pts" | cut -d: -f1): JOINT ANGLES: j1: expected a value within -1e6..1e6, got $v"
    done
    ;;
  path_csv_bounded)
    # A long path at a high rate is refused, not written row by row into gigabytes.
    awk '/^OBJECT STATUS/{ s = 1 } !s && /^ *3 /{ $6 = "900000" } { print }' "$prog" >"$tmp/p.pts"
    run path "$cell" "$tmp/p.pts" --csv "$tmp/p.csv" --fps 10000
    [ "$rc" -eq 2 ] || fail "exit $rc: $err"
    [[ $err == "olp: --csv: the path's "*" s at 10000 fps are more than 1000000 frames" ]] || fail "message: $err"
    [ ! -e "$tmp/p.csv" ] || fail "a CSV was written"
    ;;
  cell_without_robot)
    c=$(cell_with -e '/^ROBOT MODELS$/d' -e '/^1 RVM1$/d' -e '/^ROBOT POSITIONS$/,/^1 BS/d')
    n=$(wc -l <"$c")
    for cmd in path vet export; do
      run "$cmd" "$c" "$prog" --dialect movemaster
      [ "$cmd" = export ] || run "$cmd" "$c" "$prog"
      expect 2 "olp: $c:$n: the cell has no robot (no ROBOT MODELS section)"
    done
    ;;
  byu_index_out_of_range)
    printf '1 3 1 3\n1 1\n0 0 0 1 0 0 0 1 0\n1 2 -9223372036854775808\n' >"$tmp/m.byu"
    c=$(cell_with 's/^4 box 30 30 30$/4 m.byu/')
    run info "$c"
    expect 2 "olp: $c:$(line_of '^4 m.byu' "$c"): OBJECT GEOMETRY: mesh file 'm.byu': $tmp/m.byu:4: polygon 1: vertex index 9223372036854775808 out of range 1..3"
    printf '1 9223372036854775807 1 3\n1 1\n0 0 0 1 0 0 0 1 0\n1 2 -3\n' >"$tmp/m.byu"
    run info "$c"
    expect 2 "olp: $c:$(line_of '^4 m.byu' "$c"): OBJECT GEOMETRY: mesh file 'm.byu': $tmp/m.byu:4: expected 9223372036854775807 vertices (3 numbers each), the file ends after 12 numbers"
    printf '1 6148914691236517206 1 3\n1 1\n0 0 0 1 0 0 0 1 0\n1 2 -3\n' >"$tmp/m.byu"
    run info "$c"
    expect 2 "olp: $c:$(line_of '^4 m.byu' "$c"): OBJECT GEOMETRY: mesh file 'm.byu': $tmp/m.byu:4: expected 6148914691236517206 vertices (3 numbers each), the file ends after 12 numbers"
    ;;
  vet_deterministic)
    # The same report byte for byte on every run, less the timings, on one, two or three
    # sweep threads.
    for scene_dir in pick-place pallet physics/pyramid; do
      c=$(ls "$root/scenes/$scene_dir"/*.olp)
      p=$(ls "$root/scenes/$scene_dir"/*.pts)
      for k in 1 2 3; do
        "$olp" vet "$c" "$p" --jobs "$k" --json "$tmp/r$k.json" --html "$tmp/r$k.html" >"$tmp/r$k.txt" 2>&1
        sed -i -E 's/"elapsed_ms": [0-9.e+-]+/"elapsed_ms": T/' "$tmp/r$k.json"
        sed -i -E 's/, [0-9.]+ ms\)$/, T ms)/' "$tmp/r$k.txt"
        sed -i -E 's/[0-9.]+ ms/T ms/g' "$tmp/r$k.html"
      done
      for k in 2 3; do
        for ext in json txt html; do
          cmp -s "$tmp/r1.$ext" "$tmp/r$k.$ext" \
            || fail "$scene_dir: run $k's $ext report differs: $(diff "$tmp/r1.$ext" "$tmp/r$k.$ext" | head -n 10)"
        done
      done
    done
    ;;
  vet_deterministic_devices)
    # The palletising cell, vetted in the world its devices make (docs/devices.md, "The
    # vetted world"): the same report byte for byte, less the timings, on one and two sweep
    # threads, and the cell's throughput as simulated.
    d="$root/scenes/devices/palletising"
    for k in 1 2; do
      "$olp" vet "$d/palletising.olp" "$d/palletising.mvm" --jobs "$k" --json "$tmp/r$k.json" \
        --html "$tmp/r$k.html" >"$tmp/r$k.txt" 2>&1
      sed -i -E 's/"elapsed_ms": [0-9.e+-]+/"elapsed_ms": T/' "$tmp/r$k.json"
      sed -i -E 's/, [0-9.]+ ms\)$/, T ms)/' "$tmp/r$k.txt"
      sed -i -E 's/[0-9.]+ ms/T ms/g' "$tmp/r$k.html"
    done
    for ext in json txt html; do
      cmp -s "$tmp/r1.$ext" "$tmp/r2.$ext" \
        || fail "palletising: run 2's $ext report differs: $(diff "$tmp/r1.$ext" "$tmp/r2.$ext" | head -n 10)"
    done
    grep -qx 'parts: 18 in, 18 placed, 0 dropped; 6.645 s a part, 541.7 parts an hour' "$tmp/r1.txt" \
      || fail "palletising: expected the line 'parts: 18 in, 18 placed, 0 dropped; 6.645 s a part, 541.7 parts an hour' in: $(grep '^parts' "$tmp/r1.txt")"
    grep -qx 'verdict: pass (30145 distance queries, T ms)' "$tmp/r1.txt" \
      || fail "palletising: expected a pass, got: $(grep '^verdict' "$tmp/r1.txt")"
    ;;
  physical_ranges)
    # A mass, a joint speed or a time outside its range is refused at its line, before the
    # physics divides by it (1e-310 kg aborted in the collision library) or a move takes
    # longer than a double's seconds count (vmax 1e-9: a cycle time of inf).
    for v in 1e-310 0 2e4; do
      c=$(cell_with "s/^2 free friction 0.5$/2 free mass $v friction 0.5/")
      for cmd in vet "export --dialect movemaster"; do
        # shellcheck disable=SC2086
        run $cmd "$c" "$prog"
        expect 2 "olp: $c:$(line_of '^2 free mass' "$c"): OBJECT PHYSICS: mass: expected a value in 0.0001..10000 kg, got $v"
      done
    done
    c=$(cell_with "s/^2 free friction 0.5$/2 free friction 1e300/")
    run info "$c"
    expect 2 "olp: $c:$(line_of '^2 free friction' "$c"): OBJECT PHYSICS: friction: expected a value in 0..10, got 1e300"
    c=$(cell_with "s/^clearance 5$/tolerance 1e-300/")
    run info "$c"
    expect 2 "olp: $c:$(line_of '^tolerance' "$c"): CHECKS: tolerance: expected a value in 0.001..100 mm, got 1e-300"
    mkdir -p "$tmp/m"
    sed 's/^1 RVM1$/1 m\/slow.robot/' "$cell" >"$tmp/m.olp"
    for v in 1e-9 1e-7 1e-100 1e-310; do
      awk -v v="$v" '/^JOINTS/{ s = 1; print; next } /^[A-Z]/{ s = 0 } s && $1 == 2 { $9 = v } { print }' \
        "$root/robots/rvm1/rvm1.robot" >"$tmp/m/slow.robot"
      n=$(awk '/^JOINTS/{ s = 1; next } s && $1 == 2 { print NR; exit }' "$tmp/m/slow.robot")
      for cmd in path vet; do
        run "$cmd" "$tmp/m.olp" "$prog"
        expect 2 "olp: $tmp/m.olp:$(line_of '^1 m/slow.robot' "$tmp/m.olp"): ROBOT MODELS: robot model 'm/slow.robot': $tmp/m/slow.robot:$n: JOINTS: vmax: expected a value in 0.1..10000 deg/s or mm/s, got $v"
      done
    done
    for key in high low; do
      sed "s/^$key .*/$key 1e-300/" "$root/robots/rvm1/rvm1.robot" >"$tmp/m/slow.robot"
      run path "$tmp/m.olp" "$prog"
      [[ $err == *"slow.robot:$(line_of "^$key " "$tmp/m/slow.robot"): ACCELERATION: $key: expected a value in 0.001..60 s, got 1e-300" ]] \
        || fail "$key: exit $rc: $err"
    done
    ;;
  fifo_inputs)
    # A FIFO named as the cell, the program or a robot model is refused, never waited on.
    mkfifo "$tmp/cell.olp" "$tmp/prog.pts" "$tmp/m.robot"
    for args in "info $tmp/cell.olp" "vet $tmp/cell.olp $prog" "vet $cell $tmp/prog.pts" \
                "path $cell $tmp/prog.pts"; do
      # shellcheck disable=SC2086
      out=$(timeout 10 "$olp" $args 2>&1); rc=$?
      [ "$rc" -eq 2 ] || fail "$args: exit $rc (124: it hung): $out"
      [[ $out == "olp: $tmp/"*": cannot read the file: not a regular file" ]] || fail "$args: $out"
    done
    sed 's/^1 RVM1$/1 m.robot/' "$cell" >"$tmp/c.olp"
    out=$(timeout 10 "$olp" info "$tmp/c.olp" 2>&1); rc=$?
    [ "$rc" -eq 2 ] || fail "robot model: exit $rc (124: it hung): $out"
    [ "$out" = "olp: $tmp/c.olp:$(line_of '^1 m.robot' "$tmp/c.olp"): ROBOT MODELS: robot model 'm.robot': $tmp/m.robot: cannot read the file: not a regular file" ] \
      || fail "robot model: $out"
    ;;
  nul_in_a_word)
    # A NUL is an error where it is read; it never cuts a message short.
    mkdir -p "$tmp/m"
    sed 's/^1 RVM1$/1 m\/nul.robot/' "$cell" >"$tmp/m.olp"
    # (Copies without the VISUAL section, whose assets are named from robots/rvm1/.)
    sed -e 's/^rvm1-basic/rv\x00m1-basic/' -e '/^VISUAL$/,$d' "$root/robots/rvm1/rvm1.robot" >"$tmp/m/nul.robot"
    run export "$tmp/m.olp" "$prog" --dialect rvm1-basic
    expect 2 "olp: $tmp/m.olp:$(line_of '^1 m/nul.robot' "$tmp/m.olp"): ROBOT MODELS: robot model 'm/nul.robot': $tmp/m/nul.robot:$(( $(grep -an '^DIALECTS' "$tmp/m/nul.robot" | cut -d: -f1) + 1 )): a NUL byte at column 3"
    # A model without dialects: the message names the model's file and its last line.
    awk '/^VISUAL/{ exit } /^DIALECTS/{ s = 1; next } /^[A-Z]/{ s = 0 } !s' "$root/robots/rvm1/rvm1.robot" >"$tmp/m/nul.robot"
    run export "$tmp/m.olp" "$prog" --dialect rvm1-basic --no-physics
    expect 2 "olp: $tmp/m/nul.robot:$(grep -c '' "$tmp/m/nul.robot"): model RVM1 has no dialect 'rvm1-basic' (it has: none)"
    ;;
  long_token)
    # A megabyte-long word is quoted by its first 80 characters.
    long=$(printf 'x%.0s' {1..80})
    c=$tmp/long.olp
    python3 - "$cell" "$c" <<'PY'
import sys
text = open(sys.argv[1]).read().replace("\n1 flat 1\n", "\n1 " + "x" * 1000000 + " 1\n")
open(sys.argv[2], "w").write(text.replace("\nclearance 5", "\nclearance 5" + "x" * 1000000))
PY
    run info "$c"
    expect 2 "olp: $c:$(line_of '^clearance' "$c"): CHECKS: clearance: expected a number, got '5${long:0:79}...'"
    sed -i 's/^clearance 5x*$/clearance 5/' "$c"
    run info "$c"
    expect 2 "olp: $c:$(grep -n '^1 x' "$c" | cut -d: -f1): OBJECT ATTRIBUTES: expected flat, smooth, wire or box, got '$long...'"
    ;;
  not_utf8)
    # Bytes that are not UTF-8 in a name are refused where they stand; a file name that is not
    # UTF-8 is written into JSON and HTML with replacement characters, never a crash.
    mkdir -p "$tmp/m"
    sed 's/^1 RVM1$/1 m\/bad.robot/' "$cell" >"$tmp/m.olp"
    sed 's/^RVM1$/RV\xffM1/' "$root/robots/rvm1/rvm1.robot" >"$tmp/m/bad.robot"
    run path "$tmp/m.olp" "$prog" --json
    expect 2 "olp: $tmp/m.olp:$(line_of '^1 m/bad.robot' "$tmp/m.olp"): ROBOT MODELS: robot model 'm/bad.robot': $tmp/m/bad.robot:$(grep -an '^RV' "$tmp/m/bad.robot" | cut -d: -f1): a byte that is not UTF-8 text (0xff) at column 3"
    odd=$(printf '%s/c\xff.olp' "$tmp")
    cp "$cell" "$odd"
    run path "$odd" "$prog" --json
    [ "$rc" -eq 0 ] || fail "path --json: exit $rc: $err"
    python3 -c 'import json,sys; j = json.load(sys.stdin); assert j["cell"].endswith("/c\ufffd.olp"), j["cell"]' <<<"$out" \
      || fail "path --json: $(head -c 300 <<<"$out")"
    run vet "$odd" "$prog" --no-physics --json "$tmp/r.json" --html "$tmp/r.html"
    [ "$rc" -eq 0 ] || fail "vet: exit $rc: $err"
    python3 -c 'import json,sys; j = json.load(open(sys.argv[1])); assert j["cell"].endswith("/c\ufffd.olp"), j["cell"]' "$tmp/r.json" \
      || fail "vet --json: $(head -c 300 "$tmp/r.json")"
    python3 -c 'import sys; open(sys.argv[1], encoding="utf-8").read()' "$tmp/r.html" || fail "the page is not UTF-8"
    ;;
  sweep_bounded)
    # The sweep's work grows with the clearance and with the size of what the robot carries:
    # beyond the ranges (a block of 1e6 mm carried, a clearance of 1000 mm) the check ran for
    # minutes; within them it answers in seconds. Each run is given 20 s.
    within() { timeout 20 "$olp" "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?; err=$(<"$tmp/err"); }
    c=$(cell_with 's/^3 box 30 30 30$/3 box 1e6 1e6 1e6/')
    within vet "$c" "$prog" --no-physics
    [ "$rc" -ne 124 ] || fail "a carried block of 1e6 mm: no answer in 20 s"
    expect 2 "olp: $c:$(line_of '^3 box 1e6' "$c"): OBJECT GEOMETRY: LX: expected a value in 0..2000 mm, got 1e6"
    pallet=$root/scenes/pallet
    within vet "$pallet/pallet.olp" "$pallet/pallet.pts" --no-physics --clearance 1000
    [ "$rc" -ne 124 ] || fail "--clearance 1000: no answer in 20 s"
    expect 2 "olp: --clearance: expected a value in 0..50 mm, got 1000"
    # The top of the range is answered, findings and all.
    within vet "$cell" "$prog" --no-physics --clearance 50
    [ "$rc" -eq 0 ] || fail "--clearance 50: exit $rc: $err"
    grep -q 'near_miss' "$tmp/out" || fail "--clearance 50 found no near miss: $(tail -n 3 "$tmp/out")"
    ;;
  *)
    fail "no such case '$case_name'"
    ;;
esac
echo ok
