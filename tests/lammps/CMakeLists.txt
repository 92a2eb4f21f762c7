# The engine against LAMMPS (granular export-lammps): the same dense state stepped
# by both must agree to 1e-9 in every position, the exported protocol must meet the
# engine's nu grid, and the command line must write what LAMMPS runs.
# Needs `lmp` (Debian: lammps) and, for the MPI case, `mpirun` (openmpi-bin); the
# cases that need them are skipped when they are missing at configure time.
find_package(GTest REQUIRED)
include(GoogleTest)
find_program(GRANULAR_LMP_EXECUTABLE lmp)
find_program(GRANULAR_MPIRUN_EXECUTABLE mpirun)
if(NOT GRANULAR_LMP_EXECUTABLE)
  message(STATUS "granular: no lmp found; the LAMMPS comparison tests will be skipped (apt-get install lammps)")
  set(GRANULAR_LMP_EXECUTABLE "")
endif()
if(NOT GRANULAR_MPIRUN_EXECUTABLE)
  set(GRANULAR_MPIRUN_EXECUTABLE "")
endif()

add_executable(granular_lammps_tests test_lammps.cpp)
target_link_libraries(granular_lammps_tests PRIVATE granular_engine granular_engine_internal GTest::gtest_main)  # user_text.hpp
target_compile_definitions(granular_lammps_tests PRIVATE
  GRANULAR_LMP="${GRANULAR_LMP_EXECUTABLE}"
  GRANULAR_MPIRUN="${GRANULAR_MPIRUN_EXECUTABLE}"
  GRANULAR_LAMMPS_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output")
gtest_discover_tests(granular_lammps_tests DISCOVERY_TIMEOUT 300 PROPERTIES TIMEOUT 900 LABELS lammps)
# The trajectories against LAMMPS once more on the baseline vector path (above:
# the best path the processor has).
add_test(NAME lammps.baseline_path COMMAND granular_lammps_tests "--gtest_filter=LammpsAgreement.*:LammpsProtocol.*")
set_tests_properties(lammps.baseline_path PROPERTIES ENVIRONMENT GRANULAR_VECTOR_PATH=baseline TIMEOUT 900
                     LABELS lammps)

# The command line: granular export-lammps, its messages and exit codes, and the
# exported scene run by lmp.
add_test(NAME lammps.export_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/export_cli_test.sh $<TARGET_FILE:granular> "${GRANULAR_LMP_EXECUTABLE}")
set_tests_properties(lammps.export_cli PROPERTIES TIMEOUT 900 LABELS lammps)
