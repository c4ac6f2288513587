#!/usr/bin/env bash
# Configuring without node: the engine configures, only the viewer's bundle needs node, and its
# build stops with a message that says what to do. Usage: no_node_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
trap 'rm -rf "$work"' EXIT

# A node that is not there (OLP_NODE names where it would be).
if ! cmake -G "Unix Makefiles" -S "$src" -B "$work" -DOLP_NODE="$work/no-node" -DOLP_BUILD_TESTS=OFF \
     -DOLP_BUILD_BENCHMARKS=OFF >"$work/configure.log" 2>&1; then
  echo "configuring without node failed:"; cat "$work/configure.log"; exit 1
fi
# CMake wraps a warning's lines: read the log as one line.
warned="node (Node.js) is missing: the 3D viewer (olp::viewer, and \`olp\` with it) cannot be built; run tools/install-deps.sh (or \`npm ci\` in web/), or set OLP_VIEWER_BUNDLE"
tr -s ' \n' '  ' <"$work/configure.log" | grep -qF "$warned" ||
  { echo "no warning about node:"; cat "$work/configure.log"; exit 1; }

# No library of the engine but the viewer waits on the bundle (the Makefiles' target graph:
# one line "X.dir/all: Y.dir/all" per target X depends on).
deps=$(grep -E '^engine/[a-z]+/CMakeFiles/olp_[a-z]+\.dir/all: .*olp_viewer(_bundle)?\.dir/all' \
         "$work/CMakeFiles/Makefile2" | grep -v '^engine/viewer/' || true)
if [ -n "$deps" ]; then echo "engine libraries that need the viewer:"; echo "$deps"; exit 1; fi
grep -q '^engine/vet/CMakeFiles/olp_vet\.dir/all: engine/core/' "$work/CMakeFiles/Makefile2" ||
  { echo "the target graph is not where this test reads it"; exit 1; }

# The bundle's own target stops with the message.
if cmake --build "$work" --target olp_viewer_bundle >"$work/build.log" 2>&1; then
  echo "the bundle was built without node"; exit 1
fi
want="node (Node.js) is missing: the 3D viewer cannot be bundled; run tools/install-deps.sh (or \`npm ci\` in web/), or set OLP_VIEWER_BUNDLE"
grep -qxF "$want" "$work/build.log" || { echo "not the message:"; cat "$work/build.log"; exit 1; }

# A bundle built elsewhere is compiled in without node.
printf 'var OlpViewer = {}; /* prebuilt */\n' >"$work/prebuilt.js"
cmake "$work" -DOLP_VIEWER_BUNDLE="$work/prebuilt.js" >"$work/configure2.log" 2>&1 ||
  { echo "configuring with OLP_VIEWER_BUNDLE failed:"; cat "$work/configure2.log"; exit 1; }
if grep -q "node (Node.js) is missing" "$work/configure2.log"; then
  echo "node still asked for with OLP_VIEWER_BUNDLE"; exit 1
fi
cmake --build "$work" --target olp_viewer_bundle >"$work/build2.log" 2>&1 ||
  { echo "the prebuilt bundle was not compiled in:"; cat "$work/build2.log"; exit 1; }
grep -qF 'R"olpjs(var OlpViewer = {}; /* prebuilt */' "$work/engine/viewer/viewer_bundle.cpp" ||
  { echo "viewer_bundle.cpp does not hold the prebuilt bundle"; exit 1; }
echo "ok: configured without node; only olp_viewer_bundle needs it, or a prebuilt bundle"
