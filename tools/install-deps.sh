#!/usr/bin/env bash
# Installs the Debian packages olp builds with, where they are missing, then the 3D viewer's
# Node packages (web/package-lock.json) with npm ci. Runs apt-get as root (or through sudo);
# does nothing when everything is there.
set -euo pipefail

packages=(
  g++ make cmake python3
  libeigen3-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev
  libassimp-dev libbullet-dev libfcl-dev libccd-dev
  libwebsocketpp-dev libasio-dev
  # the fuzz preset: clang with libFuzzer and the sanitizers' runtimes (docs/testing.md)
  clang libclang-rt-14-dev
  # the browser tests of the 3D report and of the studio
  chromium
)
# Node.js and npm from Debian unless some node and npm are there already (another packaging
# of Node conflicts with Debian's npm).
command -v node >/dev/null || packages+=(nodejs)
command -v npm >/dev/null || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages are installed"
else
  echo "install-deps: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install" >&2; exit 1; }
    sudo="sudo"
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The viewer's packages, exactly as the lockfile gives them; again only when they changed.
web="$(dirname "$0")/../web"
stamp="$web/node_modules/.installed-package-lock.json"
if ! cmp -s "$web/package-lock.json" "$stamp" 2>/dev/null; then
  echo "install-deps: npm ci in web/"
  (cd "$web" && npm ci --no-audit --no-fund)
  cp "$web/package-lock.json" "$stamp"
fi
