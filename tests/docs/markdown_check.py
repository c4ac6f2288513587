#!/usr/bin/env python3
"""The Markdown of README.md and docs/*.md: every code fence closes, and every relative link and
image names a file or folder that exists.

Fences by CommonMark's rules: a fence opens with three or more backticks (or tildes) after at
most three spaces, followed by an info string without backticks; it closes with a line of only
as many or more of the same character after at most three spaces, and trailing spaces. A line
inside a block that starts like a fence but carries text (```` ``` text ````) does not close it:
that is reported, as is a fence still open at the end of a file, because either way the rest of
the page renders as code.

Links: `[text](target)`, `![alt](target)` and `[label]: target` outside code, with a target that
is not a URL (no scheme) or an anchor of the same page; the target, less its `#anchor`, is taken
from the Markdown file's folder.

Usage: markdown_check.py ROOT [FILE...] (default: ROOT/README.md and ROOT/docs/*.md).
Prints one line per problem, `FILE:LINE: what`, and exits 1 if there is any.
"""

import pathlib
import re
import sys

FENCE = re.compile(r"^( {0,3})(`{3,}|~{3,})(.*)$")
INLINE_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*<?([^)\s>]*)>?(?:\s+\"[^\"]*\")?\s*\)")
REFERENCE = re.compile(r"^ {0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
CODE_SPAN = re.compile(r"(`+)(?:.|\n)*?(?<!`)\1(?!`)")
SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:")


def check(path: pathlib.Path, shown: str) -> list[str]:
    problems = []
    lines = path.read_text(encoding="utf-8").split("\n")
    prose = []  # (line number, text) of the lines outside code blocks
    open_at = None  # (line number, fence character, length) of the open block
    for n, line in enumerate(lines, 1):
        m = FENCE.match(line)
        if open_at is None:
            if m and not (m.group(2)[0] == "`" and "`" in m.group(3)):
                open_at = (n, m.group(2)[0], len(m.group(2)))
            else:
                prose.append((n, line))
            continue
        start, char, length = open_at
        if m and m.group(2)[0] == char and len(m.group(2)) >= length:
            if m.group(3).strip() == "":
                open_at = None
            else:
                problems.append(
                    f"{shown}:{n}: a fence with text after it ({line.strip()[:40]!r}) does not "
                    f"close the code block opened at line {start}: a closing fence stands alone "
                    f"on its line")
    if open_at is not None:
        problems.append(f"{shown}:{open_at[0]}: the code block opened here is never closed")

    # Links and images in the prose, a paragraph at a time (link text may span lines), code
    # spans blanked out with their line breaks kept.
    text = "\n".join(t for _, t in prose)
    numbers = [n for n, _ in prose]
    text = CODE_SPAN.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
    targets = []
    for m in INLINE_LINK.finditer(text):
        targets.append((numbers[text.count("\n", 0, m.start())], m.group(1)))
    for i, t in enumerate(text.split("\n")):
        m = REFERENCE.match(t)
        if m:
            targets.append((numbers[i], m.group(1)))
    for n, target in sorted(targets):
        if not target or target.startswith("#") or SCHEME.match(target):
            continue
        file = target.split("#", 1)[0]
        if not (path.parent / file).exists():
            problems.append(f"{shown}:{n}: the link's target {file} does not exist")
    return problems


def main() -> int:
    root = pathlib.Path(sys.argv[1])
    files = [pathlib.Path(f) for f in sys.argv[2:]] or [root / "README.md",
                                                         *sorted((root / "docs").glob("*.md"))]
    problems = []
    for f in files:
        try:
            shown = f.relative_to(root)
        except ValueError:
            shown = f
        problems += check(f, str(shown))
    for p in problems:
        print(p)
    if not problems:
        print(f"{len(files)} files: the fences balance, every relative link and image exists")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
