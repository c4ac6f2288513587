#!/usr/bin/env bash
# Installs the Debian packages olp builds with, where they are missing. Runs apt-get as root
# (or through sudo); does nothing when everything is there.
set -euo pipefail

packages=(
  g++ make cmake python3
  libeigen3-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev
  libassimp-dev libbullet-dev libfcl-dev libccd-dev
  libwebsocketpp-dev libasio-dev
  # the fuzz preset: clang with libFuzzer and the sanitizers' runtimes (docs/testing.md)
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages are installed"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
