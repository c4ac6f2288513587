#!/usr/bin/env python3
"""README.md against the program: what its examples show is what `olp` prints, and its scenes
table gives each scene's outcome as the scene's expect.json does.

Usage: readme_test.py OLP ROOT examples|scenes

examples: every `sh` block of the README whose lines start with a prompt, `$ build/tools/olp`,
is an example: each prompt line is a command, run with OLP in place of build/tools/olp in a
scratch folder that sees the project's scenes/ (so an output file the example names is written
there), and the lines under it, up to the next prompt, are its output on standard output. The
command must exit 0 and print those lines, where
  - a line of only `...` stands for any number of lines left out,
  - a wall-clock time (a number followed by ` ms`) may be any number.
A prompt line that ends in ` &` (`olp controller`, which serves until it is stopped) starts in
the background: the next command runs once it has printed its first line, and it is stopped
(SIGINT) after the block's last command; the lines under it are what it printed by then, where
a pseudo-terminal's path (/dev/pts/N) may be any number. Blocks without a prompt are commands
to type, not examples (installing, building, running the tests, CI) and are not run; nor is
`olp studio`, which serves until it is stopped. A block with
a prompt that is not build/tools/olp is an error: the rule would skip it silently.

scenes: each row of the table under "## Scenes" names a scene folder and its outcome, "pass",
or "warn:"/"fail:" followed by the finding kinds in backticks. The verdict and the set of kinds
must be those of the folder's expect.json, and every scene under scenes/ must have a row.
"""

import json
import os
import pathlib
import re
import shlex
import signal
import subprocess
import sys
import tempfile

PROMPT = "$ "
OLP = "build/tools/olp"
ELIDED = "..."
TIME = re.compile(r"\d+(?:\.\d+)? ms\b")
PTY = re.compile(r"/dev/pts/\d+")
NOT_RUN = {"studio": "it serves until it is stopped"}


def sh_blocks(lines):
    """(first line number, lines) of each ```sh block; line numbers from 1."""
    block = None
    for n, line in enumerate(lines, 1):
        if block is None:
            if line.strip() == "```sh":
                block = (n + 1, [])
        elif line.strip() == "```":
            yield block
            block = None
        else:
            block[1].append(line)


def examples(lines):
    """(line number, command, [(line number, shown output line)]) of each example; None after
    the last example of each block."""
    for first, block in sh_blocks(lines):
        if not any(l.startswith(PROMPT) for l in block):
            continue  # commands to type
        current = None
        for n, line in enumerate(block, first):
            if line.startswith(PROMPT):
                if current:
                    yield current
                command = line[len(PROMPT):]
                if not command.startswith(OLP + " "):
                    raise SystemExit(f"README.md:{n}: an example that does not run {OLP}: "
                                     f"{command}")
                current = (n, command, [])
            elif current is None:
                raise SystemExit(f"README.md:{n}: output before the block's first command")
            else:
                current[2].append((n, line))
        if current:
            yield current
            yield None


def masked(line):
    return PTY.sub("/dev/pts/#", TIME.sub("# ms", line.rstrip()))


def compare(shown, printed):
    """None if the printed lines match the shown ones, else (line number, what is wrong)."""
    printed = [masked(l) for l in printed]
    # The shown lines in runs separated by `...`; each run must follow the previous one, the
    # first at the start and the last at the end unless `...` stands before or after it.
    runs, run = [], []
    for n, l in shown:
        if l.strip() == ELIDED:
            runs.append(run)
            run = []
        else:
            run.append((n, masked(l)))
    runs.append(run)
    at = 0
    for i, run in enumerate(runs):
        if not run:
            continue
        texts = [l for _, l in run]
        first, last = i == 0, i == len(runs) - 1
        if first:
            starts = [0]
        elif last:
            starts = [len(printed) - len(texts)]
        else:
            starts = range(at, len(printed) - len(texts) + 1)
        found = next((s for s in starts if s >= at and printed[s:s + len(texts)] == texts), None)
        if found is None:
            # Name the first shown line of the run that is not where it should be: at the
            # start or the end, against the line printed there; in between, one not printed.
            if first or last:
                for k, (n, l) in enumerate(run):
                    s = starts[0] + k
                    got = printed[s] if 0 <= s < len(printed) and s >= at else "(nothing)"
                    if got != l:
                        return n, f"shows {l!r}, the program prints {got!r}"
            for n, l in run:
                if l not in printed[at:]:
                    return n, f"shows {l!r}, which the program does not print there"
            return run[0][0], f"shows {texts[0]!r} and the lines under it, which the program " \
                              f"does not print one after another"
        if last and not first and found + len(texts) != len(printed):
            return run[-1][0], "the program prints more lines after the last one shown"
        at = found + len(texts)
    if len(runs) == 1 and len(printed) != len(runs[0]):
        n = runs[0][-1][0] if runs[0] else 0
        return n, f"shows {len(runs[0])} lines, the program prints {len(printed)}"
    return None


