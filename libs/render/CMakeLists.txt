# nav::render: Cairo pictures of bundles (nav-render). Cairo and libpng are private dependencies
# and stay out of the public headers; GLOBAL so the tests can read PNGs back with Cairo.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET GLOBAL libpng)
nav_library(render
  SOURCES src/render.cpp src/canvas.cpp src/registry.cpp src/layers_map.cpp src/png_writer.cpp
          src/layers_planning.cpp src/layers_run.cpp
          src/view_collision.cpp src/view_samples.cpp
  DEPS nav::map nav::geometry nav::core nav::planning nav::collision nav::dwa nav::trajectory
  PRIVATE_DEPS PkgConfig::CAIRO PkgConfig::LIBPNG)
