# Trajectories and force networks read back by independent readers (README,
# Trajectories): ASE for extended XYZ, VTK for .vtp/.pvd, the documented layout of
# LAMMPS dump local (and LAMMPS's own dump local of the same state where lmp is
# there); every value against the configuration CSV of the same state and a
# brute-force recount of its contacts. Needs python3-ase, python3-vtk9 (.ci/deps).
find_program(GRANULAR_LMP_FOR_TRAJECTORY lmp)
if(NOT GRANULAR_LMP_FOR_TRAJECTORY)
  set(GRANULAR_LMP_FOR_TRAJECTORY "")
endif()
foreach(case extxyz vtk dump_local resume bad_input)
  add_test(NAME trajectory.${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_trajectory.py ${case} $<TARGET_FILE:granular>
                   ${CMAKE_CURRENT_BINARY_DIR}/output "${GRANULAR_LMP_FOR_TRAJECTORY}")
  set_tests_properties(trajectory.${case} PROPERTIES TIMEOUT 900 LABELS trajectory)
endforeach()