def run_examples(olp, root, lines):
    failures, count = [], 0
    background = []  # (line number, command, shown, process, its first line) of ` &` commands

    def stop_background():
        for n, command, shown, p, first in background:
            p.send_signal(signal.SIGINT)
            try:
                out, err = p.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                out, err = p.communicate()
            if p.returncode != 0:
                failures.append(f"README.md:{n}: `{command}` exits {p.returncode}: {err.strip()}")
                continue
            wrong = compare(shown, (first + out).splitlines())
            if wrong:
                failures.append(f"README.md:{wrong[0]}: {wrong[1]} (`{command}`, README.md:{n})")
        background.clear()

    with tempfile.TemporaryDirectory() as scratch:
        os.symlink(root / "scenes", pathlib.Path(scratch) / "scenes")
        # Scenes read the shared part meshes from assets/, beside scenes/.
        os.symlink(root / "assets", pathlib.Path(scratch) / "assets")
        for example in examples(lines):
            if example is None:
                stop_background()
                continue
            n, command, shown = example
            words = shlex.split(command)
            if words[1] in NOT_RUN:
                print(f"README.md:{n}: not run, {NOT_RUN[words[1]]}: {command}")
                continue
            count += 1
            if words[-1] == "&":
                p = subprocess.Popen([olp, *words[1:-1]], cwd=scratch, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True)
                # Ready once it has printed its first line, which is part of its output.
                background.append((n, command, shown, p, p.stdout.readline()))
                continue
            p = subprocess.run([olp, *words[1:]], cwd=scratch, capture_output=True, text=True,
                               timeout=120)
            if p.returncode != 0:
                failures.append(f"README.md:{n}: `{command}` exits {p.returncode}: "
                                f"{p.stderr.strip()}")
                continue
            wrong = compare(shown, p.stdout.splitlines())
            if wrong:
                failures.append(f"README.md:{wrong[0]}: {wrong[1]} (`{command}`, README.md:{n})")
        stop_background()
    return count, failures


def run_scenes(root, lines):
    failures, rows = [], {}
    start = lines.index("## Scenes")
    for n, line in enumerate(lines[start:], start + 1):
        if line.startswith("## ") and n > start + 1:
            break
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        m = re.fullmatch(r"`([^`]+)/`", cells[0]) if len(cells) == 3 else None
        if m:
            rows[m.group(1)] = (n, cells[2])
    scenes = sorted(str(p.parent.relative_to(root / "scenes"))
                    for p in (root / "scenes").rglob("expect.json"))
    for s in scenes:
        if s not in rows:
            failures.append(f"README.md:{start + 1}: the scenes table has no row for {s}/")
    for s, (n, outcome) in rows.items():
        expect = root / "scenes" / s / "expect.json"
        if not expect.exists():
            failures.append(f"README.md:{n}: {s}/ is not a scene (no expect.json)")
            continue
        e = json.loads(expect.read_text())
        verdict = re.match(r"(pass|warn|fail)\b", outcome)
        kinds = set(re.findall(r"`([a-z_]+)`", outcome))
        # A Movemaster scene vetted run by run (--branches all): the kinds of all its runs.
        runs = e["runs"] if "runs" in e else [e]
        want = {f["kind"] for r in runs for f in r.get("findings", [])}
        if not verdict or verdict.group(1) != e["verdict"]:
            failures.append(f"README.md:{n}: {s}: the table says {outcome!r}, expect.json's "
                            f"verdict is {e['verdict']}")
        elif kinds != want:
            failures.append(f"README.md:{n}: {s}: the table names the findings "
                            f"{sorted(kinds) or 'none'}, expect.json has {sorted(want) or 'none'}")
    return len(rows), failures


def main():
    olp, root, what = os.path.abspath(sys.argv[1]), pathlib.Path(sys.argv[2]).resolve(), sys.argv[3]
    lines = (root / "README.md").read_text(encoding="utf-8").split("\n")
    count, failures = run_examples(olp, root, lines) if what == "examples" else run_scenes(root, lines)
    for f in failures:
        print(f)
    if failures:
        return 1
    print(f"README.md: {count} {'examples print' if what == 'examples' else 'scenes have'} "
          f"what the README shows")
    return 0


if __name__ == "__main__":
    sys.exit(main())
