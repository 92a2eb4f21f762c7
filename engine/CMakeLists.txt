# The engine: the simulation and everything a test, a benchmark or the command
# line needs. It links no OpenGL, GLFW or ImGui.
#
# It is six static libraries, one per layer (docs/architecture.md), each linking
# only the one below it: core <- setup <- analysis <- protocol <- io <- live. A
# layer's public headers are in include/<layer>/granular/, its target's PUBLIC
# include folder, so they are reachable only from targets that link the layer: a
# core source that includes "granular/experiment.hpp" does not compile
# (tests/layers checks this with the build's own flags). Its private headers are
# beside its sources in src/<layer>/; granular_<layer>_internal hands them to the
# layers above that need one, and to the engine's tests.
set(GRANULAR_LAYERS core setup analysis protocol io live)
set(GRANULAR_LAYERS ${GRANULAR_LAYERS} PARENT_SCOPE)  # python/ compiles each with -fPIC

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


# One layer: its sources (and any generated ones given after the name), its two
# include folders, and the layer below it.
function(granular_layer name below)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(granular_${name} STATIC ${sources} ${ARGN})
  target_include_directories(granular_${name}
    PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include/${name}
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/${name})
  if(below)
    target_link_libraries(granular_${name} PUBLIC granular_${below})
  endif()
  target_link_libraries(granular_${name} PRIVATE Threads::Threads)
  add_library(granular_${name}_internal INTERFACE)
  target_include_directories(granular_${name}_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src/${name})
  target_link_libraries(granular_${name}_internal INTERFACE granular_${name})
endfunction()

# core: the state, the box, the contact law, the World and its step; errors.
granular_layer(core "" ${GRANULAR_COMMIT_CPP})
add_dependencies(granular_core granular_build_commit)
target_link_libraries(granular_core PUBLIC Eigen3::Eigen fmt::fmt)

# setup: the settings and their specs, scene files, configurations, presets,
# building a World from a scene.
granular_layer(setup core ${GRANULAR_PRESETS_CPP})
target_link_libraries(granular_setup PRIVATE granular_core_internal)  # spatial_order, neighbour_list, walls
target_link_libraries(granular_setup PRIVATE tomlplusplus::tomlplusplus)
target_compile_definitions(granular_setup PRIVATE TOML_EXCEPTIONS=1)

# analysis: what is measured at a state (observables, rest, the Hessian, moduli,
# spectrum).
granular_layer(analysis setup)
target_link_libraries(granular_analysis PRIVATE Spectra::Spectra)
if(GRANULAR_CHOLMOD_INCLUDE AND GRANULAR_CHOLMOD_LIBRARY AND GRANULAR_SUITESPARSECONFIG_LIBRARY)
  target_include_directories(granular_analysis PRIVATE ${GRANULAR_CHOLMOD_INCLUDE})
  target_link_libraries(granular_analysis PRIVATE ${GRANULAR_CHOLMOD_LIBRARY} ${GRANULAR_SUITESPARSECONFIG_LIBRARY})
  target_compile_definitions(granular_analysis PRIVATE GRANULAR_HAVE_CHOLMOD=1)
else()
  message(STATUS "CHOLMOD not found: the moduli use Eigen's simplicial LDL^T only")
  target_compile_definitions(granular_analysis PRIVATE GRANULAR_HAVE_CHOLMOD=0)
endif()
if(GRANULAR_LAPACKE_INCLUDE AND GRANULAR_LAPACKE_LIBRARY AND LAPACK_FOUND)
  target_include_directories(granular_analysis PRIVATE ${GRANULAR_LAPACKE_INCLUDE})
  target_link_libraries(granular_analysis PRIVATE ${GRANULAR_LAPACKE_LIBRARY} LAPACK::LAPACK)
  target_compile_definitions(granular_analysis PRIVATE GRANULAR_HAVE_LAPACKE=1)
else()
  message(STATUS "LAPACKE not found: the whole spectrum uses Eigen's dense eigensolver")
  target_compile_definitions(granular_analysis PRIVATE GRANULAR_HAVE_LAPACKE=0)
endif()

# protocol: what moves a World from one state at rest to the next.
granular_layer(protocol analysis)
target_link_libraries(granular_protocol PRIVATE granular_core_internal)  # spatial_order, thread_pool
target_link_libraries(granular_protocol PRIVATE granular_analysis_internal)  # hessian (the mechanics)
# io: files of results, trajectories, checkpoints, exports.
granular_layer(io protocol)
target_link_libraries(granular_io PRIVATE granular_setup_internal)  # setting_specs, text, input_file, user_text
target_link_libraries(granular_io PRIVATE granular_core_internal)  # neighbour_list, forces (trajectory frames)
# live: the engine on its own thread for the GUI.
granular_layer(live io)

# What app/, python/ and the tests link: every layer's public headers.
add_library(granular_engine INTERFACE)
target_link_libraries(granular_engine INTERFACE granular_live)
# And the private ones too, for the engine's white-box tests.
add_library(granular_engine_internal INTERFACE)
foreach(layer IN LISTS GRANULAR_LAYERS)
  target_link_libraries(granular_engine_internal INTERFACE granular_${layer}_internal)
endforeach()
