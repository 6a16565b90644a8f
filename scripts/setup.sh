#!/usr/bin/env bash
# Installs exactly the Debian (bookworm) packages tablenav needs to build, test and run.
# Idempotent: packages already present are skipped; apt-get runs only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ninja-build
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev   # exact geometry (offline only)
  libeigen3-dev
  libyaml-cpp-dev
  libcli11-dev
  libcairo2-dev libpng-dev                           # nav-render (PNG written with libpng)
  nlohmann-json3-dev
  libssl-dev                                         # SHA-256 of bundle files (libcrypto)
  libgtest-dev libgmock-dev googletest
  libbenchmark-dev
  can-utils                                          # log2long etc. for log-format tests
  python3-can                                        # tests/interop: python-can as the other end
  python3-jsonschema                                 # tests: nav-bench --json against its schema
  clang-14 libclang-rt-14-dev                        # libFuzzer harnesses (scripts/fuzz.sh)
)

# The cross builds for the robot (arm64, armhf: multiarch libraries, qemu-user) install their
# own packages: scripts/cross.sh.

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
