# The engine: the simulation and everything a test, a benchmark or the command
# line needs. It links no OpenGL, GLFW or ImGui.
file(GLOB GRANULAR_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

# The scene presets, compiled in (granular/presets.hpp).
file(GLOB GRANULAR_PRESET_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/assets/scenes/*.toml)
set(GRANULAR_PRESETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/preset_scenes.cpp)
list(JOIN GRANULAR_PRESET_FILES "|" GRANULAR_PRESET_LIST)
add_custom_command(
  OUTPUT ${GRANULAR_PRESETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${GRANULAR_PRESETS_CPP} -DSYMBOL=kPresetScenes
          "-DFILES=${GRANULAR_PRESET_LIST}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${GRANULAR_PRESET_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding scene presets"
  VERBATIM)

# The commit the program is built from (granular/build_info.hpp), looked up at
# every build and rewritten only when it changes.
set(GRANULAR_COMMIT "" CACHE STRING "The commit to stamp (a tree without git); empty: ask git")
set(GRANULAR_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp)
add_custom_target(granular_build_commit
  COMMAND ${CMAKE_COMMAND} -DOUT=${GRANULAR_COMMIT_CPP} -DSOURCE=${PROJECT_SOURCE_DIR} -DCOMMIT=${GRANULAR_COMMIT}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${GRANULAR_COMMIT_CPP}
  COMMENT "Looking up the commit"
  VERBATIM)

add_library(granular_engine STATIC ${GRANULAR_ENGINE_SOURCES} ${GRANULAR_PRESETS_CPP} ${GRANULAR_COMMIT_CPP})
add_dependencies(granular_engine granular_build_commit)
target_include_directories(granular_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(granular_engine PUBLIC Eigen3::Eigen fmt::fmt PRIVATE tomlplusplus::tomlplusplus Threads::Threads)
target_compile_definitions(granular_engine PRIVATE TOML_EXCEPTIONS=1)
target_link_libraries(granular_engine PRIVATE Spectra::Spectra)
if(GRANULAR_CHOLMOD_INCLUDE AND GRANULAR_CHOLMOD_LIBRARY AND GRANULAR_SUITESPARSECONFIG_LIBRARY)
  target_include_directories(granular_engine PRIVATE ${GRANULAR_CHOLMOD_INCLUDE})
  target_link_libraries(granular_engine PRIVATE ${GRANULAR_CHOLMOD_LIBRARY} ${GRANULAR_SUITESPARSECONFIG_LIBRARY})
  target_compile_definitions(granular_engine PRIVATE GRANULAR_HAVE_CHOLMOD=1)
else()
  message(STATUS "CHOLMOD not found: the moduli use Eigen's simplicial LDL^T only")
  target_compile_definitions(granular_engine PRIVATE GRANULAR_HAVE_CHOLMOD=0)
endif()
if(GRANULAR_LAPACKE_INCLUDE AND GRANULAR_LAPACKE_LIBRARY AND LAPACK_FOUND)
  target_include_directories(granular_engine PRIVATE ${GRANULAR_LAPACKE_INCLUDE})
  target_link_libraries(granular_engine PRIVATE ${GRANULAR_LAPACKE_LIBRARY} LAPACK::LAPACK)
  target_compile_definitions(granular_engine PRIVATE GRANULAR_HAVE_LAPACKE=1)
else()
  message(STATUS "LAPACKE not found: the whole spectrum uses Eigen's dense eigensolver")
  target_compile_definitions(granular_engine PRIVATE GRANULAR_HAVE_LAPACKE=0)
endif()
