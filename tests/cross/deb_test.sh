#!/usr/bin/env bash
# deb_test.sh BUILD_DIR WORK_DIR HOST_NAV_MAP EMULATOR
# The Debian packages of BUILD_DIR (cmake/Packaging.cmake): cpack builds them; dpkg-deb --info
# shows them and their Depends must name the libraries the binaries link; tablenav-runtime is
# unpacked into a scratch root (dpkg -x: no installation on this machine) and its nav-run, run
# from there (under EMULATOR for a cross build, "" natively), prints --help, and runs a simulated
# Eurobot run through the service's start script and /etc/default/tablenav.
set -euo pipefail
build=$1 work=$2 nav_map=$3 emu=$4
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work"
mkdir -p "$work"
arch=$(sed -n 's/^set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE "\(.*\)")$/\1/p' "$build/CPackConfig.cmake")
[ -n "$arch" ] || fail "no CPACK_DEBIAN_PACKAGE_ARCHITECTURE in $build/CPackConfig.cmake"
(cd "$build" && cpack -G DEB -B "$work/out") >"$work/cpack.log" 2>&1 ||
  { cat "$work/cpack.log"; fail "cpack"; }
runtime=$(ls "$work"/out/tablenav-runtime_*_"$arch".deb) || fail "no tablenav-runtime .deb for $arch"
for deb in "$work"/out/*.deb; do
  echo "== $(basename "$deb")"
  dpkg-deb --info "$deb"
  [ "$(dpkg-deb --field "$deb" Architecture)" = "$arch" ] || fail "$deb: not $arch"
done
depends=$(dpkg-deb --field "$runtime" Depends)
for lib in libc6 libstdc++6 libyaml-cpp0.7 libssl3; do
  grep -Eq "(^|, )${lib//+/\\+}( |,|$)" <<<"$depends" || fail "tablenav-runtime Depends lacks $lib: $depends"
done
tools=$(ls "$work"/out/tablenav-tools_*.deb 2>/dev/null || true)
if [ -n "$tools" ]; then
  depends=$(dpkg-deb --field "$tools" Depends)
  for lib in libcairo2 libgmp10 libyaml-cpp0.7; do
    grep -Eq "(^|, )${lib//+/\\+}( |,|$)" <<<"$depends" || fail "tablenav-tools Depends lacks $lib: $depends"
  done
fi

root=$work/root
dpkg -x "$runtime" "$root"
for f in usr/bin/nav-run usr/bin/nav-sim usr/bin/nav-cmd usr/lib/tablenav/tablenav-nav-start \
  usr/lib/systemd/system/tablenav-nav.service etc/default/tablenav \
  usr/share/tablenav/config/drives-odrive.yaml usr/share/tablenav/config/drives-cia402.yaml; do
  [ -e "$root/$f" ] || fail "tablenav-runtime has no /$f"
done
dpkg-deb --ctrl-tarfile "$runtime" | tar -xO ./conffiles | grep -qx /etc/default/tablenav ||
  fail "/etc/default/tablenav is not a conffile"

# shellcheck disable=SC2086
$emu "$root/usr/bin/nav-run" --help >"$work/help.out" || fail "nav-run --help: exit $?"
grep -q "^nav-run: load a bundle" "$work/help.out" || fail "nav-run --help: $(cat "$work/help.out")"

# The service's way: /etc/default/tablenav, its bundle and bus replaced, through the start
# script (which execs nav-run: here a shim adding the emulator).
"$nav_map" build maps/eurobot.yaml -o "$work/bundle" >/dev/null
printf '#!/bin/sh\nexec %s %s "$@"\n' "$emu" "$root/usr/bin/nav-run" >"$work/nav-run"
chmod +x "$work/nav-run"
rc=0
(
  set -a
  # shellcheck disable=SC1091
  . "$root/etc/default/tablenav"
  # shellcheck disable=SC2034 # exported: set -a
  TABLENAV_BUNDLE=$work/bundle TABLENAV_BUS=sim TABLENAV_LOG_DIR=$work/logs
  # shellcheck disable=SC2034
  TABLENAV_NAV_RUN=$work/nav-run
  exec sh "$root/usr/lib/tablenav/tablenav-nav-start"
) >"$work/run.out" 2>&1 || rc=$?
cat "$work/run.out"
[ "$rc" -eq 0 ] || fail "the simulated run from the unpacked package: exit $rc"
ls "$work"/logs/run-*.csv >/dev/null || fail "no trajectory log in TABLENAV_LOG_DIR"
# The packaged nav-cmd runs. (The service itself is not run here: under this qemu-user a new
# thread never starts, a three-line std::thread program hangs in pthread_create, and the service
# has its own thread; test_service_e2e runs it natively.)
# shellcheck disable=SC2086
$emu "$root/usr/bin/nav-cmd" --help >"$work/cmd-help.out" || fail "nav-cmd --help: exit $?"
grep -q "^nav-cmd: talk to nav-run" "$work/cmd-help.out" || fail "nav-cmd --help: $(cat "$work/cmd-help.out")"
# A missing setting: exit 2 (the unit does not restart) with the variable named.
rc=0
env -i TABLENAV_BUNDLE="$work/bundle" sh "$root/usr/lib/tablenav/tablenav-nav-start" \
  >"$work/bad.out" 2>&1 || rc=$?
if [ "$rc" -ne 2 ] || ! grep -q "TABLENAV_BUS is not set" "$work/bad.out"; then
  fail "start script without TABLENAV_BUS: exit $rc, $(cat "$work/bad.out")"
fi

# The unit parses without a warning (systemd-analyze verify; its paths pointed into the
# scratch root, where the start script and the settings are).
if command -v systemd-analyze >/dev/null; then
  mkdir -p "$work/unit"
  sed "s|=/usr/lib/tablenav/|=$root/usr/lib/tablenav/|; s|=/etc/default/tablenav|=$root/etc/default/tablenav|" \
    "$root/usr/lib/systemd/system/tablenav-nav.service" >"$work/unit/tablenav-nav.service"
  rc=0
  systemd-analyze verify "$work/unit/tablenav-nav.service" >"$work/verify.out" 2>&1 || rc=$?
  if [ "$rc" -ne 0 ] || [ -s "$work/verify.out" ]; then
    fail "systemd-analyze verify tablenav-nav.service: exit $rc, $(cat "$work/verify.out")"
  fi
else
  echo "(no systemd-analyze here: the unit file is not verified)"
fi
echo "ok: $(cd "$work/out" && echo ./*.deb)"
