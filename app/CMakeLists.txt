# The programs. For now the command line; the renderer and the GUI join here.
file(GLOB GRANULAR_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(granular ${GRANULAR_CLI_SOURCES})
target_link_libraries(granular PRIVATE granular_engine CLI11::CLI11)
