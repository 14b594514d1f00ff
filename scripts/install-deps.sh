#!/usr/bin/env bash
# Installs wormtune's build and run dependencies from Debian packages. Idempotent:
# does nothing (and needs no network) when everything is already there.
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libnlopt-cxx-dev coinor-libipopt-dev libceres-dev libsundials-dev
  libgtest-dev libbenchmark-dev libpcg-cpp-dev
  libopenmpi-dev openmpi-bin libpagmo-dev
  python3 python3-matplotlib python3-numpy python3-yaml python3-pil
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
