# libFuzzer harnesses (NAV_FUZZ=ON, clang): one per input parser; scripts/fuzz.sh builds and
# runs them, docs/testing.md has the campaigns. Seed corpora: fuzz/corpus/<harness>/.
add_custom_target(nav_fuzzers)

# nav_fuzzer(NAME DEPS ...): fuzz_<NAME> from fuzz_<NAME>.cpp.
function(nav_fuzzer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} fuzz_${name}.cpp)
  target_link_libraries(${target} PRIVATE ${ARG_DEPS})
  target_compile_options(${target} PRIVATE ${NAV_WARNINGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target} PRIVATE FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(nav_fuzzers ${target})
endfunction()

nav_fuzzer(map_yaml DEPS nav::map_offline)
nav_fuzzer(bundle DEPS nav::map nlohmann_json::nlohmann_json)
nav_fuzzer(npy DEPS nav::map)
nav_fuzzer(run_inputs DEPS nav::run nav::map_offline)
nav_fuzzer(drive_config DEPS nav::can)
nav_fuzzer(drive_frames DEPS nav::can nav::yamlio)
nav_fuzzer(trajectory_csv DEPS nav::trajectory)
nav_fuzzer(candump DEPS nav::can)
nav_fuzzer(slcan DEPS nav::can)
nav_fuzzer(cannelloni DEPS nav::can)
nav_fuzzer(cli DEPS nav::cli nav::cli_run nav::cli_sim)
