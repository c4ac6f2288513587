#!/usr/bin/env bash
# `olp regress` as CI runs it, on a copy of a bundled scene. Usage: regress_test.sh OLP SCENES
set -u
olp=$1
scenes=$2

fail() { echo "FAIL: $*" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/s"
cp -r "$scenes/faults/near-miss" "$tmp/s/near-miss"
cp -r "$scenes/faults/crush" "$tmp/s/crush"

# Junit XML -> "tests failures testcases" as counted by a real XML parser.
junit_counts() {
  python3 -c '
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
suite = root if root.tag == "testsuite" else root.find("testsuite")
cases = suite.findall("testcase")
failed = [c for c in cases if c.find("failure") is not None]
assert int(suite.get("tests")) == len(cases), "tests count"
assert int(suite.get("failures")) == len(failed), "failures count"
print(suite.get("tests"), suite.get("failures"), " ".join(c.get("name").rsplit("/", 1)[1] for c in failed))
' "$1"
}

# Both scenes match their expectations.
out=$("$olp" regress "$tmp/s" --junit "$tmp/junit.xml" --jobs 2 2>&1); rc=$?
[ "$rc" -eq 0 ] || fail "exit $rc on unchanged scenes: $out"
grep -q '^PASS .*/crush  (verdict fail, 1 finding, ' <<<"$out" || fail "no PASS line for crush: $out"
grep -q '^PASS .*/near-miss  (verdict warn, 1 finding, ' <<<"$out" || fail "no PASS line: $out"
[ "$(tail -n 1 <<<"$out")" = "2 passed, 0 failed" ] || fail "summary: $out"
counts=$(junit_counts "$tmp/junit.xml") || fail "bad JUnit XML"
[ "$counts" = "2 0 " ] || fail "JUnit counts '$counts'"

# --shard K/N: every N-th scene in path order from the K-th; the shards' JUnit files together
# hold every scene once.
out=$("$olp" regress "$tmp/s" --shard 1/2 --junit "$tmp/shard1.xml" 2>&1); rc=$?
[ "$rc" -eq 0 ] || fail "shard 1/2: exit $rc: $out"
[ "$(grep -c '^PASS' <<<"$out")" -eq 1 ] && grep -q '^PASS .*/crush ' <<<"$out" \
  || fail "shard 1/2 should run crush alone: $out"
out=$("$olp" regress "$tmp/s" --shard 2/2 --junit "$tmp/shard2.xml" 2>&1); rc=$?
[ "$rc" -eq 0 ] || fail "shard 2/2: exit $rc: $out"
[ "$(grep -c '^PASS' <<<"$out")" -eq 1 ] && grep -q '^PASS .*/near-miss ' <<<"$out" \
  || fail "shard 2/2 should run near-miss alone: $out"
merged=$(python3 - "$tmp/shard1.xml" "$tmp/shard2.xml" <<'PY'
import sys, xml.etree.ElementTree as ET
names = []
for f in sys.argv[1:]:
    suite = ET.parse(f).getroot().find("testsuite")
    assert suite.get("name").startswith("olp regress (shard "), suite.get("name")
    names += [c.get("name").rsplit("/", 1)[1] for c in suite.findall("testcase")]
print(" ".join(sorted(names)))
PY
) || fail "shard JUnit files do not parse"
[ "$merged" = "crush near-miss" ] || fail "merged shards hold '$merged'"
out=$("$olp" regress "$tmp/s" --shard 3/3 2>&1); rc=$?
[ "$rc" -eq 0 ] && [ "$(tail -n 1 <<<"$out")" = "0 passed, 0 failed" ] \
  || fail "an empty shard is no failure: exit $rc: $out"
for bad in 0/2 3/2 2 a/b 1/0; do
  out=$("$olp" regress "$tmp/s" --shard "$bad" 2>&1); rc=$?
  [ "$rc" -eq 2 ] || fail "--shard $bad: exit $rc, expected 2"
  grep -q "^olp: --shard: expected K/N with 1 <= K <= N (2/4), got '$bad'$" <<<"$out" \
    || fail "--shard $bad message: $out"
done

# The near miss's outcome changes: its expectation says pass; a <tag> in a name to escape.
python3 - "$tmp/s/near-miss/expect.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
e["verdict"] = "pass"
e["findings"][0]["bodies"][0] = "<ob&stacle>"
json.dump(e, open(sys.argv[1], "w"))
PY
out=$("$olp" regress "$tmp/s" --junit "$tmp/junit.xml" 2>&1); rc=$?
[ "$rc" -eq 1 ] || fail "exit $rc with a changed outcome, expected 1: $out"
grep -q '^FAIL .*/near-miss: verdict warn, expected pass$' <<<"$out" || fail "no FAIL line: $out"
grep -q '^    missing finding: near_miss \[<ob&stacle>, rvm1.finger_left\] in segment 1$' <<<"$out" \
  || fail "no missing finding: $out"
grep -q '^    unexpected finding: near_miss \[obstacle, rvm1.finger_left\] in segment 1' <<<"$out" \
  || fail "no unexpected finding: $out"
[ "$(tail -n 1 <<<"$out")" = "1 passed, 1 failed" ] || fail "summary: $out"
counts=$(junit_counts "$tmp/junit.xml") || fail "bad JUnit XML"
[ "$counts" = "2 1 near-miss" ] || fail "JUnit counts '$counts'"
grep -q '&lt;ob&amp;stacle&gt;' "$tmp/junit.xml" || fail "not escaped: $(cat "$tmp/junit.xml")"

# --update writes what was found; then the scene passes again.
out=$("$olp" regress "$tmp/s" --update 2>&1); rc=$?
grep -q "updated .*near-miss/expect.json" <<<"$out" || fail "not updated: $out"
out=$("$olp" regress "$tmp/s" 2>&1); rc=$?
[ "$rc" -eq 0 ] || fail "exit $rc after --update: $out"

# A scene that does not load is a failed scene with the message, not a crash.
echo "OBJECT POSITIONS" >>"$tmp/s/crush/crush.olp"
echo "1 0 0" >>"$tmp/s/crush/crush.olp"
out=$("$olp" regress "$tmp/s" 2>&1); rc=$?
[ "$rc" -eq 1 ] || fail "exit $rc with a scene that does not load: $out"
grep -q '^FAIL .*/crush: .*crush.olp:[0-9]*: ' <<<"$out" || fail "no error line: $out"

# A bad expect.json names the file.
echo '{"verdict": "maybe"}' >"$tmp/s/near-miss/expect.json"
out=$("$olp" regress "$tmp/s/near-miss" 2>&1); rc=$?
[ "$rc" -eq 1 ] || fail "exit $rc with a bad expect.json: $out"
grep -q 'near-miss/expect.json: verdict: expected "pass", "warn" or "fail", got "maybe"' <<<"$out" \
  || fail "bad expect.json message: $out"

# Bad usage: no such folder, no scenes in it.
"$olp" regress "$tmp/none" >/dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] || fail "exit $rc for a missing folder, expected 2"
mkdir "$tmp/empty"
"$olp" regress "$tmp/empty" >/dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] || fail "exit $rc for a folder without scenes, expected 2"
# Each scene in a process of its own: one that does not load, one that hangs and one that
# aborts each fail with their reason, the others still pass, and the JUnit file is written.
# Folders that look like scenes and are not one are reported, never skipped.
mkdir -p "$tmp/h"
for name in slow hang abort ok; do cp -r "$scenes/faults/near-miss" "$tmp/h/$name"; done
# A joint speed of 1e-9 deg/s: before it was refused, `vet` never finished on it.
awk '/^JOINTS/{ s = 1; print; next } /^[A-Z]/{ s = 0 } s && $1 == 2 { $9 = "1e-9" } { print }' \
  "$scenes/../robots/rvm1/rvm1.robot" >"$tmp/h/slow/slow.robot"
