# Debian packages with CPack (docs/deployment.md): `cpack -G DEB` in a build directory makes
#   tablenav-runtime  nav-run, nav-sim (and nav-bench in a NAV_OFFLINE_TOOLS=OFF build, the
#                     robot's), the drive configuration examples in /usr/share/tablenav, the
#                     systemd unit tablenav-nav.service and its settings /etc/default/tablenav;
#                     amd64, or arm64 / armhf from scripts/cross.sh.
#   tablenav-tools    nav-map, nav-render, nav-bench: the laptop's (needs the offline tools).
# Depends come from dpkg-shlibdeps (the libraries the binaries really link, at the versions
# their symbols need). The install rules below are apart from nav_app's (component
# "Unspecified": binaries, static libraries and headers for find_package(tablenav)), which the
# packages leave out.

# The Debian architecture: the toolchain file's (NAV_DEB_ARCH), else the build machine's.
if(NOT NAV_DEB_ARCH)
  execute_process(COMMAND dpkg --print-architecture OUTPUT_VARIABLE _nav_deb_arch
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  set(NAV_DEB_ARCH "${_nav_deb_arch}" CACHE STRING "Debian architecture of the packages")
endif()

install(TARGETS nav-run nav-sim nav-cmd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
if(NAV_OFFLINE_TOOLS)
  install(TARGETS nav-map nav-render nav-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
          COMPONENT tools)
else()
  # The robot measures its own CPU with it (docs/deployment.md); without decompose, scaling.
  install(TARGETS nav-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
endif()
install(FILES config/drives-odrive.yaml config/drives-cia402.yaml config/drives-mapped.yaml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/tablenav/config COMPONENT runtime)
install(FILES tests/scenarios/missions/no-reverse.yaml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/tablenav/examples RENAME mission-no-reverse.yaml
        COMPONENT runtime)
install(FILES docs/deployment.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/tablenav-runtime
        COMPONENT runtime)
# /usr/lib/systemd/system: bookworm has merged /usr, so this is also /lib/systemd/system.
install(FILES packaging/tablenav-nav.service DESTINATION lib/systemd/system COMPONENT runtime)
install(PROGRAMS packaging/tablenav-nav-start DESTINATION lib/tablenav COMPONENT runtime)
# Absolute: /etc/default/tablenav whatever the prefix (a conffile: upgrades keep local edits).
install(FILES packaging/default-tablenav DESTINATION /etc/default RENAME tablenav
        COMPONENT runtime)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME tablenav)
set(CPACK_PACKAGE_VENDOR "tablenav")
set(CPACK_PACKAGE_CONTACT "tablenav maintainers <tablenav@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
if(NAV_OFFLINE_TOOLS)
  set(CPACK_COMPONENTS_ALL runtime tools)
else()
  set(CPACK_COMPONENTS_ALL runtime)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # NAME_VERSION_ARCH.deb
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${NAV_DEB_ARCH})
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)  # with the target's strip (CMAKE_STRIP): no symbol tables to ship
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME tablenav-runtime)
set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME tablenav-tools)
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
    "tablenav on the robot: nav-run (DWA / GDWA-RHC navigation over CAN, the navigation service), nav-cmd, nav-sim, a systemd unit")
set(CPACK_COMPONENT_TOOLS_DESCRIPTION
    "tablenav on the laptop: nav-map (bundles), nav-render (pictures), nav-bench (timings)")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA ${PROJECT_SOURCE_DIR}/packaging/conffiles)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
