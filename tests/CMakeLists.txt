find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and physics tests of the engine: one executable, every tests/engine/*.cpp.
file(GLOB GRANULAR_ENGINE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp)
# The ThreadSanitizer preset runs only the tests of threads (its filter): it
# compiles only the files that hold them.
option(GRANULAR_THREAD_TESTS_ONLY "Engine tests: only the files of the threaded tests (the tsan preset)" OFF)
if(GRANULAR_THREAD_TESTS_ONLY)
  list(TRANSFORM GRANULAR_ENGINE_TESTS REPLACE ".*/" "")
  list(FILTER GRANULAR_ENGINE_TESTS INCLUDE REGEX
       "^test_(ensemble|jamming|parallel_forces|simulation_thread|trajectory_writer)\\.cpp$")
  list(TRANSFORM GRANULAR_ENGINE_TESTS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/engine/)
endif()
add_executable(granular_engine_tests ${GRANULAR_ENGINE_TESTS})
# The engine's private headers too: test_setting_specs.cpp reads the table of settings.
target_link_libraries(granular_engine_tests PRIVATE granular_engine granular_engine_internal GTest::gtest_main)
target_compile_definitions(granular_engine_tests PRIVATE
  GRANULAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRANULAR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(granular_engine_tests DISCOVERY_TIMEOUT 300 PROPERTIES TIMEOUT 1800)
# The physics suites once more on the baseline vector path (the suites above run
# on the best path the processor has; test_vector_path.cpp compares the paths'
# bits). The two long runs ASan leaves out are left out here too.
if(NOT GRANULAR_THREAD_TESTS_ONLY)
  add_test(NAME engine.baseline_path
           COMMAND granular_engine_tests
                   "--gtest_filter=Collision*:ClosedForm*:Conservation*:EnergyLedger*:Walls*:WallPressure*:PeriodicSeam*:Guard*:Determinism*:Sweep*:Observables*:-Conservation.UndampedEnergyBoundedWithoutDrift:EnergyLedger.CorrectedBeatsHalfStepAndOrders")
  set_tests_properties(engine.baseline_path PROPERTIES ENVIRONMENT GRANULAR_VECTOR_PATH=baseline TIMEOUT 1800)
endif()

# The layers (docs/architecture.md): with the flags the build gives each layer's
# sources, an include of a layer above, or of another layer's private header from
# a program, does not compile.
add_test(NAME engine.layers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py
                 ${CMAKE_BINARY_DIR}/compile_commands.json ${PROJECT_SOURCE_DIR} ${GRANULAR_LAYERS})
set_tests_properties(engine.layers PROPERTIES TIMEOUT 600)
# The public API is narrow (docs/architecture.md): every header under
# engine/include is one app/ or python/ reaches, and none includes a private one.
add_test(NAME engine.public_api
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_public_api.py ${PROJECT_SOURCE_DIR})
set_tests_properties(engine.public_api PROPERTIES TIMEOUT 60)

# Command-line tests: the real binary, its messages and exit codes.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()

# Rendering tests through OSMesa, and the benchmarks (built, never run by ctest).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt)
  add_subdirectory(gui)
endif()
# The engine against LAMMPS (skipped without lmp).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lammps/CMakeLists.txt)
  add_subdirectory(lammps)
endif()
# Trajectories and force networks, read back by ASE, VTK and the dump local layout.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/trajectory/CMakeLists.txt)
  add_subdirectory(trajectory)
endif()
# Ensembles across processes: shards, GNU parallel, a one-node Slurm.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cluster/CMakeLists.txt)
  add_subdirectory(cluster)
endif()
if(GRANULAR_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# What the README quotes from `granular run`, `jam` and `ensemble` is what the binary
# prints now (tests/readme/update_readme.py writes those blocks).
add_test(NAME readme.quoted_commands
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme/check_readme.py $<TARGET_FILE:granular>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(readme.quoted_commands PROPERTIES TIMEOUT 1800 LABELS cli)
# The scene reference (docs/scene_reference.md) is what the settings' specs give,
# and docs/contributing.md's quoted entries are still in the sources.
add_executable(granular_scene_reference ${CMAKE_CURRENT_SOURCE_DIR}/readme/scene_reference.cpp)
target_link_libraries(granular_scene_reference PRIVATE granular_engine)
add_test(NAME docs.scene_reference_current
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme/check_scene_reference.py
                 $<TARGET_FILE:granular_scene_reference> ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.scene_reference_current PROPERTIES TIMEOUT 60 LABELS cli)
# Every generated block of the README and docs/ holds numbers: not empty, no nan,
# no table without rows.
add_test(NAME readme.blocks_hold_numbers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme/check_blocks.py ${PROJECT_SOURCE_DIR})
set_tests_properties(readme.blocks_hold_numbers PROPERTIES TIMEOUT 600 LABELS cli)
# The documentation stands on its own: every link resolves inside the repository.
add_test(NAME docs.links_resolve
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme/check_links.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.links_resolve PROPERTIES TIMEOUT 600 LABELS cli)
