# The GUI smoke test under Xvfb (Debian's xvfb, installed by .ci/deps), and the
# GUI's own pieces that need no window (frame_times).
find_package(GTest REQUIRED)
include(GoogleTest)
# The plots need ImGui, not a window: a context alone (test_plots.cpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GRANULAR_GUI_TEST_IMGUI REQUIRED IMPORTED_TARGET imgui)
add_executable(granular_gui_tests test_gui_smoke.cpp test_frame_times.cpp test_layout.cpp test_plots.cpp
  ${PROJECT_SOURCE_DIR}/app/gui/layout.cpp ${PROJECT_SOURCE_DIR}/app/gui/plots.cpp)
target_include_directories(granular_gui_tests PRIVATE ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(granular_gui_tests PRIVATE granular_render PkgConfig::GRANULAR_GUI_TEST_IMGUI GTest::gtest_main)
add_dependencies(granular_gui_tests granular)
target_compile_definitions(granular_gui_tests PRIVATE
  GRANULAR_BINARY="$<TARGET_FILE:granular>"
  GRANULAR_GUI_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/smoke.script"
  GRANULAR_GUI_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output")
gtest_discover_tests(granular_gui_tests DISCOVERY_TIMEOUT 300 PROPERTIES TIMEOUT 900)

# The GUI as a person uses it: real X events (xdotool, XTEST) under Xvfb, one
# ctest test per case of gui_x11_test.py. send_wm_close sends the window manager's
# close request, which no window manager is there to send.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GRANULAR_TEST_X11 REQUIRED IMPORTED_TARGET x11)
add_executable(send_wm_close send_wm_close.cpp)
target_link_libraries(send_wm_close PRIVATE PkgConfig::GRANULAR_TEST_X11)
set(GRANULAR_GUI_X11_CASES
  brisk_keys quit_key wm_close refused_scene_on_stderr window_destroyed typed_values resize
  messages_do_not_move_controls
  scene_switch_fits_view files finished_sweep results_table picking_across_the_seam poke lesson
  plots_follow_the_boundary export_frame ensemble_folder find_nu_j
  large_scene_stays_responsive mechanics_walls mechanics_periodic lesson_rigid_means_g
  log_sliders_map_right ensemble_window_fits messages_in_sight
  lesson_reads_true real_time_factor_held recording_plays_at_speed record_again_at_once quit_while_recording
  destroyed_while_recording poke_rigid_holds poke_loose_yields contact_click_selects
  scene_edits_say_what window_size_kept_on_close
  results_table_opens_at_top typed_junk_said refusal_leads_with_key grain_tip_in_drawing
  decompression_points_seen plot_labels_read controls_stay_when_scrollbar_appears scene_saved_in_output_folder
  net_force_has_its_bar projector_layout)
foreach(case IN LISTS GRANULAR_GUI_X11_CASES)
  add_test(NAME gui.x11.${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/gui_x11_test.py $<TARGET_FILE:granular>
                   $<TARGET_FILE:send_wm_close> ${case})
  set_tests_properties(gui.x11.${case} PROPERTIES TIMEOUT 900 LABELS gui
                       ENVIRONMENT "GRANULAR_GUI_TEST_OUTPUT=${CMAKE_CURRENT_BINARY_DIR}/output/x11")
endforeach()
