# An ensemble past one process (cluster_test.sh): shards, GNU parallel, a real
# one-node Slurm from Debian's packages (skipped, saying why, only when its
# daemons cannot start), and --merge, each against one local run.
foreach(case shards parallel slurm bad_input)
  add_test(NAME cluster.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster_test.sh $<TARGET_FILE:granular> ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(cluster.${case} PROPERTIES TIMEOUT 1800 LABELS cluster SKIP_RETURN_CODE 77)
endforeach()
