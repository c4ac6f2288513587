#!/usr/bin/env python3
"""The layers (docs/layers.md) against every #include of engine/, robots/ and tools/.

    layers_test.py ROOT          check the tree at ROOT; exit 1 with one line per fault
    layers_test.py --self-test   check the checker on small trees with known faults

A file includes only headers of its own folder and of folders of lower layers; every file lies
in a listed folder; every included header exists; no chain of includes comes back to its start.
"""

import os
import re
import sys
import tempfile

TABLE = "docs/layers.md"
SCANNED = ("engine", "robots", "tools")
SOURCES = (".hpp", ".cpp", ".h", ".in")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
ROW = re.compile(r"^\|\s*(\d+)\s*\|\s*`([^`]+)`\s*\|")


def read_layers(root):
    """[(folder, layer)] in the table's order; raises ValueError on a malformed table."""
    path = os.path.join(root, TABLE)
    rows = []
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            m = ROW.match(line)
            if not m:
                continue
            layer, folder = int(m.group(1)), m.group(2).strip("/")
            if layer != len(rows) + 1:
                raise ValueError(f"{TABLE}:{n}: layer {layer} where {len(rows) + 1} is next")
            if any(folder == f for f, _ in rows):
                raise ValueError(f"{TABLE}:{n}: {folder} is listed twice")
            rows.append((folder, layer))
    if not rows:
        raise ValueError(f"{TABLE}: no table of layers")
    return rows


def folder_of(path, layers):
    """The listed folder `path` (relative, with /) belongs to: the longest that holds it."""
    best = None
    for folder, layer in layers:
        if path.startswith(folder + "/") and (best is None or len(folder) > len(best[0])):
            best = (folder, layer)
    return best


def sources(root):
    for top in SCANNED:
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
            dirnames.sort()
            for name in sorted(filenames):
                if name.endswith(SOURCES):
                    full = os.path.join(dirpath, name)
                    yield os.path.relpath(full, root).replace(os.sep, "/")


def check(root):
    """Every fault as one line, in a stable order."""
    layers = read_layers(root)
    faults = []
    graph = {}
    for src in sources(root):
        home = folder_of(src, layers)
        if home is None:
            faults.append(f"{src}: in no folder of {TABLE}")
            continue
        graph[src] = []
        with open(os.path.join(root, src), encoding="utf-8", errors="replace") as f:
            for n, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                target = m.group(1)
                if not target.startswith(tuple(t + "/" for t in SCANNED)):
                    continue  # a header of a dependency, or generated into the build
                if not os.path.isfile(os.path.join(root, target)):
                    faults.append(f"{src}:{n}: includes {target}, which does not exist")
                    continue
                graph[src].append(target)
                there = folder_of(target, layers)
                if there is None:
                    faults.append(f"{src}:{n}: includes {target}, in no folder of {TABLE}")
                elif there[1] > home[1]:
                    faults.append(
                        f"{src}:{n}: includes {target}: {home[0]} (layer {home[1]}) may not "
                        f"include {there[0]} (layer {there[1]}), a higher layer")
    faults += cycles(graph)
    return faults


def cycles(graph):
    """One line per include cycle found by a depth-first walk, each named from its first file."""
    faults = []
    state = {}  # file -> 1 on the walk's stack, 2 done
    stack = []

    def walk(node):
        state[node] = 1
        stack.append(node)
        for nxt in graph.get(node, []):
            if state.get(nxt) == 1:
                loop = stack[stack.index(nxt):] + [nxt]
                faults.append("include cycle: " + " -> ".join(loop))
            elif nxt not in state:
                walk(nxt)
        stack.pop()
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            walk(node)
    return faults


def write(root, files):
    for rel, text in files.items():
        full = os.path.join(root, rel)
        os.makedirs(os.path.dirname(full), exist_ok=True)
        with open(full, "w", encoding="utf-8") as f:
            f.write(text)


def self_test():
    table = ("| layer | folder | holds |\n| --- | --- | --- |\n"
             "| 1 | `engine/low` | x |\n| 2 | `engine/high` | y |\n| 3 | `tools` | z |\n")
    clean = {
        TABLE: table,
        "engine/low/a.hpp": "#pragma once\n#include <vector>\n",
        "engine/high/b.hpp": '#pragma once\n#include "engine/low/a.hpp"\n#include "engine/high/c.hpp"\n',
        "engine/high/c.hpp": "#pragma once\n",
        "tools/sub/main.cpp": '#include "engine/high/b.hpp"\n#include "gen/page.hpp"\n',
    }
    faulty = dict(clean)
    faulty.update({
        "engine/low/up.cpp": '#include "engine/low/a.hpp"\n  #include "engine/high/b.hpp"\n',
        "engine/high/c.hpp": '#pragma once\n#include "engine/high/d.hpp"\n',
        "engine/high/d.hpp": '#pragma once\n#include "engine/high/c.hpp"\n',
        "engine/stray/e.cpp": "int e;\n",
        "engine/high/f.cpp": '#include "engine/high/none.hpp"\n',
    })
    expected = [
        "engine/stray/e.cpp: in no folder of docs/layers.md",
        "engine/high/f.cpp:1: includes engine/high/none.hpp, which does not exist",
        "engine/low/up.cpp:2: includes engine/high/b.hpp: engine/low (layer 1) may not include "
        "engine/high (layer 2), a higher layer",
        "include cycle: engine/high/c.hpp -> engine/high/d.hpp -> engine/high/c.hpp",
    ]
    ok = True
    with tempfile.TemporaryDirectory() as d:
        write(d, clean)
        got = check(d)
        if got:
            print("self-test: a clean tree gave faults:", *got, sep="\n  ")
            ok = False
    with tempfile.TemporaryDirectory() as d:
        write(d, faulty)
        got = check(d)
        if sorted(got) != sorted(expected):
            print("self-test: the faulty tree gave", *got, "instead of", *expected, sep="\n  ")
            ok = False
    with tempfile.TemporaryDirectory() as d:
        write(d, {TABLE: table.replace("| 2 |", "| 3 |")})
        try:
            check(d)
            print("self-test: a table that skips a layer was taken")
            ok = False
        except ValueError as e:
            if str(e) != "docs/layers.md:4: layer 3 where 2 is next":
                print("self-test: wrong message for a skipped layer:", e)
                ok = False
    print("self-test: " + ("ok" if ok else "FAILED"))
    return 0 if ok else 1


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        faults = check(argv[1])
    except (OSError, ValueError) as e:
        print(e)
        return 1
    for f in faults:
        print(f)
    if faults:
        print(f"{len(faults)} fault(s) against {TABLE}")
        return 1
    print(f"layers: every include of {', '.join(SCANNED)} keeps to {TABLE}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
