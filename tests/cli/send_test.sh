#!/usr/bin/env bash
# `olp send` against `olp controller` over real pseudo-terminals (docs/send.md): whole programs
# sent and the twin where the device code puts it after every move, and each fault a sender
# meets ending the download with its exit and message, nothing sent after it.
# Usage: send_test.sh OLP CASE
set -u
case_name=$2
source "$(dirname "$0")/common.sh"

# Runs the command after N and S until it succeeds, at most N times S seconds apart:
# wait_for 100 0.05 test -L "$tmp/rvm1.tty". Fails where it never does.
wait_for() {
  local n=$1 s=$2
  shift 2
  for _ in $(seq "$n"); do
    "$@" 2>/dev/null && return 0
    sleep "$s"
  done
  return 1
}

twin_pid=
# Starts `olp controller ARGS... --pty --link $tmp/rvm1.tty`, its output in $tmp/twin.out, and
# waits for its first line (the pseudo-terminal's path).
start_twin() {
  "$olp" controller "$@" --pty --link "$tmp/rvm1.tty" >"$tmp/twin.out" 2>"$tmp/twin.err" &
  twin_pid=$!
  wait_for 100 0.05 test -s "$tmp/twin.out" -a -L "$tmp/rvm1.tty"
  head -n 1 "$tmp/twin.out" | grep -qE '^/dev/pts/[0-9]+$' || fail "no pty path: $(cat "$tmp/twin.out" "$tmp/twin.err")"
  local mode
  mode=$(stat -L -c %a "$tmp/rvm1.tty")
  [ "$mode" = 600 ] || fail "the pty's mode is $mode, expected 600"
}
stop_twin() {
  kill -INT "$twin_pid" 2>/dev/null
  wait "$twin_pid" 2>/dev/null
  twin_pid=
}
trap '[ -n "$twin_pid" ] && kill "$twin_pid" 2>/dev/null; rm -rf "$tmp"' EXIT

# The lines `olp send` wrote (its --log), without the times: "> MO 1\r", "< 0\r\n".
sent() { sed -E 's/^[0-9.]+ //' "$tmp/send.log"; }

# A short program: three moves over the table of the pick-and-place.
short=$tmp/short.mvm
printf 'PD 1, 0.0, 300.0, 150.0, -90.0, 0.0\nPD 2, 100.0, 300.0, 150.0, -90.0, 0.0\nSP 5\nMO 1, O\nMO 2, O\nMO 1, O\n' >"$short"

# After each `MO n` of the device code, the twin's position is PD n's values (the twin prints
# it after each move it makes): the reference is the code's text, not the twin's run.
check_positions() {  # check_positions CODE_FILE TWIN_OUT
  python3 - "$1" "$2" <<'PY' || fail "positions differ from the device code's PD values"
import re, sys
pd = {}
for l in open(sys.argv[1]):
    m = re.match(r"\s*(?:\d+\s+)?PD (\d+), (.*)", l.strip())
    if m: pd[int(m.group(1))] = [float(v) for v in m.group(2).split(",")]
moves = 0
for l in open(sys.argv[2]):
    m = re.match(r"\s*\d+\s+(?:\d+ )?M[OS] (\d+)[^>]*-> (.*)$", l.rstrip())
    if not m: continue
    got = [float(v) for v in m.group(2).split(",")]
    want = pd[int(m.group(1))]
    if any(abs(a - b) > 0.05 for a, b in zip(got, want)):
        sys.exit(f"MO {m.group(1)}: the twin is at {got}, PD says {want}")
    moves += 1
if moves == 0: sys.exit("no move in the twin's output")
print(moves, "moves")
PY
}

