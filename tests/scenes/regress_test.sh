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
echo ok
