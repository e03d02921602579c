#!/usr/bin/env bash
# Installs the Debian packages penumbra builds and tests with, if any is
# missing (idempotent; needs root, as on a fresh Debian 12 machine).
set -euo pipefail
packages=(build-essential cmake pkg-config clang libclang-rt-14-dev
          libglm-dev libtbb-dev libgtest-dev libgmock-dev libbenchmark-dev
          librapidcheck-dev libosmesa6-dev
          libdraco-dev libopenimageio-dev nlohmann-json3-dev libcli11-dev libembree-dev
          python3-matplotlib fonts-dejavu-core)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
