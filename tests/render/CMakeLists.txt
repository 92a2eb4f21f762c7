# Rendering tests through OSMesa, no display: pixels at known places, reference
# pictures (reference/, regenerated with GRANULAR_UPDATE_REFERENCES=1), and the
# `granular render` command line. bench_render is built but never run by ctest.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(granular_render_tests test_render.cpp test_render_cli.cpp test_draw_list.cpp test_plot.cpp)
target_link_libraries(granular_render_tests PRIVATE granular_render GTest::gtest_main)
add_dependencies(granular_render_tests granular)
target_compile_definitions(granular_render_tests PRIVATE
  GRANULAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRANULAR_RENDER_REFERENCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/reference"
  GRANULAR_RENDER_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output"
  GRANULAR_BINARY="$<TARGET_FILE:granular>")
gtest_discover_tests(granular_render_tests DISCOVERY_TIMEOUT 300 PROPERTIES TIMEOUT 900)

# No gl* call may bypass the loaded table (app/render/gl_api.hpp): the program
# must not import a single gl* or OSMesa symbol.
add_test(NAME RenderLinking.NoDirectGlSymbols
  COMMAND sh -c "! nm -D --undefined-only \"$<TARGET_FILE:granular>\" | grep -E ' (gl[A-Z]|OSMesa)'")

add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE granular_render)