case $case_name in
  pick_place)
    start_twin "$cell"
    run send "$cell" "$prog" --port "$tmp/rvm1.tty" --log "$tmp/send.log"
    [ "$rc" -eq 0 ] || fail "send: exit $rc: $err"
    [ "$out" = "sent 66 commands to $tmp/rvm1.tty (9600 baud, 7E2, RTS/CTS): 26 moves, each where the vetted path has it; the robot is at 0.0, 300.0, 150.0, -90.0, 0.0 after 18.86 s of robot time" ] \
      || fail "send said: $out"
    grep -qF "olp: note: $tmp/rvm1.tty keeps 9600 baud, 8N2, RTS/CTS (asked 9600 baud, 7E2, RTS/CTS)" <<<"$err" \
      || fail "no note of what the pty keeps: $err"
    stop_twin
    "$olp" export "$cell" "$prog" --dialect movemaster -o "$tmp/code.mvm" || fail "export"
    check_positions "$tmp/code.mvm" "$tmp/twin.out"
    tail -n 1 "$tmp/twin.out" | grep -qF "stopped: 158 lines received, 66 commands run, 18.86 s of robot time, at +0.0,+300.0,+150.0,-90.0,+0.0" \
      || fail "twin: $(tail -n 1 "$tmp/twin.out")"
    # One command at a time: each command, then ER and its answer, then after a move WH and
    # its answer, before the next command.
    sent | python3 -c '
import sys
log = [l.rstrip("\n") for l in sys.stdin]
i = 0
while i < len(log):
    cmd = log[i]
    assert cmd.startswith("> ") and cmd not in ("> ER\\r", "> WH\\r"), (i, cmd)
    assert log[i + 1] == "> ER\\r" and log[i + 2] == "< 0\\r\\n", (i, log[i:i + 3])
    i += 3
    if cmd.startswith(("> MO", "> MS")):
        assert log[i] == "> WH\\r" and log[i + 1].startswith("< "), (i, log[i:i + 2])
        i += 2
' || fail "not one command at a time: $(sent | head -n 12)"
    ;;
  stored_programs)
    # The stacking loop as written (numbered lines stored, then RN), and the pallet task's
    # 96 points stored with --store (NW, numbered lines, RN).
    mm=$root/scenes/movemaster/stack
    start_twin "$mm/stack.olp"
    run send "$mm/stack.olp" "$mm/stack.mvm" --port "$tmp/rvm1.tty" --log "$tmp/send.log"
    [ "$rc" -eq 0 ] || fail "stack: exit $rc: $err"
    grep -qF "sent 31 commands to $tmp/rvm1.tty (9600 baud, 7E2, RTS/CTS): 1 moves, each where the vetted path has it; the robot is at 0.0, 300.0, 150.0, -90.0, 0.0 after" <<<"$out" || fail "stack: $out"
    [ "$(sent | grep -c '^> 1[0-9]0 ')" = 10 ] || fail "stack: lines 100..190 not stored"
    stop_twin
    pl=$root/scenes/pallet
    start_twin "$pl/pallet.olp"
    run send "$pl/pallet.olp" "$pl/pallet.pts" --port "$tmp/rvm1.tty" --store --log "$tmp/send.log"
    [ "$rc" -eq 0 ] || fail "pallet --store: exit $rc: $err"
    [ "$(sent | sed -n 1p)" = '> NW\r' ] || fail "pallet: first sent $(sent | sed -n 1p)"
    sent | grep -q '^> 1 ' || fail "pallet: no numbered line 1"
    [ "$(sent | grep '^> ' | grep -v '^> ER' | tail -n 2 | tr '\n' '|')" = '> RN\r|> WH\r|' ] || fail "pallet: no RN at the end"
    stop_twin
    "$olp" export "$pl/pallet.olp" "$pl/pallet.pts" --dialect movemaster -o "$tmp/code.mvm" || fail "export"
    # The stored run's end is the last PD's position.
    last=$(grep '^PD' "$tmp/code.mvm" | tail -n 1 | sed -E 's/^PD [0-9]+, //')
    python3 - "$last" "$out" <<'PY' || fail "pallet ends elsewhere: $out"
