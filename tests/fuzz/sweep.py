#!/usr/bin/env python3
"""A sweep of mutated input files through `olp info`, `path` and `vet`.

Usage: sweep.py OLP [--count N] [--seed S] [--timeout SECONDS]

Each case mutates one bundled scene (its .olp or .pts) with one change of a class of bad input
that broke olp before: a number made huge, subnormal, not finite or an integer at the edge of
64 bits; a line cut short, dropped, doubled or turned to binary; a word made upper-case. Every
case must end in exit 0, 1 or 2 within the time limit, with no sanitizer report, and an exit 2
must name a file and a line ("FILE:LINE: ..."). Run it on the `sanitize` build to catch memory
errors. Prints every case that breaks a rule and a summary; exits 1 if there is any.
"""
import argparse
import pathlib
import random
import re
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
VALUES = ["1e308", "-1e308", "1e200", "1e160", "1e15", "2147483647", "1e-310", "1e-320",
          "4.9e-324", "nan", "inf", "-inf", "1e999", "9223372036854775807",
          "-9223372036854775808", "0", "-0", "-1", "0x10", "1,5", ""]
NUMBER = re.compile(r"(?<![\w.])-?\d+(\.\d*)?(e-?\d+)?(?![\w.])")


def mutate(text, rng):
    lines = text.split("\n")
    kind = rng.choice(["number", "number", "number", "truncate", "drop", "double", "binary",
                       "upper", "cut"])
    i = rng.randrange(len(lines))
    if kind == "number":
        hits = [(k, m) for k, l in enumerate(lines) for m in NUMBER.finditer(l)
                if not l.lstrip().startswith("#")]
        if hits:
            k, m = rng.choice(hits)
            lines[k] = lines[k][:m.start()] + rng.choice(VALUES) + lines[k][m.end():]
    elif kind == "truncate":
        return "\n".join(lines[:i]) + "\n" + lines[i][:rng.randrange(len(lines[i]) + 1)], kind
    elif kind == "drop":
        del lines[i]
    elif kind == "double":
        lines.insert(i, lines[i])
    elif kind == "binary":
        raw = bytearray(lines[i].encode())
        raw.insert(rng.randrange(len(raw) + 1), rng.choice([0, 0xff, 0x7f, 0xc3, 0x0d]))
        lines[i] = raw.decode("latin-1")
    elif kind == "upper":
        lines[i] = lines[i].upper()
    elif kind == "cut":
        return text[:rng.randrange(len(text))], kind
    return "\n".join(lines), kind


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("olp")
    ap.add_argument("--count", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=60)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    scenes = sorted(p.parent for p in ROOT.glob("scenes/**/expect.json"))
    problems = 0
    counts = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        for n in range(a.count):
            scene = rng.choice(scenes)
            cell = next(scene.glob("*.olp"))
            prog = next(scene.glob("*.pts"))
            target = rng.choice([cell, prog])
            text, kind = mutate(target.read_text(encoding="latin-1"), rng)
            c, p = tmp / cell.name, tmp / prog.name
            c.write_bytes(cell.read_bytes())
            p.write_bytes(prog.read_bytes())
            (tmp / target.name).write_bytes(text.encode("latin-1"))
            cmd = rng.choice([["info", str(c)], ["path", str(c), str(p)],
                              ["vet", str(c), str(p), "--no-physics"], ["vet", str(c), str(p)]])
            try:
                r = subprocess.run([a.olp] + cmd, capture_output=True, timeout=a.timeout,
                                   text=True, errors="replace")
                rc, err = r.returncode, r.stderr
            except subprocess.TimeoutExpired:
                rc, err = "timeout", ""
            counts[rc] = counts.get(rc, 0) + 1
            why = None
            if rc not in (0, 1, 2):
                why = f"exit {rc}"
            elif "Sanitizer" in err or "runtime error:" in err:
                why = "sanitizer report"
            elif rc == 2 and not re.match(r"olp: [^\n]*?:\d+: ", err):
                why = "no line in the message"
            if why:
                problems += 1
                case = tmp.parent / f"olp-sweep-{a.seed}-{n}{target.suffix}"
                case.write_bytes(text.encode("latin-1"))
                print(f"case {n} ({scene.name}, {target.name}, {kind}, {' '.join(cmd[:1])}): "
                      f"{why}; kept as {case}\n    {err.strip()[:300]}")
    print(f"{a.count} cases, exits {dict(sorted(counts.items(), key=str))}, {problems} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
