#!/usr/bin/env bash
# scripts/cross.sh arm64|armhf [--no-test] [--package] [CMAKE_ARGS...]
# The robot's build: the runtime only (NAV_OFFLINE_TOOLS=OFF: nav-run, nav-sim, nav-bench without
# its CGAL subcommands) cross-compiled with Debian's cross toolchain and multiarch libraries into
# build/cross-ARCH, then its tests run under qemu-user (tests/cross: unit tests, a simulated
# Eurobot run, native-vs-emulated first cycles, the UDP loop, the .deb). --package also leaves
# tablenav-runtime_VERSION_ARCH.deb in build/cross-ARCH/packages. docs/deployment.md.
#
# Installs what it needs first (root or sudo; apt only when something is missing):
# dpkg --add-architecture ARCH, crossbuild-essential-ARCH, the target's libraries
# (libyaml-cpp0.7, libgtest-dev, libssl-dev for ARCH) and qemu-user.
# The bundles and the native side of the comparison come from a native build directory with
# nav-map and nav-run: $NAV_HOST_BUILD_DIR, else build/release or build/dev if they have both,
# else one is built (runtime tools only) into build/cross-host.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() { echo "usage: scripts/cross.sh arm64|armhf [--no-test] [--package] [CMAKE_ARGS...]" >&2; exit 2; }
[ $# -ge 1 ] || usage
arch=$1
shift
case $arch in
  arm64) triple=aarch64-linux-gnu qemu=qemu-aarch64 ;;
  armhf) triple=arm-linux-gnueabihf qemu=qemu-arm ;;
  *) usage ;;
esac
run_tests=1 package=0 cmake_args=()
for a in "$@"; do
  case $a in
    --no-test) run_tests=0 ;;
    --package) package=1 ;;
    *) cmake_args+=("$a") ;;
  esac
done
jobs=$(nproc)
SUDO=
[ "$(id -u)" -eq 0 ] || SUDO=sudo

# ---- packages
installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q 'install ok installed'; }
# libyaml-cpp-dev is not co-installable across architectures in bookworm (installing the
# target's would remove the build machine's): the target gets the runtime library only, the
# headers are the build machine's (cmake/cross/yaml-cpp/yaml-cpp-config.cmake).
packages=(crossbuild-essential-"$arch" libyaml-cpp0.7:"$arch" libgtest-dev:"$arch"
          libssl-dev:"$arch" qemu-user libyaml-cpp-dev dpkg-dev python3 time)
missing=()
for p in "${packages[@]}"; do installed "$p" || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "cross: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  if ! dpkg --print-foreign-architectures | grep -qx "$arch"; then
    $SUDO dpkg --add-architecture "$arch"
  fi
  $SUDO apt-get update -q
  # Never at the build machine's expense: refuse if apt would remove anything to do it.
  removals=$(apt-get install -s -q --no-install-recommends "${missing[@]}" | sed -n 's/^Remv //p')
  if [ -n "$removals" ]; then
    echo "cross: installing ${missing[*]} would remove: $removals; not doing it" >&2
    exit 1
  fi
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
v_target=$(dpkg-query -W -f='${Version}' "libyaml-cpp0.7:$arch")
v_headers=$(dpkg-query -W -f='${Version}' libyaml-cpp-dev)
if [ "$v_target" != "$v_headers" ]; then
  echo "cross: libyaml-cpp0.7:$arch $v_target and the headers' libyaml-cpp-dev $v_headers differ" >&2
  exit 1
fi

# ---- the build machine's nav-map and nav-run
has_tools() { [ -x "$1/apps/nav-map/nav-map" ] && [ -x "$1/apps/nav-run/nav-run" ]; }
host=${NAV_HOST_BUILD_DIR:-}
if [ -z "$host" ]; then
  for d in build/release build/dev; do
    if has_tools "$d"; then host=$d; break; fi
  done
fi
if [ -z "$host" ]; then
  host=build/cross-host
  echo "== cross: native nav-map and nav-run into $host"
  cmake -S . -B "$host" -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF >/dev/null
  cmake --build "$host" -j "$jobs" --target nav-map nav-run
fi
has_tools "$host" || { echo "cross: $host has no nav-map and nav-run" >&2; exit 1; }
host=$(cd "$host" && pwd)

# ---- configure, build, test
dir=build/cross-$arch
mkdir -p build
echo "== cross-$arch: configure and build"
cmake -S . -B "$dir" -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/$triple.cmake \
  -DCMAKE_BUILD_TYPE=Release -DNAV_OFFLINE_TOOLS=OFF -DNAV_HOST_BUILD_DIR="$host" \
  "${cmake_args[@]}" >"$dir.configure.log" 2>&1 || { cat "$dir.configure.log"; exit 1; }
cmake --build "$dir" -j "$jobs"
if [ "$run_tests" -eq 1 ]; then
  echo "== cross-$arch: test under $qemu"
  ctest --test-dir "$dir" -j "$jobs" --output-on-failure --timeout 600
fi
if [ "$package" -eq 1 ]; then
  (cd "$dir" && cpack -G DEB -B "$PWD/packages" >/dev/null)
  ls "$dir"/packages/*.deb
fi