import re, sys
want = [float(v) for v in sys.argv[1].split(",")]
got = [float(v) for v in re.search(r"the robot is at ([-0-9., ]+) after", sys.argv[2]).group(1).split(",")]
assert all(abs(a - b) <= 0.05 for a, b in zip(got, want)), (got, want)
PY
    ;;
  refuses_failing)
    f=$root/scenes/faults/fixture-collision
    run send "$f/fixture-collision.olp" "$f/fixture-collision.pts" --port /nonexistent
    [ "$rc" -eq 1 ] || fail "failing program: exit $rc, expected 1: $err"
    grep -qF "olp: vetting says fail: nothing sent (--force sends anyway)" <<<"$err" || fail "$err"
    run send "$cell" "$short" --dry-run
    [ "$rc" -eq 0 ] || fail "dry run: exit $rc: $err"
    [ "$(tail -n 1 <<<"$out")" = "6 commands, 3 moves, $(tail -n 1 <<<"$out" | sed -E 's/.*moves, ([0-9.]+) s.*/\1/') s of robot time: not sent (--dry-run)" ] || fail "dry run: $out"
    [ "$(head -n 1 <<<"$out")" = "PD 1, 0.0, 300.0, 150.0, -90.0, 0.0" ] || fail "dry run: $out"
    run send "$cell" "$short"
    [ "$rc" -eq 2 ] || fail "no port: exit $rc"
    [ "$err" = "olp: --port DEVICE: expected the serial port to send to (or --dry-run)" ] || fail "$err"
    run send "$cell" "$short" --port /dev/null
    [ "$rc" -eq 2 ] || fail "/dev/null: exit $rc"
    [ "$err" = "olp: /dev/null: not a serial port (a terminal device)" ] || fail "$err"
    run send "$cell" "$short" --port /dev/null --frame 9X1
    [ "$rc" -eq 2 ] || fail "--frame: exit $rc"
    [ "$err" = "olp: --frame: expected data bits, parity and stop bits as 7E2 (5..8, N E or O, 1 or 2), got '9X1'" ] || fail "$err"
    ;;
  error_at_command)
    start_twin "$cell" --fail-at 4
    run send "$cell" "$short" --port "$tmp/rvm1.tty" --log "$tmp/send.log"
    [ "$rc" -eq 1 ] || fail "fail-at: exit $rc, expected 1: $err"
    [ "$(tail -n 1 <<<"$err")" = "olp: $short:4: MO 1, O: the controller stopped in error mode II (ER answered 2) at command 4 of 6: RS sent, nothing more" ] \
      || fail "fail-at: $err"
    [ "$(sent | tail -n 3 | tr '\n' '|')" = '> ER\r|< 2\r\n|> RS\r|' ] || fail "sent after the error: $(sent | tail -n 3)"
    stop_twin
    grep -qF "(error mode II: command 4 fails (--fail-at))" "$tmp/twin.out" || fail "twin: $(cat "$tmp/twin.out")"
    grep -qF "MO 2" "$tmp/twin.out" && fail "the twin received a command after the fault"
    ;;
  dropped_answer)
    start_twin "$cell" --drop-answer 3
    run send "$cell" "$short" --port "$tmp/rvm1.tty" --log "$tmp/send.log" --timeout 0.3
    [ "$rc" -eq 2 ] || fail "dropped: exit $rc, expected 2: $err"
    [ "$(tail -n 1 <<<"$err")" = "olp: $tmp/rvm1.tty: no answer in 0.3 s while waiting for the answer to ER after command 3 of 6 ($short:3: SP 5): nothing more sent" ] \
      || fail "dropped: $err"
    [ "$(sent | tail -n 1)" = '> ER\r' ] || fail "sent after the timeout: $(sent | tail -n 2)"
    stop_twin
    ;;
  late_answer)
    # Late within the time: sent; later than it: exit 2 on the first answer.
    start_twin "$cell" --delay 40
    run send "$cell" "$short" --port "$tmp/rvm1.tty" --timeout 1
    [ "$rc" -eq 0 ] || fail "late in time: exit $rc: $err"
    stop_twin
    start_twin "$cell" --delay 700
    run send "$cell" "$short" --port "$tmp/rvm1.tty" --log "$tmp/send.log" --timeout 0.2
    [ "$rc" -eq 2 ] || fail "too late: exit $rc: $err"
    [ "$(tail -n 1 <<<"$err")" = "olp: $tmp/rvm1.tty: no answer in 0.2 s while waiting for the answer to ER after command 1 of 6 ($short:1: PD 1, 0.0, 300.0, 150.0, -90.0, 0.0): nothing more sent" ] \
      || fail "too late: $err"
    [ "$(sent | tr '\n' '|')" = '> PD 1, 0.0, 300.0, 150.0, -90.0, 0.0\r|> ER\r|' ] || fail "sent: $(sent)"
    stop_twin
    ;;
  garbage_answer)
    start_twin "$cell" --garble-answer 5
    run send "$cell" "$short" --port "$tmp/rvm1.tty" --log "$tmp/send.log"
    [ "$rc" -eq 2 ] || fail "garbage: exit $rc, expected 2: $err"
    # Answers 1..3: ER of commands 1..3; 4: ER of MO 1; 5: its WH.
    [ "$(tail -n 1 <<<"$err")" = "olp: $tmp/rvm1.tty: unexpected answer to WH after command 4 of 6 ($short:4: MO 1, O): '\\x7f#\\x15~?\\x01': nothing more sent" ] \
      || fail "garbage: $err"
    [ "$(sent | tail -n 1)" = '< \x7f#\x15~?\x01\r\n' ] || fail "sent after the garbage: $(sent | tail -n 2)"
    stop_twin
    ;;
  twin_killed)
    # The twin takes the robot's time; killed during the download, the sender stops on the
    # answer it waits for.
    start_twin "$cell" --realtime
    "$olp" send "$cell" "$prog" --port "$tmp/rvm1.tty" --log "$tmp/send.log" >"$tmp/out" 2>"$tmp/err" &
    send_pid=$!
    # Killed once the download is under way (the second move takes robot time).
    wait_for 200 0.05 grep -q '> MO 2, O' "$tmp/send.log"
    sleep 0.2
    kill -KILL "$twin_pid"
    wait "$twin_pid" 2>/dev/null
    twin_pid=
    wait "$send_pid"
    rc=$?
    [ "$rc" -eq 2 ] || fail "twin killed: exit $rc, expected 2: $(cat "$tmp/err")"
    grep -qE "^olp: $tmp/rvm1.tty: the port closed while waiting for the answer to (ER|WH) after command [0-9]+ of 66 \(.*\): nothing more sent$" "$tmp/err" \
      || fail "twin killed: $(cat "$tmp/err")"
    last=$(sent | grep '^> ' | tail -n 1)
    [ "$last" = '> ER\r' ] || [ "$last" = '> WH\r' ] || fail "sent after the twin died: $last"
    ;;
  robot_elsewhere)
    # A controller whose arm is not where the vetted path has it: a pseudo-terminal served by
    # a few lines of Python that answer ER 0 and WH 1 mm off.
    python3 - "$tmp/fake.tty" >"$tmp/fake.out" 2>&1 <<'PY' &
