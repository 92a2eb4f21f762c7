# libFuzzer targets (the `fuzz` preset: clang, AddressSanitizer and UBSan): the
# scene file with --set overrides, the configuration CSV, the checkpoint, the extended XYZ frame,
# and the LAMMPS writer's user text (a name or command line must never become a command). Each
# is a ctest test that fuzzes for GRANULAR_FUZZ_SECONDS from its seed corpus
# (README, Testing: longer runs).
set(GRANULAR_FUZZ_SECONDS 20 CACHE STRING "How long each fuzz test runs")
set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(seeds_scene ${corpus}/scene ${PROJECT_SOURCE_DIR}/assets/scenes ${PROJECT_SOURCE_DIR}/tests/data)
set(seeds_configuration ${corpus}/configuration ${PROJECT_SOURCE_DIR}/tests/data)
set(seeds_checkpoint ${corpus}/checkpoint)
set(seeds_extxyz ${corpus}/extxyz)
set(seeds_lammps_export ${corpus}/lammps_export)
foreach(target scene configuration checkpoint extxyz lammps_export)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE granular_engine)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  # New inputs go to found/ (the first folder), a crashing input to artifacts/.
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/found/${target} ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  add_test(NAME fuzz.${target}
           COMMAND fuzz_${target} -max_total_time=${GRANULAR_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                   -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${target}-
                   ${CMAKE_CURRENT_BINARY_DIR}/found/${target} ${seeds_${target}})
  set_tests_properties(fuzz.${target} PROPERTIES TIMEOUT 900 LABELS fuzz)
endforeach()