sed -i 's/^1 RVM1$/1 slow.robot/' "$tmp/h/slow/"*.olp
echo hang >"$tmp/h/hang/fault"
echo abort >"$tmp/h/abort/fault"
mkdir "$tmp/h/no-program" "$tmp/h/dangling" "$tmp/h/two-cells" "$tmp/h/loop"
cp "$tmp/h/ok/"*.olp "$tmp/h/ok/expect.json" "$tmp/h/no-program/"
cp "$tmp/h/ok/"*.olp "$tmp/h/ok/expect.json" "$tmp/h/dangling/"
ln -s gone.pts "$tmp/h/dangling/p.pts"
cp "$tmp/h/ok/"* "$tmp/h/two-cells/"
cp "$tmp/h/ok/"*.olp "$tmp/h/two-cells/other.olp"
cp "$tmp/h/ok/"*.pts "$tmp/h/ok/expect.json" "$tmp/h/loop/"
ln -s c.olp "$tmp/h/loop/c.olp"
start=$(date +%s)
out=$(OLP_TEST_FAULT_FILE=fault timeout 120 "$olp" regress "$tmp/h" --timeout 5 --junit "$tmp/h.xml" 2>&1); rc=$?
[ "$rc" -eq 1 ] || fail "exit $rc with broken scenes, expected 1: $out"
[ $(( $(date +%s) - start )) -lt 60 ] || fail "the hanging scene was not stopped after 5 s"
grep -q "^FAIL .*/slow: .*slow.robot:[0-9]*: JOINTS: vmax: expected a value in 0.1..10000 deg/s or mm/s, got 1e-9$" <<<"$out" \
  || fail "no FAIL line for the slow scene: $out"
