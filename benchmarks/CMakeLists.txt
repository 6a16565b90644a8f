# Google Benchmark kernels (BUILD_BENCHMARKS=ON). Each program prints the machine context and,
# where it has a reference, the ratio to it measured in the same run.
find_package(benchmark REQUIRED)

# nav_benchmark(NAME SOURCES... DEPS ...): one benchmark program; it may use the seeded
# generators in tests/support/. The machine description and the fixtures it shares with
# nav-bench (collision queries, controller states, bundle loading) come from nav::bench.
function(nav_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} nav::bench benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_options(${name} PRIVATE ${NAV_WARNINGS})
endfunction()

nav_benchmark(bench_decompose SOURCES bench_decompose.cpp DEPS nav::geometry nav::geometry_exact)
nav_benchmark(bench_collision SOURCES bench_collision.cpp DEPS nav::collision nav::map_offline)
target_compile_definitions(bench_collision PRIVATE NAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nav_benchmark(bench_dwa SOURCES bench_dwa.cpp DEPS nav::dwa nav::map_offline nav::planning)
target_compile_definitions(bench_dwa PRIVATE NAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nav_benchmark(bench_planning SOURCES bench_planning.cpp DEPS nav::planning nav::map_offline)
target_compile_definitions(bench_planning PRIVATE NAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nav_benchmark(bench_render SOURCES bench_render.cpp DEPS nav::render nav::map_offline nav::planning)
target_compile_definitions(bench_render PRIVATE NAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nav_benchmark(bench_run SOURCES bench_run.cpp DEPS nav::run nav::map_offline)
target_compile_definitions(bench_run PRIVATE NAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
