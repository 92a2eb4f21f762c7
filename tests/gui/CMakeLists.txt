# The GUI smoke test under Xvfb (Debian's xvfb, installed by .ci/deps).
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(granular_gui_tests test_gui_smoke.cpp)
target_link_libraries(granular_gui_tests PRIVATE granular_render GTest::gtest_main)
add_dependencies(granular_gui_tests granular)
target_compile_definitions(granular_gui_tests PRIVATE
  GRANULAR_BINARY="$<TARGET_FILE:granular>"
  GRANULAR_GUI_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/smoke.script"
  GRANULAR_GUI_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output")
gtest_discover_tests(granular_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