import os, pty, sys, time
m, s = pty.openpty()
os.symlink(os.ttyname(s), sys.argv[1])
buf = b""
end = time.time() + 20
while time.time() < end:
    try:
        buf += os.read(m, 256)
    except OSError:
        break
    while b"\r" in buf:
        line, buf = buf.split(b"\r", 1)
        if line == b"WH":
            os.write(m, b"+1.0,+300.0,+150.0,-90.0,+0.0\r\n")
        elif line == b"ER":
            os.write(m, b"0\r\n")
PY
    fake=$!
    wait_for 100 0.05 test -L "$tmp/fake.tty"
    run send "$cell" "$short" --port "$tmp/fake.tty"
    kill "$fake" 2>/dev/null
    [ "$rc" -eq 1 ] || fail "elsewhere: exit $rc, expected 1: $err"
    [ "$(tail -n 1 <<<"$err")" = "olp: $short:4: MO 1, O: the robot is at 1.0, 300.0, 150.0, -90.0, 0.0 (WH), the vetted path has it at 0.0, 300.0, 150.0, -90.0, 0.0: stopped after command 4 of 6, nothing more sent" ] \
      || fail "elsewhere: $err"
    ;;
  interrupted)
    # Ctrl-C during a move (the second: the first starts the trace and takes no time): the command ends (its ER and WH answered), nothing more is sent.
    start_twin "$cell" --realtime
    "$olp" send "$cell" "$short" --port "$tmp/rvm1.tty" --log "$tmp/send.log" >"$tmp/out" 2>"$tmp/err" &
    send_pid=$!
    wait_for 100 0.02 grep -q '> MO 2, O' "$tmp/send.log"
    kill -INT "$send_pid"
    wait "$send_pid"
    rc=$?
    [ "$rc" -eq 1 ] || fail "interrupted: exit $rc, expected 1: $(cat "$tmp/err")"
    [ "$(tail -n 1 "$tmp/err")" = "olp: interrupted after command 5 of 6 ($short:5: MO 2, O): nothing more sent" ] \
      || fail "interrupted: $(cat "$tmp/err")"
    [ "$(sent | tail -n 4 | tr '\n' '|')" = '> ER\r|< 0\r\n|> WH\r|< +100.0,+300.0,+150.0,-90.0,+0.0\r\n|' ] \
      || fail "interrupted mid-command: $(sent | tail -n 4)"
    stop_twin
    ;;
  basic_open_line)
    # A GW-BASIC sender's OPEN line sets the line; --baud and --frame win over it.
    basic=$tmp/short.bas
    {
      echo '10 OPEN "COM1:4800,O,8,1,CS5000" FOR RANDOM AS #1'
      sed -E 's/^(.*)$/20 PRINT #1, "\1"/' "$short"
      echo '30 CLOSE #1'
    } >"$basic"
    start_twin "$cell"
    run send "$cell" "$basic" --port "$tmp/rvm1.tty"
    [ "$rc" -eq 0 ] || fail "OPEN line: exit $rc: $err"
    [ "${out%%:*}" = "sent 6 commands to $tmp/rvm1.tty (4800 baud, 8O1, RTS/CTS)" ] \
      || fail "OPEN line: $out"
    run send "$cell" "$basic" --port "$tmp/rvm1.tty" --baud 9600
    [ "${out%%:*}" = "sent 6 commands to $tmp/rvm1.tty (9600 baud, 8O1, RTS/CTS)" ] \
      || fail "OPEN line and --baud: $out"
    run send "$cell" "$basic" --port "$tmp/rvm1.tty" --frame 7E2
    [ "${out%%:*}" = "sent 6 commands to $tmp/rvm1.tty (4800 baud, 7E2, RTS/CTS)" ] \
      || fail "OPEN line and --frame: $out"
    stop_twin
    sed -i 's/4800,O,8,1/4800,S,8,1/' "$basic"
    run send "$cell" "$basic" --dry-run
    [ "$rc" -eq 2 ] || fail "bad OPEN line: exit $rc"
    [ "$err" = "olp: $basic:1: OPEN: expected \"COMn:speed,parity,data,stop\" (the parity, N, E or O), got OPEN \"COM1:4800,S,8,1,CS5000\" FOR RANDOM AS #1" ] \
      || fail "bad OPEN line: $err"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "ok: $case_name"
