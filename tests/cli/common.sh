# What the command-line tests share, sourced by cli_test.sh and hostile_test.sh with the
# olp binary as $1: the binary's absolute path (some cases change the working folder), the
# bundled pick-and-place scene, a temporary folder removed on exit, and `run`.
olp=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
scene=$root/scenes/pick-place
cell=$scene/pick-place.olp
prog=$scene/pick-place.pts
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }

# Runs olp, keeping stdout, stderr and the exit status in $out, $err, $rc.
run() {
  local e
  e=$(mktemp)
  out=$("$olp" "$@" 2>"$e")
  rc=$?
  err=$(cat "$e")
  rm -f "$e"
}
