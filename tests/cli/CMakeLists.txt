# Command-line tests: the real `granular` binary, its exit codes and messages
# (cli_test.sh holds the cases; one ctest test per case).
set(GRANULAR_CLI_CASES
  help
  usage_unknown_option
  usage_missing_scene
  usage_resume_with_set
  usage_bad_seed
  usage_same_output_twice
  unknown_key
  wrong_type
  control_characters_refused
  out_of_range
  box_too_narrow
  grains_cannot_be_placed
  dt_unstable
  overdamping_warning
  runaway_divergence
  relaxation_not_converged
  missing_scene
  truncated_initial_configuration
  corrupt_checkpoint
  inputs_that_never_end
  unwritable_out
  hostile_outputs
  outputs_over_inputs
  stop_and_resume_identical
  resume_from_another_folder
  scene_outputs_stay_here
  sigint_writes_checkpoint
  sigint_during_setup
  messages_name_the_cause
  two_runs_one_csv
  disk_full
  non_utf8_names_resume
  deep_toml_key
  bench_command
  jam_threads
  ensemble
  ensemble_mechanics
  threads_option
  sweeps_that_could_not_end
  values_that_name_their_key
  preset_scene
  toml_scene_and_defaults
  seed_option
  dump_reads_back
  moduli_above_jam
  moduli_sweep_and_frames
  moduli_bad_input
  configuration_piles
  ensemble_foreign_member
  nu_c_full_sweep)

foreach(case IN LISTS GRANULAR_CLI_CASES)
  add_test(NAME cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:granular> ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(cli.${case} PROPERTIES TIMEOUT 900 LABELS cli)
endforeach()