grep -q '^FAIL .*/hang: timed out after 5 s (--timeout)$' <<<"$out" || fail "no FAIL line for the hang: $out"
grep -q "^FAIL .*/abort: the scene's process ended on signal 6 (Aborted)$" <<<"$out" \
  || fail "no FAIL line for the abort: $out"
grep -q '^PASS .*/ok  (verdict warn, 1 finding, ' <<<"$out" || fail "the good scene did not pass: $out"
grep -q '^FAIL .*/no-program: no program (.pts file)$' <<<"$out" || fail "no-program: $out"
grep -q '^FAIL .*/dangling: .*/dangling/p.pts: a dangling symbolic link$' <<<"$out" || fail "dangling: $out"
grep -q '^FAIL .*/two-cells: 2 cells (.*), expected one$' <<<"$out" || fail "two-cells: $out"
grep -q '^FAIL .*/loop: .*/loop/c.olp: cannot be read (Too many levels of symbolic links)$' <<<"$out" \
  || fail "a cell linked to itself: $out"
[ "$(tail -n 1 <<<"$out")" = "1 passed, 7 failed" ] || fail "summary: $out"
counts=$(junit_counts "$tmp/h.xml") || fail "bad JUnit XML"
[ "$counts" = "8 7 abort dangling hang loop no-program slow two-cells" ] || fail "JUnit counts '$counts'"
"$olp" regress "$tmp/h" --timeout 0 >/dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] || fail "--timeout 0: exit $rc, expected 2"

# The outputs are all or none: a JUnit file that cannot be written leaves every expect.json.
python3 - "$tmp/h/ok/expect.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[1])); e["verdict"] = "pass"; json.dump(e, open(sys.argv[1], "w"))
PY
cp "$tmp/h/ok/expect.json" "$tmp/ok-before.json"
out=$("$olp" regress "$tmp/h/ok" --update --junit "$tmp/no/such/j.xml" 2>&1); rc=$?
[ "$rc" -eq 2 ] || fail "exit $rc with an unwritable JUnit file, expected 2: $out"
cmp -s "$tmp/h/ok/expect.json" "$tmp/ok-before.json" || fail "expect.json was rewritten though the JUnit file could not be"
echo ok
