#!/usr/bin/env python3
"""Functions over 100 lines in engine/ and tools/, each of which must say why in a comment.

    long_functions_test.py ROOT          check the tree at ROOT; exit 1 with one line per fault
    long_functions_test.py --list ROOT   print every function with its length, longest first
    long_functions_test.py --self-test   check the checker on small sources with known lengths

A function is a definition that starts at the left margin (the house style indents no
namespace) and runs to its matching brace; its length counts the signature's lines. A function
longer than LIMIT lines passes only where the comment just above it says why, in a line that
holds "over 100 lines". Braces in comments, strings, characters and raw strings are not
counted.
"""

import os
import re
import sys
import tempfile

LIMIT = 100
SCANNED = ("engine", "tools")
SOURCES = (".hpp", ".cpp")
REASON = "over 100 lines"
# A line that cannot begin a function definition.
NOT_START = re.compile(r"^(#|//|/\*|\*|namespace\b|extern\b|}|\)|template\s*<[^>]*>\s*$|"
                       r"(struct|class|enum|union)\b[^(]*$|using\b|typedef\b)")


def strip_code(text):
    """`text` with comments, strings, characters and raw strings blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "R" and text.startswith('"', i + 1) and not (i and (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = ")" + m.group(1) + '"'
            j = text.find(end, i + m.end())
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(" " * (j - i))
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(text):
    """[(name, first line, length)] of the function definitions in `text` (a C++ source)."""
    lines = strip_code(text).split("\n")
    found, stack, start = [], [], None  # stack: "ns" for a namespace's brace, else "code"
    depth = lambda: sum(1 for b in stack if b == "code")
    for number, line in enumerate(lines, 1):
        if depth() == 0 and start is None and line[:1].strip() and not NOT_START.match(line):
            start = number
        if depth() == 0 and start is not None and ";" in line and "{" not in line:
            start = None  # a declaration
            continue
        for k, ch in enumerate(line):
            if ch == "{":
                if depth() == 0 and re.match(r"\s*(inline\s+)?namespace\b|\s*extern\b", line):
                    stack.append("ns")
                    continue
                if depth() == 0 and start is not None:
                    head = " ".join(lines[start - 1:number - 1] + [line[:k]])
                    m = re.search(r"([~\w:]+(?:operator\S*)?)\s*\(", head)
                    if m:
                        found.append([m.group(1), start, None])
                    start = None
                stack.append("code")
            elif ch == "}" and stack:
                stack.pop()
                if depth() == 0 and found and found[-1][2] is None:
                    found[-1][2] = number - found[-1][1] + 1
        if depth() == 0 and line.strip().endswith((";", "}")):
            start = None
    return [(name, first, length) for name, first, length in found if length is not None]


def has_reason(text_lines, first):
    """Whether the comment just above line `first` (1-based) holds REASON."""
    i = first - 2
    while i >= 0 and text_lines[i].lstrip().startswith(("//", "template")):
        if REASON in text_lines[i]:
            return True
        i -= 1
    return False


def scan(root):
    """[(path, name, first, length, reason)] of every function of the scanned folders."""
    rows = []
    for top in SCANNED:
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
            dirnames.sort()
            for name in sorted(filenames):
                if not name.endswith(SOURCES):
                    continue
                full = os.path.join(dirpath, name)
                rel = os.path.relpath(full, root).replace(os.sep, "/")
                with open(full, encoding="utf-8", errors="replace") as f:
                    text = f.read()
                text_lines = text.split("\n")
                for fn, first, length in functions(text):
                    rows.append((rel, fn, first, length, has_reason(text_lines, first)))
    return rows


def faults(root):
    return [f"{path}:{first}: {fn} is {length} lines (over {LIMIT}) and no comment above it "
            f"says why ('{REASON}: ...')"
            for path, fn, first, length, reason in scan(root) if length > LIMIT and not reason]


def self_test():
    body = "\n".join(f"  x += {i};" for i in range(LIMIT))
    cases = {
        "short": ("int f(int x) {\n  return x;\n}\n", [("f", 1, 3)]),
        "signature on two lines": ("std::string g(int a,\n              int b) {\n  return {};\n}\n",
                                   [("g", 1, 4)]),
        "braces in strings and comments": (
            'void h() {\n  const char* s = "{{";  // }\n  char c = \'}\';\n  auto r = R"x({)x";\n}\n',
            [("h", 1, 5)]),
        "a class and a namespace": (
            "namespace a {\nstruct S {\n  int f() { return 1; }\n};\nvoid A::m() {\n}\n}  // namespace a\n",
            [("A::m", 5, 2)]),
        "a declaration then a definition": ("int f(int);\nint f(int x) {\n  return x;\n}\n",
                                            [("f", 2, 3)]),
    }
    bad = 0
    for what, (src, want) in cases.items():
        got = functions(src)
        if got != want:
            print(f"self-test: {what}: got {got}, want {want}")
            bad += 1
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "engine", "x"))
        long_fn = "int f(int x) {\n" + body + "\n  return x;\n}\n"
        with open(os.path.join(root, "engine", "x", "a.cpp"), "w") as f:
            f.write("// Short.\n" + long_fn + "\n// " + REASON + ": one table.\n" +
                    long_fn.replace("f(", "g("))
        got = faults(root)
        want = [f"engine/x/a.cpp:2: f is {LIMIT + 3} lines (over {LIMIT}) and no comment above "
                f"it says why ('{REASON}: ...')"]
        if got != want:
            print(f"self-test: the faults of a tree: got {got}, want {want}")
            bad += 1
    print("self-test: ok" if not bad else f"self-test: {bad} failed")
    return 1 if bad else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) == 3 and argv[1] == "--list":
        rows = sorted(scan(argv[2]), key=lambda r: -r[3])
        for path, fn, first, length, reason in rows:
            print(f"{length:5}  {path}:{first}  {fn}{'  (says why)' if reason else ''}")
        return 0
    if len(argv) != 2:
        print(__doc__.strip().split("\n\n")[1])
        return 2
    found = faults(argv[1])
    for line in found:
        print(line)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
